#pragma once

#include <string>
#include <vector>

namespace graspless::report {

// One curve. A NaN in y breaks the line (e.g. while a finger is off the object).
struct PlotSeries {
  std::string label;
  std::string color;  // any CSS colour
  bool dashed = false;
  std::vector<double> x{};
  std::vector<double> y{};
};

// A shaded range of x, e.g. a regrasp.
struct PlotBand {
  double from = 0.0;
  double to = 0.0;
};

// A horizontal reference line, e.g. a pass threshold.
struct PlotReference {
  double y = 0.0;
  std::string label;
  std::string color = "#b03030";
};

struct Plot {
  std::string title;
  std::string x_label = "time [s]";
  std::string y_label;
  std::vector<PlotSeries> series{};
  std::vector<PlotBand> bands{};
  std::string band_label;  // legend entry of the bands; none when empty
  std::vector<PlotReference> references{};
};

// An inline <svg> line chart with axes, ticks, grid, legend and the title. Each series is thinned
// to at most a few points per pixel column (first, lowest, highest, last), so long traces stay
// small while their peaks survive.
std::string svg_plot(const Plot& plot, int width = 900, int height = 280);

// Tick positions ("nice" steps of 1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target_count);

}  // namespace graspless::report
