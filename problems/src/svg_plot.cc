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

// Legend swatch and points for a marker series.
void Marker(std::ostringstream& s, MarkerShape shape, double x, double y, const std::string& colour) {
  switch (shape) {
    case MarkerShape::kDot:
      s << "<circle cx=\"" << Num(x) << "\" cy=\"" << Num(y) << "\" r=\"2\"/>";
      break;
    case MarkerShape::kRing:
      s << "<circle cx=\"" << Num(x) << "\" cy=\"" << Num(y) << "\" r=\"3\" fill=\"none\" stroke=\"" << colour
        << "\"/>";
      break;
    case MarkerShape::kCross:
      s << "<path d=\"M" << Num(x - 3) << "," << Num(y - 3) << "L" << Num(x + 3) << "," << Num(y + 3) << "M"
        << Num(x - 3) << "," << Num(y + 3) << "L" << Num(x + 3) << "," << Num(y - 3) << "\" stroke=\"" << colour
        << "\" stroke-width=\"1.2\"/>";
      break;
  }
}

}  // namespace

std::string SeriesColour(const PlotSeries& series, size_t index) {
  return series.colour.empty() ? kColours[index % 10] : series.colour;
}

std::string WheelColour(double fraction) {
  fraction -= std::floor(fraction);
  std::ostringstream s;
  s << "hsl(" << static_cast<int>(std::lround(360.0 * fraction)) % 360 << ",80%,42%)";
  return s.str();
}

PlotSeries ThinnedForPlot(const PlotSeries& series, int max_points) {
  const size_t n = std::min(series.x.size(), series.y.size());
  if (series.markers || max_points <= 0 || n <= static_cast<size_t>(max_points)) return series;
  PlotSeries out = series;
  out.x.clear();
  out.y.clear();
  const size_t buckets = std::max<size_t>(1, static_cast<size_t>(max_points) / 4);
  std::vector<size_t> keep;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    if (lo >= hi) continue;
    size_t imin = lo, imax = lo, ibad = n;
    for (size_t i = lo; i < hi; ++i) {
      if (!std::isfinite(series.y[i]) || !std::isfinite(series.x[i])) {
        if (ibad == n) ibad = i;
        continue;
      }
      if (!std::isfinite(series.y[imin]) || series.y[i] < series.y[imin]) imin = i;
      if (!std::isfinite(series.y[imax]) || series.y[i] > series.y[imax]) imax = i;
    }
    std::vector<size_t> k = {lo, imin, imax, hi - 1};
    if (ibad != n) k.push_back(ibad);
    std::sort(k.begin(), k.end());
    for (size_t i : k)
      if (keep.empty() || keep.back() != i) keep.push_back(i);
  }
  for (size_t i : keep) {
    out.x.push_back(series.x[i]);
    out.y.push_back(series.y[i]);
  }
  return out;
}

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

std::string RenderSvgPlot(const std::vector<PlotSeries>& given, const PlotOptions& o) {
  std::vector<PlotSeries> series;
  series.reserve(given.size());
  for (const PlotSeries& g : given) series.push_back(ThinnedForPlot(g, o.max_points_per_series));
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
  if (o.equal_axes && !o.log_y) {
    // Widen the range that needs fewer units per pixel, about its centre.
    const double xpad = 0.05 * (xmax - xmin);
    xmin -= xpad;
    xmax += xpad;
    const double units_per_px = std::max((xmax - xmin) / pw, (ymax - ymin) / ph);
    const double xc = 0.5 * (xmin + xmax), yc = 0.5 * (ymin + ymax);
    xmin = xc - 0.5 * units_per_px * pw;
    xmax = xc + 0.5 * units_per_px * pw;
    ymin = yc - 0.5 * units_per_px * ph;
    ymax = yc + 0.5 * units_per_px * ph;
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
    const std::string colour = sr.colour.empty() ? kColours[k % 10] : sr.colour;
    const size_t n = std::min(sr.x.size(), sr.y.size());
    if (sr.markers) {
      s << "<g class=\"series\" fill=\"" << colour << "\">";
      for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i]) || (o.log_y && sr.y[i] <= 0)) continue;
        Marker(s, sr.marker, X(sr.x[i]), Y(sr.y[i]), colour);
      }
      s << "</g>\n";
      continue;
    }
    std::ostringstream pts;
    int count = 0;
    auto flush = [&]() {
      if (count > 0)
        s << "<polyline class=\"series\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\""
          << Num(sr.line_width) << "\" points=\"" << pts.str() << "\"/>\n";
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
  // Only labelled series get an entry (a swarm's robots have none).
  s << "<g class=\"legend\">\n";
  int row = 0;
  const double lx = left + pw + 12;
  for (size_t k = 0; k < series.size(); ++k) {
    if (series[k].label.empty()) continue;
    const double ly = top + 10 + 18.0 * row++;
    const std::string colour = series[k].colour.empty() ? kColours[k % 10] : series[k].colour;
    if (series[k].markers && series[k].marker == MarkerShape::kDot) {
      s << "<rect x=\"" << lx + 8 << "\" y=\"" << ly - 3 << "\" width=\"6\" height=\"6\" fill=\"" << colour << "\"/>";
    } else if (series[k].markers) {
      s << "<g fill=\"" << colour << "\">";
      Marker(s, series[k].marker, lx + 11, ly, colour);
      s << "</g>";
    } else {
      s << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 22 << "\" y2=\"" << ly << "\" stroke=\""
        << colour << "\" stroke-width=\"2\"/>";
    }
    s << "<text x=\"" << lx + 28 << "\" y=\"" << ly + 4 << "\">" << Escape(series[k].label) << "</text>\n";
  }
  if (!o.legend_note.empty())
    s << "<text x=\"" << lx << "\" y=\"" << top + 14 + 18.0 * row << "\" font-size=\"11\">" << Escape(o.legend_note)
      << "</text>\n";
  s << "</g>\n</svg>\n";
  return s.str();
}

void WriteSvgPlot(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options) {
  io::WriteFileAtomically(path, RenderSvgPlot(series, options));
}

}  // namespace concord::problems
