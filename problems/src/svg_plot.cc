#include "concord/problems/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "concord/io/atomic_file.h"
#include "concord/problems/results_writer.h"

namespace concord::problems {

namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

// SVG text uses the same escaping as the HTML index.
std::string Escape(const std::string& s) { return HtmlEscape(s); }

std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string TickLabel(double v, double step) {
  if (std::abs(v) < 1e-12 * std::max(1.0, std::abs(step))) v = 0.0;
  std::ostringstream s;
  const double mag = std::max(std::abs(v), std::abs(step));
  if (mag != 0 && (mag >= 1e5 || mag < 1e-3)) {
    s << std::setprecision(3) << std::scientific << v;
  } else {
    s << std::setprecision(6) << v;
  }
  return s.str();
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * p;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

std::string RenderSvgPlot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  const double W = o.width_px, H = o.height_px;
  const double left = 78, right = 170, top = 36, bottom = 52;
  const double pw = W - left - right, ph = H - top - bottom;
  auto ty = [&](double y) { return o.log_y ? std::log10(y) : y; };
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const PlotSeries& s : series) {
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && s.y[i] <= 0)) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, ty(s.y[i]));
      ymax = std::max(ymax, ty(s.y[i]));
    }
  }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (xmax <= xmin) xmax = xmin + 1;
  if (ymax <= ymin) {
    const double d = std::max(1e-12, std::abs(ymin) * 0.1 + (o.log_y ? 0.5 : 0.0) + (ymin == 0 ? 1.0 : 0.0));
    ymin -= d;
    ymax += d;
  } else {
    const double pad = 0.05 * (ymax - ymin);
    ymin -= pad;
    ymax += pad;
  }
  auto X = [&](double x) { return left + (x - xmin) / (xmax - xmin) * pw; };
  auto Y = [&](double y) { return top + (ymax - ty(y)) / (ymax - ymin) * ph; };
  auto Yt = [&](double yt) { return top + (ymax - yt) / (ymax - ymin) * ph; };

  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << Escape(o.title)
    << "</text>\n";
  s << "<g class=\"axes\" stroke=\"black\" fill=\"none\"><rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw
    << "\" height=\"" << ph << "\"/></g>\n";
  // x ticks
  const std::vector<double> xt = NiceTicks(xmin, xmax);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  s << "<g class=\"xticks\">\n";
  for (double t : xt) {
    const double px = X(t);
    s << "<line x1=\"" << Num(px) << "\" y1=\"" << top + ph << "\" x2=\"" << Num(px) << "\" y2=\"" << top + ph + 5
      << "\" stroke=\"black\"/><line x1=\"" << Num(px) << "\" y1=\"" << top << "\" x2=\"" << Num(px) << "\" y2=\""
      << top + ph << "\" stroke=\"#e0e0e0\"/><text x=\"" << Num(px) << "\" y=\"" << top + ph + 18
      << "\" text-anchor=\"middle\">" << TickLabel(t, xstep) << "</text>\n";
  }
  s << "</g>\n<g class=\"yticks\">\n";
  std::vector<double> yt;
  if (o.log_y) {
    for (double e = std::ceil(ymin); e <= std::floor(ymax); e += 1.0) yt.push_back(e);
    if (yt.size() > 10) {
      std::vector<double> thin;
      const int every = static_cast<int>(std::ceil(yt.size() / 8.0));
      for (size_t i = 0; i < yt.size(); i += every) thin.push_back(yt[i]);
      yt = thin;
    }
    if (yt.empty()) yt.push_back(std::floor(ymax));
  } else {
    yt = NiceTicks(ymin, ymax);
  }
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : yt) {
    const double py = Yt(t);
    if (py < top - 0.5 || py > top + ph + 0.5) continue;
    const std::string label = o.log_y ? "1e" + TickLabel(t, 1.0) : TickLabel(t, ystep);
    s << "<line x1=\"" << left - 5 << "\" y1=\"" << Num(py) << "\" x2=\"" << left << "\" y2=\"" << Num(py)
      << "\" stroke=\"black\"/><line x1=\"" << left << "\" y1=\"" << Num(py) << "\" x2=\"" << left + pw << "\" y2=\""
      << Num(py) << "\" stroke=\"#e0e0e0\"/><text x=\"" << left - 8 << "\" y=\"" << Num(py + 4)
      << "\" text-anchor=\"end\">" << label << "</text>\n";
  }
  s << "</g>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << Escape(o.x_label)
    << "</text>\n";
  s << "<text x=\"18\" y=\"" << top + ph / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << top + ph / 2
    << ")\">" << Escape(o.y_label + (o.log_y ? " (log scale)" : "")) << "</text>\n";
  // series
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& sr = series[k];
    const char* colour = kColours[k % 10];
    const size_t n = std::min(sr.x.size(), sr.y.size());
    if (sr.markers) {
      s << "<g class=\"series\" fill=\"" << colour << "\">";
      for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i]) || (o.log_y && sr.y[i] <= 0)) continue;
        s << "<circle cx=\"" << Num(X(sr.x[i])) << "\" cy=\"" << Num(Y(sr.y[i])) << "\" r=\"2\"/>";
      }
      s << "</g>\n";
      continue;
    }
    std::ostringstream pts;
    int count = 0;
    auto flush = [&]() {
      if (count > 0)
        s << "<polyline class=\"series\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\""
          << pts.str() << "\"/>\n";
      pts.str("");
      count = 0;
    };
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i]) || (o.log_y && sr.y[i] <= 0)) {
        flush();
        continue;
      }
      pts << (count ? " " : "") << Num(X(sr.x[i])) << "," << Num(Y(sr.y[i]));
      ++count;
    }
    flush();
  }
  // legend
  s << "<g class=\"legend\">\n";
  for (size_t k = 0; k < series.size(); ++k) {
    const double ly = top + 10 + 18.0 * static_cast<double>(k);
    const double lx = left + pw + 12;
    s << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 22 << "\" y2=\"" << ly << "\" stroke=\""
      << kColours[k % 10] << "\" stroke-width=\"2\"/><text x=\"" << lx + 28 << "\" y=\"" << ly + 4 << "\">"
      << Escape(series[k].label) << "</text>\n";
  }
  s << "</g>\n</svg>\n";
  return s.str();
}

void WriteSvgPlot(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options) {
  io::WriteFileAtomically(path, RenderSvgPlot(series, options));
}

}  // namespace concord::problems
