#pragma once
// Line plots of time series as standalone SVG files, written by our own
// code (viewable offline in any browser): axes with ticks and numbers, axis
// labels, a title, a legend, several series, optional logarithmic y axis,
// optional equal axis scales (planar trajectories). A long line series is
// thinned to what the picture can show (PlotOptions::max_points_per_series),
// keeping each bucket's extremes, so a figure stays small however long the run.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace concord::problems {

enum class MarkerShape { kDot, kRing, kCross };

struct PlotSeries {
  PlotSeries() = default;
  PlotSeries(std::string label_text, std::vector<double> xs, std::vector<double> ys, bool as_markers = false)
      : label(std::move(label_text)), x(std::move(xs)), y(std::move(ys)), markers(as_markers) {}

  std::string label;  // empty: no legend entry
  std::vector<double> x;
  std::vector<double> y;
  bool markers = false;  // draw points (e.g. event instants) instead of a line
  std::string colour;    // CSS colour; empty: the palette's colour of the series' index
  MarkerShape marker = MarkerShape::kDot;
  double line_width = 1.5;
};

struct PlotOptions {
  std::string title;
  std::string x_label = "t (s)";
  std::string y_label;
  bool log_y = false;  // y axis log10; non-positive values are dropped
  int width_px = 720;  // picture size, pixels
  int height_px = 420;
  // One metre on x is as long as one on y (the ranges are widened to fit the
  // plot area); planar trajectories need it, or a circle is drawn as an ellipse.
  bool equal_axes = false;
  // A line series with more points is thinned to about this many (each
  // bucket's first, minimum, maximum and last point, in order); 0: never.
  int max_points_per_series = 2000;
  // A note written under the legend (e.g. "colour: start angle").
  std::string legend_note = {};
};

// The points of a line series a plot draws (ThinnedForPlot keeps both ends
// and each bucket's minimum and maximum of y, in their order).
PlotSeries ThinnedForPlot(const PlotSeries& series, int max_points);

// The colour a plot draws series `index` in: its own, else the palette's.
std::string SeriesColour(const PlotSeries& series, size_t index);

// A colour for a value in [0, 1) around the colour wheel (hsl), e.g. an
// agent's start angle / 2π.
std::string WheelColour(double fraction);

// The SVG document. Each line series becomes one <polyline> (split at
// non-finite values into several); each marker series a <g> of <circle>s.
std::string RenderSvgPlot(const std::vector<PlotSeries>& series, const PlotOptions& options);
// Writes RenderSvgPlot to `path`; throws std::runtime_error on I/O failure.
void WriteSvgPlot(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options);

// "Nice" tick positions covering [lo, hi] (about `target` of them): steps of
// 1, 2 or 5 × 10^k.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

}  // namespace concord::problems
