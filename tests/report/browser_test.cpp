// The report's 3D view in a real browser: headless Chromium (Debian's chromium, which
// tools/install-deps installs) loads report.html with #selftest, whose script draws the first
// frame, moves the slider to the last and writes into the page how many pixels changed and how
// many colours the canvas shows.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "command_runner.hpp"
#include "graspless/report/bundle.hpp"
#include "report_fixtures.hpp"
#include "test_directory.hpp"

namespace graspless::report {
namespace {

using render::testing::TestDirectory;

int number_after(const std::string& text, const std::string& key) {
  const std::smatch match = [&] {
    std::smatch m;
    std::regex_search(text, m, std::regex(key + "=([0-9]+)"));
    return m;
  }();
  return match.empty() ? -1 : std::stoi(match[1].str());
}

TEST(ReportInBrowser, TheSliderMovesTheObjectOnAPaintedCanvas) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0)
      << "chromium is not installed: run tools/install-deps";
  TestDirectory directory;
  const Plan plan = testing::push_regrasp_push_plan();
  const motion::Trace trace = testing::synthetic_trace(plan, 0.8);
  BundleOptions options;
  options.width = 320;
  options.height = 180;
  options.video = false;
  const BundleResult result = write_report_bundle(plan, &trace, nullptr, directory.path(), options);
  ASSERT_TRUE(result.report.has_value());
  for (const std::string& warning : result.warnings) ADD_FAILURE() << warning;
  const std::string command =
      "timeout 120 chromium --headless --no-sandbox --enable-unsafe-swiftshader "
      "--use-angle=swiftshader --window-size=1280,900 --dump-dom 'file://" +
      std::filesystem::absolute(*result.report).string() + "#selftest' 2>/dev/null";
  const graspless::testing::CommandResult browser = graspless::testing::run_shell(command);
  ASSERT_EQ(browser.exit_code, 0) << browser.output.substr(0, 2000);
  const std::size_t at = browser.output.find("selftest frames=");
  ASSERT_NE(at, std::string::npos) << "the view's script did not run to its end";
  const std::string verdict = browser.output.substr(at, 200);
  EXPECT_GT(number_after(verdict, "frames"), 10) << verdict;
  // The object moved 3 units and turned to a new pair of fingers: many pixels change.
  EXPECT_GT(number_after(verdict, "changed_pixels"), 500) << verdict;
  // Floor, grid, object, ghost, fingers and shading: a blank canvas has one colour.
  EXPECT_GT(number_after(verdict, "colours"), 10) << verdict;
}

}  // namespace
}  // namespace graspless::report
