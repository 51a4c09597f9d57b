// SIGINT and SIGTERM during plan, bench and verify: the command exits promptly with
// 128 + the signal number, leaves no partial or temporary file, and bench keeps the trials it
// finished.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kScenes = std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/";
// Generous for a loaded 2-core machine and sanitizer builds; a command that ignored the signal
// would run for its whole budget (a minute or more) instead.
constexpr double kPromptExitS = 5.0;

// The paper's box with its goal walled in: no plan exists, so planning runs until its budget.
const char* const kWalledInGoal = R"({
  "obstacles": [
    {"center": [50, 41], "size": [22, 2, 10]}, {"center": [50, 59], "size": [22, 2, 10]},
    {"center": [41, 50], "size": [2, 22, 10]}, {"center": [59, 50], "size": [2, 22, 10]}]
})";

class RunningCommand {
 public:
  RunningCommand(const std::vector<std::string>& arguments, const fs::path& log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      std::vector<char*> argv;
      std::string binary = GRASPLESS_BINARY;
      argv.push_back(binary.data());
      std::vector<std::string> copies = arguments;
      for (std::string& argument : copies) argv.push_back(argument.data());
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~RunningCommand() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  RunningCommand(const RunningCommand&) = delete;
  RunningCommand& operator=(const RunningCommand&) = delete;

  // True once the process has its own handler for `signal` (read from /proc), so a signal sent
  // now tests the command's clean stop rather than the default action.
  bool catches(int signal) const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("SigCgt:", 0) != 0) continue;
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return ((mask >> (signal - 1)) & 1ULL) != 0;
    }
    return false;
  }

  bool wait_until_catching(int signal, double timeout_s) const {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      if (catches(signal)) return true;
      if (exited()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  // Without reaping it, so wait() still gets the exit code.
  bool exited() const {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
           info.si_pid == pid_;
  }

  void send(int signal) { ::kill(pid_, signal); }

  // The exit code, or -1 when the process died of a signal or had to be killed after
  // `timeout_s`. `waited_s` is how long it took.
  int wait(double timeout_s, double& waited_s) {
    const auto start = Clock::now();
    int status = 0;
    while (true) {
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      waited_s = std::chrono::duration<double>(Clock::now() - start).count();
      if (done == pid_) break;
      if (waited_s > timeout_s) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        reaped_ = true;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

std::string read_text(const fs::path& path) {
  std::ifstream stream(path);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

// Every file is whole: no temporary (hidden) file is left, and every JSON file parses.
void expect_only_complete_files(const fs::path& directory) {
  if (!fs::exists(directory)) return;
  for (const auto& entry : fs::recursive_directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    EXPECT_NE(name.front(), '.') << "temporary file left: " << entry.path();
    if (entry.path().extension() == ".json") {
      EXPECT_TRUE(nlohmann::json::accept(read_text(entry.path())))
          << "partial file: " << entry.path();
    }
  }
}

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           (std::string("graspless_interrupt_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
    std::ofstream(dir_ / "walled_in.json") << kWalledInGoal;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path scene() const { return dir_ / "walled_in.json"; }
  fs::path out() const { return dir_ / "out"; }
  fs::path log() const { return dir_ / "log.txt"; }

  // Starts the command, signals it `delay_s` after its handler is in place, and returns the
  // exit code; fails the test when it does not stop promptly.
  int interrupt(const std::vector<std::string>& arguments, int signal, double delay_s) {
    RunningCommand command(arguments, log());
    EXPECT_TRUE(command.wait_until_catching(signal, 30.0)) << read_text(log());
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    EXPECT_FALSE(command.exited()) << "finished before the signal: " << read_text(log());
    command.send(signal);
    double waited_s = 0.0;
    const int code = command.wait(kPromptExitS, waited_s);
    EXPECT_LT(waited_s, kPromptExitS) << read_text(log());
    return code;
  }

  fs::path dir_;
};

TEST_F(Interrupt, PlanStopsOnSigintAndWritesNothing) {
  const fs::path plan = out() / "plan.json";
  const int code = interrupt({"plan", scene().string(), "-o", plan.string(), "--time-limit", "120"},
                             SIGINT, 0.3);
  EXPECT_EQ(code, 130) << read_text(log());
  EXPECT_FALSE(fs::exists(plan));
  EXPECT_TRUE(fs::is_empty(out()));
  EXPECT_NE(read_text(log()).find("interrupted"), std::string::npos) << read_text(log());
}

TEST_F(Interrupt, PlanStopsOnSigtermAndKeepsAnEarlierPlan) {
  const fs::path plan = out() / "plan.json";
  std::ofstream(plan) << "{\"earlier\": true}\n";
  const int code = interrupt(
      {"plan", scene().string(), "-o", plan.string(), "--profile", "paper", "--time-limit", "120"},
      SIGTERM, 0.3);
  EXPECT_EQ(code, 143) << read_text(log());
  EXPECT_EQ(read_text(plan), "{\"earlier\": true}\n");
  expect_only_complete_files(out());
}

TEST_F(Interrupt, BenchKeepsTheTrialsItFinished) {
  const fs::path json = out() / "bench.json";
  // Each trial ends at its 0.25 s budget; about four have finished when the signal comes.
  const int code = interrupt({"bench", scene().string(), "--trials", "40", "--jobs", "2",
                              "--time-limit", "0.25", "--json", json.string()},
                             SIGTERM, 1.2);
  EXPECT_EQ(code, 143) << read_text(log());
  expect_only_complete_files(out());
  ASSERT_TRUE(fs::exists(json)) << read_text(log());
  const auto document = nlohmann::json::parse(read_text(json));
  const auto& trials = document.at("trials");
  EXPECT_GE(trials.size(), 1u) << document.dump(1);
  EXPECT_LT(trials.size(), 40u);
  EXPECT_EQ(document.at("summary").at("trials").get<std::size_t>(), trials.size());
  for (const auto& trial : trials) EXPECT_EQ(trial.at("reason"), "time_limit") << trial.dump();
  EXPECT_NE(read_text(log()).find("interrupted after"), std::string::npos) << read_text(log());
}

TEST_F(Interrupt, BenchWithoutJsonStopsOnSigint) {
  const int code = interrupt(
      {"bench", scene().string(), "--trials", "40", "--jobs", "1", "--time-limit", "0.25"}, SIGINT,
      0.4);
  EXPECT_EQ(code, 130) << read_text(log());
}

TEST_F(Interrupt, VerifyWhilePlanningWritesNothing) {
  const int code = interrupt(
      {"verify", scene().string(), "--out", out().string(), "--time-limit", "120"}, SIGINT, 0.3);
  EXPECT_EQ(code, 130) << read_text(log());
  EXPECT_TRUE(fs::is_empty(out()));
  EXPECT_NE(read_text(log()).find("interrupted while planning; nothing written"), std::string::npos)
      << read_text(log());
}

// Plan A plans in a blink and replays for seconds: the signal comes during the replay.
TEST_F(Interrupt, VerifyWhileReplayingKeepsOnlyThePlan) {
  RunningCommand command({"verify", kScenes + "plan_a.json", "--out", out().string()}, log());
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out() / "plan.json") && !command.exited() && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(fs::exists(out() / "plan.json")) << read_text(log());
  ASSERT_FALSE(command.exited()) << read_text(log());
  command.send(SIGTERM);
  double waited_s = 0.0;
  EXPECT_EQ(command.wait(kPromptExitS, waited_s), 143) << read_text(log());
  EXPECT_LT(waited_s, kPromptExitS);
  EXPECT_FALSE(fs::exists(out() / "trace.json")) << read_text(log());
  EXPECT_FALSE(fs::exists(out() / "report.html"));
  expect_only_complete_files(out());
}

// Once validation.json is written the report (snapshots, video) follows: a signal then must say
// what was stopped and which files were kept, not end in silence.
TEST_F(Interrupt, VerifyWhileReportingSaysWhatItKept) {
  RunningCommand command({"verify", kScenes + "plan_a.json", "--out", out().string()}, log());
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out() / "validation.json") && !command.exited() && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(fs::exists(out() / "validation.json")) << read_text(log());
  ASSERT_FALSE(command.exited()) << read_text(log());
  command.send(SIGTERM);
  double waited_s = 0.0;
  EXPECT_EQ(command.wait(kPromptExitS, waited_s), 143) << read_text(log());
  const std::string output = read_text(log());
  EXPECT_NE(output.find("interrupted while writing the report"), std::string::npos) << output;
  EXPECT_NE(output.find("kept plan.json, trace.json, validation.json"), std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(out() / "report.html"));
  expect_only_complete_files(out());
}

}  // namespace
