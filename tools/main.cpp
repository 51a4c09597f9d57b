#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli_support.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::cli {
// regress and regress-merge (tools/cmd_regress.cpp).
void add_regress_commands(CLI::App& app, Action& action);
}  // namespace graspless::cli

int main(int argc, char** argv) {
  using namespace graspless;
  CLI::App app{
      "graspless: plan graspless manipulation (pushing, dragging, pinching a polyhedral object "
      "with fingertips) and verify the plan in a physics replay.\nExit codes: 0 success, 1 a "
      "definite negative answer (no plan, validation failed, regression), 2 bad input or usage, "
      "3 internal error.",
      "graspless"};
  app.require_subcommand(1);
  cli::Action action;
  cli::add_stability_command(app, action);
  cli::add_plan_command(app, action);
  cli::add_check_plan_command(app, action);
  cli::add_bench_command(app, action);
  cli::add_replay_commands(app, action);
  cli::add_render_command(app, action);
  cli::add_regress_commands(app, action);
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
