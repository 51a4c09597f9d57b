#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/version.hpp"

namespace {

// Levenshtein distance, for suggesting the subcommand a typo was meant to be.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// CLI11 answers an unknown first word with "A subcommand is required", which names neither the
// word nor what was meant. Returns the message for a first argument that is no subcommand.
std::optional<std::string> unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  const std::string word = argv[1];
  if (word.empty() || word.front() == '-') return std::nullopt;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == word) return std::nullopt;
    names.push_back(sub->get_name());
  }
  std::string nearest;
  std::size_t best = std::string::npos;
  for (const std::string& name : names) {
    const std::size_t distance = edit_distance(word, name);
    if (distance < best) {
      best = distance;
      nearest = name;
    }
  }
  std::string message = "unknown subcommand '" + word + "'";
  // Only a near miss is a suggestion; a word far from every name gets the list.
  if (!nearest.empty() && best <= std::max<std::size_t>(2, nearest.size() / 3)) {
    message += "; did you mean '" + nearest + "'?";
  } else {
    message += "; the subcommands are:";
    for (const std::string& name : names) message += " " + name;
  }
  return message + " (see graspless --help)";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspless;
  CLI::App app{
      "graspless: plan graspless manipulation (pushing, dragging, pinching a polyhedral object "
      "with fingertips) and verify the plan in a physics replay.\nExit codes: 0 success, 1 a "
      "definite negative answer (no plan, validation failed, regression), 2 bad input or usage, "
      "3 internal error.",
      "graspless"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       std::string("graspless ") + graspless::version() + " (git revision " +
                           graspless::git_revision() + ")",
                       "Print the version and the git revision it was built from");
  cli::Action action;
  const std::string command_line = cli::command_line(argc, argv);
  cli::add_stability_command(app, action);
  cli::add_faces_command(app, action);
  cli::add_plan_command(app, action);
  cli::add_check_plan_command(app, action);
  cli::add_bench_command(app, action);
  cli::add_bench_merge_command(app, action);
  cli::add_replay_commands(app, action, command_line);
  cli::add_render_command(app, action, command_line);
  cli::add_export_command(app, action);
  cli::add_regress_commands(app, action, command_line);
  if (const auto message = unknown_subcommand(app, argc, argv)) {
    cli::print_error(*message);
    return cli::kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? cli::kSuccess : cli::kBadInput;
  }
  try {
    return action();
  } catch (const InputError& error) {
    cli::print_error(error.what());
    return cli::kBadInput;
  } catch (const std::exception& error) {
    cli::print_error(std::string("internal error: ") + error.what());
    return cli::kInternalError;
  }
}
