#pragma once
// Zoom and a cursor readout for the report's time-series figures, in our own
// JavaScript (no third-party code). The figure file stays a static SVG; beside
// it, `<name>.plot.js` holds the same series as the SVG draws (thinned the
// same way, svg_plot.h), loaded with <script src> so it works from file://.
// The explorer script turns a figure marked <figure data-plot="ID"> into a
// canvas on request (data-plot names the .plot.js file, relative to the page): drag across it to zoom in time (y
// rescales to what is visible), double-click to zoom out, and the cursor's time and the nearest series' value are read
// out beneath it. The figure element keeps the shown range in data-x-range (what a browser test reads).

#include <string>
#include <vector>

#include "concord/problems/svg_plot.h"

namespace concord::problems {

// `(window.concordPlots = window.concordPlots || {})[<the script's own URL, else id>] = {...};`
// with the
// title, axis labels, log_y and each series (label, colour, markers, x, y;
// non-finite values as null), thinned as RenderSvgPlot thins them.
std::string PlotDataScript(const std::vector<PlotSeries>& series, const PlotOptions& options, const std::string& id);
// The explorer (the same text every time).
std::string PlotExplorerScript();

}  // namespace concord::problems
