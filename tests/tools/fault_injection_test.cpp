// Faults from outside: a full disk, ffmpeg killed mid-video, SIGKILL during a write, two runs
// writing one output, files of the wrong kind. Whatever happens, no file is left half-written or
// mixed from two runs, and the previous file survives a failed write.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "command_runner.hpp"
#include "graspless/model/plan.hpp"
#include "text_files.hpp"

namespace {

namespace fs = std::filesystem;
using graspless::testing::CommandResult;
using graspless::testing::run_graspless;
using nlohmann::json;

using graspless::testing::read_text;
using graspless::testing::write_file;

using graspless::testing::contains;

CommandResult run_shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

pid_t spawn(const std::vector<std::string>& arguments, const fs::path& log,
            const std::string& path_prefix = "") {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* out = std::freopen(log.c_str(), "w", stdout);
    if (out == nullptr || ::dup2(STDOUT_FILENO, STDERR_FILENO) < 0) ::_exit(126);
    if (!path_prefix.empty()) {
      const std::string path = path_prefix + ":" + std::getenv("PATH");
      ::setenv("PATH", path.c_str(), 1);
    }
    std::vector<char*> argv;
    std::string binary = GRASPLESS_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copies = arguments;
    for (std::string& argument : copies) argv.push_back(argument.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A plan file is whole and one run's: it parses, and its recorded digest is its content's.
void expect_whole_plan(const fs::path& path, const std::string& context) {
  SCOPED_TRACE(context);
  ASSERT_TRUE(fs::exists(path));
  try {
    const graspless::Plan plan = graspless::load_plan(path);
    EXPECT_EQ(plan.recorded_digest, graspless::plan_digest(plan));
  } catch (const std::exception& error) {
    ADD_FAILURE() << "damaged plan file: " << error.what();
  }
}

class FaultInjection : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           (std::string("graspless_faults_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_file(dir_ / "tiny.json", R"({"start": [10, 10, 0], "goal": [11, 10, 0]})");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A stand-in for ffmpeg, first on PATH.
  std::string fake_ffmpeg(const std::string& script) const {
    const fs::path bin = dir_ / "bin";
    fs::create_directories(bin);
    write_file(bin / "ffmpeg", "#!/bin/sh\n" + script + "\n");
    fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
    return bin.string();
  }

  fs::path dir_;
};

TEST_F(FaultInjection, AFullDiskFailsTheWriteAndKeepsThePreviousFile) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for a private mount namespace";
  ASSERT_EQ(run_graspless("plan " + path("tiny.json") + " -o " + path("previous.json")).exit_code,
            0);
  const fs::path disk = dir_ / "disk";
  fs::create_directories(disk);
  // A 64 KiB tmpfs holding the previous plan, then filled to the last byte.
  const std::string script =
      "mount -t tmpfs -o size=64k none " + disk.string() + " && cp " + path("previous.json") + " " +
      (disk / "plan.json").string() + " && (dd if=/dev/zero of=" + (disk / "filler").string() +
      " bs=1k 2>/dev/null; true) && " + GRASPLESS_BINARY + " plan " + path("tiny.json") +
      " --seed 9 -o " + (disk / "plan.json").string() + "; echo exit=$?; cmp -s " +
      path("previous.json") + " " + (disk / "plan.json").string() + " && echo intact; ls -A " +
      disk.string();
  const CommandResult result = run_shell("unshare -m sh -c '" + script + "'");
  if (contains(result.output, "unshare:")) GTEST_SKIP() << "no mount namespace: " << result.output;
  EXPECT_TRUE(contains(result.output, "exit=3")) << result.output;
  EXPECT_TRUE(contains(result.output, "No space left on device")) << result.output;
  EXPECT_TRUE(contains(result.output, "intact")) << result.output;
  EXPECT_FALSE(contains(result.output, ".plan.json.")) << "temporary file left: " << result.output;
}

TEST_F(FaultInjection, FfmpegKilledMidVideoLeavesNoVideoAndSaysSo) {
  ASSERT_EQ(run_graspless("plan " + path("tiny.json") + " -o " + path("plan.json")).exit_code, 0);
  // Takes a few frames, then dies the way an OOM kill would.
  const std::string bin = fake_ffmpeg("head -c 40000 > /dev/null; kill -9 $$");
  const pid_t pid = spawn({"render", path("plan.json"), "--out", path("out"), "--video",
                           path("out/movie.mp4"), "--size", "64x48"},
                          dir_ / "log.txt", bin);
  const int code = wait_for(pid);
  const std::string log = read_text(dir_ / "log.txt");
  EXPECT_EQ(code, 3) << log;
  EXPECT_TRUE(contains(log, "video")) << log;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "movie.mp4")) << log;
  for (const auto& entry : fs::directory_iterator(dir_ / "out")) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report.html")) << log;
}

TEST_F(FaultInjection, SigkillDuringAWriteLeavesThePreviousFileWhole) {
  const fs::path out = dir_ / "plan.json";
  ASSERT_EQ(run_graspless("plan " + path("tiny.json") + " -o " + out.string()).exit_code, 0);
  for (int round = 0; round < 12; ++round) {
    const pid_t pid =
        spawn({"plan", path("tiny.json"), "--seed", std::to_string(round + 2), "-o", out.string()},
              dir_ / "log.txt");
    // Kill points spread over the run, the write included.
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + 15 * round));
    ::kill(pid, SIGKILL);
    wait_for(pid);
    expect_whole_plan(out, "round " + std::to_string(round));
  }
}

TEST_F(FaultInjection, TwoRunsWritingOneFileLeaveOneRunsWholeFile) {
  const fs::path out = dir_ / "plan.json";
  for (int round = 0; round < 4; ++round) {
    const pid_t a =
        spawn({"plan", path("tiny.json"), "--seed", "2", "-o", out.string()}, dir_ / "log_a.txt");
    const pid_t b =
        spawn({"plan", path("tiny.json"), "--seed", "3", "-o", out.string()}, dir_ / "log_b.txt");
    EXPECT_EQ(wait_for(a), 0) << read_text(dir_ / "log_a.txt");
    EXPECT_EQ(wait_for(b), 0) << read_text(dir_ / "log_b.txt");
    expect_whole_plan(out, "round " + std::to_string(round));
    const json plan = json::parse(read_text(out));
    EXPECT_TRUE(plan["seed"] == 2 || plan["seed"] == 3);
  }
}

// The first run holds the folder for its whole planning budget (the goal is walled in); the
// second is turned away at once instead of writing its files between the first one's.
TEST_F(FaultInjection, TwoRunsIntoOneFolderNeverMixTheirFiles) {
  write_file(dir_ / "walled.json", R"({"goal": [50, 50, 0], "obstacles": [
      {"center": [50, 57], "size": [20, 2, 10]}, {"center": [50, 43], "size": [20, 2, 10]},
      {"center": [57, 50], "size": [2, 20, 10]}, {"center": [43, 50], "size": [2, 20, 10]}]})");
  const auto verify = [&](const char* seed, const char* log) {
    return spawn(
        {"verify", path("walled.json"), "--seed", seed, "--time-limit", "2", "--out", path("out")},
        dir_ / log);
  };
  const pid_t a = verify("2", "log_a.txt");
  const pid_t b = verify("3", "log_b.txt");
  const int code_a = wait_for(a);
  const int code_b = wait_for(b);
  const std::string logs =
      read_text(dir_ / "log_a.txt") + "\n----\n" + read_text(dir_ / "log_b.txt");
  // One ran to its end (no plan: exit 1), the other was refused naming the reason.
  EXPECT_TRUE((code_a == 1 && code_b == 2) || (code_a == 2 && code_b == 1)) << logs;
  EXPECT_TRUE(contains(logs, "another graspless run is writing into")) << logs;
  expect_whole_plan(dir_ / "out" / "plan.json", "verify");
  const json plan = json::parse(read_text(dir_ / "out" / "plan.json"));
  EXPECT_EQ(plan["seed"], code_a == 1 ? 2 : 3);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "trace.json"));
}

TEST_F(FaultInjection, FilesOfTheWrongKindOrVersionAreRefused) {
  ASSERT_EQ(run_graspless("plan " + path("tiny.json") + " -o " + path("plan.json")).exit_code, 0);
  ASSERT_EQ(run_graspless("replay " + path("plan.json") + " -o " + path("trace.json")).exit_code,
            0);
  ASSERT_EQ(run_graspless("validate " + path("plan.json") + " " + path("trace.json") + " -o " +
                          path("validation.json"))
                .exit_code,
            0);
  json future = json::parse(read_text(dir_ / "validation.json"));
  future["version"] = 9;
  write_file(dir_ / "future_validation.json", future.dump());
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"check-plan " + path("trace.json"), "\"graspless-plan\""},
      {"check-plan " + path("validation.json"), "\"graspless-plan\""},
      {"validate " + path("plan.json") + " " + path("validation.json") + " -o " + path("x.json"),
       "\"graspless-trace\""},
      {"render " + path("plan.json") + " --validation " + path("plan.json") + " --out " +
           path("never"),
       "\"graspless-validation\""},
      {"render " + path("plan.json") + " --validation " + path("future_validation.json") +
           " --out " + path("never"),
       "key 'version'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.arguments);
    const CommandResult result = run_graspless(c.arguments);
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_TRUE(contains(result.output, c.expected)) << result.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x.json"));
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

}  // namespace
