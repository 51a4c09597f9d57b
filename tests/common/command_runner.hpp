#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace graspless::testing {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

// Runs a shell command line and collects what it prints (redirect stderr in `command` to get it).
inline CommandResult run_shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// Runs the graspless binary with `arguments`, with `environment` (e.g. "PATH=/x") in front.
inline CommandResult run_graspless(const std::string& arguments,
                                   const std::string& environment = "") {
  return run_shell(environment + " " + GRASPLESS_BINARY + " " + arguments + " 2>&1");
}

}  // namespace graspless::testing
