#include "svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "graspless/report/html_writer.hpp"

namespace graspless::report {
namespace {

// Hover tooltips per plot: one column every 15 pixels of a 900-pixel plot.
constexpr int kHoverColumns = 56;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void extend(double value) {
    if (!std::isfinite(value)) return;
    lo = std::min(lo, value);
    hi = std::max(hi, value);
  }
  bool valid() const { return lo <= hi; }
  // A flat range gets some height so the line sits in the middle rather than on an edge.
  void widen_if_flat() {
    if (hi - lo > 1e-12 * std::max(1.0, std::fabs(hi))) return;
    const double half = std::max(1.0, std::fabs(hi) * 0.1);
    lo -= half;
    hi += half;
  }
};

// Pixel area of the chart inside the SVG.
struct Frame {
  double left = 0.0;
  double top = 0.0;
  double width = 0.0;
  double height = 0.0;
  Range x;
  Range y;
  double px(double value) const { return left + (value - x.lo) / (x.hi - x.lo) * width; }
  double py(double value) const { return top + height - (value - y.lo) / (y.hi - y.lo) * height; }
};

std::string coordinate(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", value);
  return buffer;
}

// Path data of one series, thinned to first/lowest/highest/last point per pixel column.
std::string series_path(const PlotSeries& series, const Frame& frame) {
  std::string path;
  const std::size_t count = std::min(series.x.size(), series.y.size());
  bool pen_down = false;
  std::vector<std::size_t> bucket;
  long column = std::numeric_limits<long>::min();
  const auto emit = [&](std::size_t i) {
    path += pen_down ? " L" : " M";
    path += coordinate(frame.px(series.x[i])) + " " + coordinate(frame.py(series.y[i]));
    pen_down = true;
  };
  const auto flush = [&] {
    if (bucket.empty()) return;
    const auto [low, high] = std::minmax_element(
        bucket.begin(), bucket.end(),
        [&](std::size_t a, std::size_t b) { return series.y[a] < series.y[b]; });
    std::array<std::size_t, 4> picks{bucket.front(), *low, *high, bucket.back()};
    std::sort(picks.begin(), picks.end());
    const auto end = std::unique(picks.begin(), picks.end());
    for (auto it = picks.begin(); it != end; ++it) emit(*it);
    bucket.clear();
  };
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) {
      flush();
      pen_down = false;
      continue;
    }
    const long this_column = std::lround(std::floor(frame.px(series.x[i])));
    if (this_column != column) {
      flush();
      column = this_column;
    }
    bucket.push_back(i);
  }
  flush();
  return path;
}

std::string text(double x, double y, const std::string& content, const std::string& attributes) {
  return "<text x=\"" + coordinate(x) + "\" y=\"" + coordinate(y) + "\" " + attributes + ">" +
         escape_html(content) + "</text>";
}

std::string line(double x1, double y1, double x2, double y2, const std::string& attributes) {
  return "<line x1=\"" + coordinate(x1) + "\" y1=\"" + coordinate(y1) + "\" x2=\"" +
         coordinate(x2) + "\" y2=\"" + coordinate(y2) + "\" " + attributes + "/>";
}

std::string axes_and_grid(const Plot& plot, const Frame& frame) {
  std::string svg;
  for (const double tick : nice_ticks(frame.y.lo, frame.y.hi, 5)) {
    const double y = frame.py(tick);
    svg += line(frame.left, y, frame.left + frame.width, y, "class=\"grid\"");
    svg += text(frame.left - 6, y + 4, format_number(tick, 4), "text-anchor=\"end\"");
  }
  for (const double tick : nice_ticks(frame.x.lo, frame.x.hi, 8)) {
    const double x = frame.px(tick);
    svg += line(x, frame.top, x, frame.top + frame.height, "class=\"grid\"");
    svg += text(x, frame.top + frame.height + 15, format_number(tick, 4), "text-anchor=\"middle\"");
  }
  svg += "<rect class=\"axes\" x=\"" + coordinate(frame.left) + "\" y=\"" + coordinate(frame.top) +
         "\" width=\"" + coordinate(frame.width) + "\" height=\"" + coordinate(frame.height) +
         "\"/>";
  svg += text(frame.left + frame.width / 2, frame.top + frame.height + 32, plot.x_label,
              "text-anchor=\"middle\"");
  const double label_x = 14;
  const double label_y = frame.top + frame.height / 2;
  svg += text(label_x, label_y, plot.y_label,
              "text-anchor=\"middle\" transform=\"rotate(-90 " + coordinate(label_x) + " " +
                  coordinate(label_y) + ")\"");
  return svg;
}

std::string legend(const Plot& plot, double right, double y) {
  struct Entry {
    std::string label;
    std::string swatch;
  };
  std::vector<Entry> entries;
  for (const PlotSeries& series : plot.series) {
    entries.push_back({series.label, "stroke=\"" + escape_html(series.color) + "\"" +
                                         (series.dashed ? " stroke-dasharray=\"6 4\"" : "")});
  }
  for (const PlotReference& reference : plot.references) {
    entries.push_back({reference.label,
                       "stroke=\"" + escape_html(reference.color) + "\" stroke-dasharray=\"2 3\""});
  }
  std::string svg;
  double x = right;
  // Right to left, so the legend ends at the right edge whatever its length.
  if (!plot.band_label.empty()) {
    x -= 7.0 * static_cast<double>(plot.band_label.size());
    svg += text(x, y + 4, plot.band_label, "");
    x -= 22;
    svg += "<rect class=\"band\" x=\"" + coordinate(x) + "\" y=\"" + coordinate(y - 5) +
           "\" width=\"16\" height=\"10\"/>";
    x -= 14;
  }
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
    x -= 7.0 * static_cast<double>(it->label.size());
    svg += text(x, y + 4, it->label, "");
    x -= 28;
    svg += line(x, y, x + 22, y, "class=\"series\" " + it->swatch);
    x -= 14;
  }
  return svg;
}

// The value of a series nearest to x (its x must be increasing), NaN when it has none there.
double value_near(const PlotSeries& series, double x) {
  const std::size_t count = std::min(series.x.size(), series.y.size());
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto end = series.x.begin() + static_cast<std::ptrdiff_t>(count);
  const auto after = std::lower_bound(series.x.begin(), end, x);
  std::size_t index = static_cast<std::size_t>(after - series.x.begin());
  if (index == count || (index > 0 && x - series.x[index - 1] < series.x[index] - x)) --index;
  return series.y[index];
}

// Transparent columns over the chart, each with a tooltip of every series' value at its middle:
// the values on hover without any script.
std::string hover_columns(const Plot& plot, const Frame& frame) {
  std::string svg;
  for (int column = 0; column < kHoverColumns; ++column) {
    const double left = frame.left + frame.width * column / kHoverColumns;
    const double width = frame.width / kHoverColumns;
    const double x =
        frame.x.lo + (left + width / 2 - frame.left) / frame.width * (frame.x.hi - frame.x.lo);
    std::string tip = plot.x_label + ": " + format_number(x, 4);
    bool any = false;
    for (const PlotSeries& series : plot.series) {
      const double y = value_near(series, x);
      if (!std::isfinite(y)) continue;
      tip += "\n" + series.label + ": " + format_number(y, 4);
      any = true;
    }
    if (!any) continue;
    svg += "<rect class=\"hover\" x=\"" + coordinate(left) + "\" y=\"" + coordinate(frame.top) +
           "\" width=\"" + coordinate(width) + "\" height=\"" + coordinate(frame.height) +
           "\"><title>" + escape_html(tip) + "</title></rect>";
  }
  return svg;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  std::vector<double> ticks;
  if (!(hi > lo) || target_count < 1) return ticks;
  const double raw = (hi - lo) / target_count;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * decade;
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * decade >= raw) {
      step = factor * decade;
      break;
    }
  }
  for (double tick = std::ceil(lo / step - 1e-9) * step; tick <= hi + 1e-9 * step; tick += step) {
    ticks.push_back(std::fabs(tick) < 1e-12 * step ? 0.0 : tick);
  }
  return ticks;
}

std::string svg_plot(const Plot& plot, int width, int height) {
  Frame frame;
  // The title, then the legend on a row of its own (titles and legends can both be long).
  frame.left = 70;
  frame.top = 46;
  frame.width = width - frame.left - 16;
  frame.height = height - frame.top - 44;
  for (const PlotSeries& series : plot.series) {
    for (const double x : series.x) frame.x.extend(x);
    for (const double y : series.y) frame.y.extend(y);
  }
  for (const PlotReference& reference : plot.references) frame.y.extend(reference.y);

  std::string svg = "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
                    std::to_string(width) + " " + std::to_string(height) + "\" width=\"" +
                    std::to_string(width) + "\" height=\"" + std::to_string(height) +
                    "\" role=\"img\" aria-label=\"" + escape_html(plot.title) + "\">";
  svg += text(frame.left, 18, plot.title, "class=\"title\"");
  if (!frame.x.valid() || !frame.y.valid()) {
    svg += text(width / 2.0, height / 2.0, "no data", "text-anchor=\"middle\"");
    return svg + "</svg>\n";
  }
  frame.x.widen_if_flat();
  frame.y.widen_if_flat();
  const double pad = 0.05 * (frame.y.hi - frame.y.lo);
  frame.y.lo -= pad;
  frame.y.hi += pad;

  for (const PlotBand& band : plot.bands) {
    const double from = std::clamp(frame.px(band.from), frame.left, frame.left + frame.width);
    const double to = std::clamp(frame.px(band.to), frame.left, frame.left + frame.width);
    svg += "<rect class=\"band\" x=\"" + coordinate(from) + "\" y=\"" + coordinate(frame.top) +
           "\" width=\"" + coordinate(std::max(to - from, 0.5)) + "\" height=\"" +
           coordinate(frame.height) + "\"/>";
  }
  svg += axes_and_grid(plot, frame);
  for (const PlotReference& reference : plot.references) {
    const double y = frame.py(reference.y);
    svg += line(frame.left, y, frame.left + frame.width, y,
                "stroke=\"" + escape_html(reference.color) + "\" stroke-dasharray=\"2 3\"");
  }
  for (const PlotSeries& series : plot.series) {
    svg += "<path class=\"series\" d=\"" + series_path(series, frame) + "\" stroke=\"" +
           escape_html(series.color) + "\"" + (series.dashed ? " stroke-dasharray=\"6 4\"" : "") +
           "/>";
  }
  svg += legend(plot, width - 16.0, 34.0);
  svg += hover_columns(plot, frame);
  return svg + "</svg>\n";
}

}  // namespace graspless::report
