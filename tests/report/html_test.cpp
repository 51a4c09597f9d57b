#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "graspless/model/version.hpp"
#include "graspless/report/html_report.hpp"
#include "graspless/report/html_writer.hpp"
#include "graspless/validate/validate.hpp"
#include "report_fixtures.hpp"
#include "svg_plot.hpp"

namespace graspless::report {
namespace {

using testing::push_regrasp_push_plan;
using testing::synthetic_trace;

int count_of(const std::string& text, const std::string& part) {
  int count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const char* const kSections[] = {"summary", "validation", "snapshots",          "video", "plots",
                                 "plan",    "scene",      "planner-statistics", "replay"};

TEST(Html, EscapesMarkup) {
  EXPECT_EQ(escape_html("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "-");
  EXPECT_EQ(format_number(0.751), "0.751");
}

TEST(Html, Base64OfTheStandardsVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\xfe", 3)), "/wD+");
}

TEST(SvgPlot, NiceTicksCoverTheRange) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-0.3, 0.3, 3), (std::vector<double>{-0.2, 0.0, 0.2}));
  EXPECT_TRUE(nice_ticks(1.0, 1.0, 5).empty());
}

TEST(SvgPlot, NaNBreaksTheLineAndLongSeriesAreThinned) {
  PlotSeries series{.label = "s", .color = "#000", .dashed = false, .x = {}, .y = {}};
  const int count = 100000;
  for (int i = 0; i < count; ++i) {
    series.x.push_back(i * 1e-3);
    series.y.push_back(i == count / 2 ? std::numeric_limits<double>::quiet_NaN()
                                      : std::sin(i * 1e-2));
  }
  Plot plot;
  plot.title = "a <title>";
  plot.series.push_back(series);
  const std::string svg = svg_plot(plot, 900, 260);
  EXPECT_EQ(count_of(svg, " M"), 2);  // two pieces
  // At most four points per pixel column of the ~800 pixel wide chart.
  EXPECT_LT(count_of(svg, " L"), 4 * 900);
  EXPECT_TRUE(contains(svg, "a &lt;title&gt;"));
  EXPECT_TRUE(contains(svg_plot(Plot{}), "no data"));
}

TEST(SvgPlot, HoverColumnsGiveEverySeriesValueWhereThePointerIs) {
  Plot plot;
  plot.title = "two lines";
  PlotSeries a{.label = "a", .color = "#000", .dashed = false, .x = {}, .y = {}};
  PlotSeries b{.label = "b", .color = "#f00", .dashed = false, .x = {}, .y = {}};
  for (int i = 0; i <= 1000; ++i) {
    a.x.push_back(i * 0.01);
    a.y.push_back(i * 0.01);
    b.x.push_back(i * 0.01);
    b.y.push_back(i < 500 ? std::numeric_limits<double>::quiet_NaN() : 2.0 * i * 0.01);
  }
  plot.series = {a, b};
  const std::string svg = svg_plot(plot);
  const int columns = count_of(svg, "<rect class=\"hover\"");
  EXPECT_GE(columns, 40);
  // b has no values in the first half: its name is in only the columns of the second half.
  const int with_b = count_of(svg, "\nb: ");
  EXPECT_GT(with_b, columns / 3);
  EXPECT_LT(with_b, 2 * columns / 3);
  EXPECT_EQ(count_of(svg, "\na: "), columns);
  // The first column's tooltip reads x close to 0 and a equal to it.
  const std::size_t first = svg.find("<title>time [s]: ");
  ASSERT_NE(first, std::string::npos);
  const double x = std::stod(svg.substr(first + 17));
  const std::size_t a_at = svg.find("\na: ", first);
  EXPECT_LT(x, 0.2);
  EXPECT_NEAR(std::stod(svg.substr(a_at + 4)), x, 0.01);
}

TEST(HtmlReport, PlannedMotionHasEverySectionAndNoScripts) {
  const Plan plan = push_regrasp_push_plan();
  const MotionTimeline timeline(plan, nullptr);
  const std::string html = report_html(timeline, ReportContent{});
  for (const char* id : kSections) {
    EXPECT_TRUE(contains(html, std::string("<section id=\"") + id + "\">")) << id;
  }
  EXPECT_TRUE(contains(html, "not validated"));
  EXPECT_FALSE(contains(html, "<script"));
  EXPECT_FALSE(contains(html, "src=\"http"));
  // Pose plots (x, y, heading), one command plot per finger and z along the path; tilt, lift,
  // slip and friction use need a replay.
  EXPECT_EQ(count_of(html, "<svg class=\"plot\""), 3 + 2 + 1);
  EXPECT_TRUE(contains(html, "these are measured in a replay"));
}

TEST(HtmlReport, ReplayShowsVerdictChecksAndErrorPlots) {
  const Plan plan = push_regrasp_push_plan();
  const motion::Trace trace = synthetic_trace(plan, 0.8);
  const validate::Validation validation = validate::validate_trace(plan, trace);
  const MotionTimeline timeline(plan, &trace);
  ReportContent content;
  content.validation = &validation;
  const std::string html = report_html(timeline, content);
  EXPECT_TRUE(contains(html, validation.passed ? "validation passed" : "validation failed"));
  EXPECT_TRUE(contains(html, "final_position_error"));
  EXPECT_TRUE(contains(html, "max_heading_error_deg"));
  // Pose (3), errors (2), forces against commands (2), z along the path (1), tilt, lift, slip
  // and friction use (4).
  EXPECT_EQ(count_of(html, "<svg class=\"plot\""), 3 + 2 + 2 + 1 + 4);
  EXPECT_TRUE(contains(html, "pass threshold"));
  EXPECT_TRUE(contains(html, "simulated normal force"));
  EXPECT_TRUE(contains(html, "z_min"));
  EXPECT_TRUE(contains(html, "Coulomb limit"));
  EXPECT_TRUE(contains(html, "can pass 1 for a moment"));
  // Each limit plot draws the validation's threshold: tilt, lift and slip, besides the errors.
  EXPECT_EQ(count_of(html, ">pass threshold<"), 2 + 3);
}

TEST(HtmlReport, FailedChecksAreListedWithWhereTheyFailed) {
  const Plan plan = push_regrasp_push_plan();
  const MotionTimeline timeline(plan, nullptr);
  validate::Validation validation;
  validation.passed = false;
  validation.metrics[validate::Metric::kMaxTiltDeg] = 4.2;
  validation.checks.push_back({.name = "max_tilt_deg",
                               .value = 4.2,
                               .threshold = 1.0,
                               .passed = false,
                               .segment = 1,
                               .time = 3.21,
                               .first_time = 3.0,
                               .first_segment = 1});
  ReportContent content;
  content.validation = &validation;
  const std::string html = report_html(timeline, content);
  EXPECT_TRUE(contains(html, "badge fail\">validation failed"));
  EXPECT_TRUE(contains(html, "<strong>max_tilt_deg</strong> = 4.2 &gt; 1 (segment 1, t = 3.21 s)"));
  EXPECT_TRUE(contains(html, "<tr class=\"fail\">"));
}

// A report found later says which build wrote it, when, and from which command.
TEST(HtmlReport, FooterNamesTheVersionTheTimeAndTheCommand) {
  const Plan plan = push_regrasp_push_plan();
  const MotionTimeline timeline(plan, nullptr);
  ReportContent content;
  content.written_at = "2026-12-17 16:50 UTC";
  content.command_line = "graspless verify 'my scene.json' --out <here>";
  const std::string html = report_html(timeline, content);
  const std::string footer = html.substr(html.find("<footer>"));
  EXPECT_TRUE(contains(footer, "graspless " + version_string())) << footer;
  EXPECT_TRUE(contains(footer, "2026-12-17 16:50 UTC")) << footer;
  EXPECT_TRUE(contains(footer, "graspless verify &#39;my scene.json&#39; --out &lt;here&gt;"))
      << footer;
  EXPECT_FALSE(contains(report_html(timeline, ReportContent{}), "Command:"));
}

}  // namespace
}  // namespace graspless::report
