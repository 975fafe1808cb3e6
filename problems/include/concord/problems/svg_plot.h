#pragma once
// Line plots of time series as standalone SVG files, written by our own
// code (viewable offline in any browser): axes with ticks and numbers, axis
// labels, a title, a legend, several series, optional logarithmic y axis.

#include <string>
#include <vector>

namespace concord::problems {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  bool markers = false;  // draw points (e.g. event instants) instead of a line
};

struct PlotOptions {
  std::string title;
  std::string x_label = "t (s)";
  std::string y_label;
  bool log_y = false;  // y axis log10; non-positive values are dropped
  int width_px = 720;  // picture size, pixels
  int height_px = 420;
};

// The SVG document. Each line series becomes one <polyline> (split at
// non-finite values into several); each marker series a <g> of <circle>s.
std::string RenderSvgPlot(const std::vector<PlotSeries>& series, const PlotOptions& options);
// Writes RenderSvgPlot to `path`; throws std::runtime_error on I/O failure.
void WriteSvgPlot(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options);

// "Nice" tick positions covering [lo, hi] (about `target` of them): steps of
// 1, 2 or 5 × 10^k.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

}  // namespace concord::problems
