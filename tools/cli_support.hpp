#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>

namespace graspless::cli {

// Exit codes of SPEC section 9 (plus 130/143 after SIGINT/SIGTERM).
inline constexpr int kSuccess = 0;
inline constexpr int kNegative = 1;  // no plan found, validation failed, regression
inline constexpr int kBadInput = 2;
inline constexpr int kInternalError = 3;

// Seconds for a budget: positive and finite. CLI::PositiveNumber lets "nan" through, and a NaN
// budget would never run out.
inline CLI::Validator finite_positive_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        try {
          std::size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) value = 0.0;
        } catch (const std::exception&) {
          value = 0.0;
        }
        if (std::isfinite(value) && value > 0.0) return {};
        return "value " + text + " not in range: expected a positive, finite number of seconds";
      },
      "POSITIVE");
}

// What a subcommand does once its arguments are parsed; returns the exit code.
using Action = std::function<int()>;

// Catches SIGINT and SIGTERM while alive, so long commands can stop cleanly, keep what they
// finished and leave no partial file. A signal handler can only reach static storage: the flag
// below is the one piece of process-wide state, owned by this class and restored on destruction.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  const std::atomic<bool>& flag() const;
  bool interrupted() const { return flag().load(); }
  // 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
  int exit_code() const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// A single self-overwriting progress line on standard error, shown only on a terminal.
class ProgressLine {
 public:
  ProgressLine();
  ~ProgressLine();
  void update(const std::string& text);  // rate-limited
  void clear();
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

// Prints "graspless: <message>" on standard error.
void print_error(const std::string& message);

// Checks that an output file's directory exists (or creates it) before long work starts.
void prepare_output_path(const std::filesystem::path& path, const std::string& option);

void add_stability_command(CLI::App& app, Action& action);
void add_plan_command(CLI::App& app, Action& action);
void add_check_plan_command(CLI::App& app, Action& action);
void add_bench_command(CLI::App& app, Action& action);
// replay, validate and verify.
void add_replay_commands(CLI::App& app, Action& action);
void add_render_command(CLI::App& app, Action& action);

}  // namespace graspless::cli
