#include "concord/problems/plot_explorer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "internal/js_string.h"

namespace concord::problems {

namespace {

using internal::JsString;

void Numbers(std::ostringstream& s, const std::vector<double>& v, size_t n) {
  s << "[";
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) s << ",";
    if (std::isfinite(v[i]))
      s << v[i];
    else
      s << "null";
  }
  s << "]";
}

}  // namespace

std::string PlotDataScript(const std::vector<PlotSeries>& series, const PlotOptions& o, const std::string& id) {
  std::ostringstream s;
  s.precision(7);
  // Keyed by the script's own address (the page names the file it loads), else by `id`.
  s << "(window.concordPlots = window.concordPlots || {})[document.currentScript ? document.currentScript.src : "
    << JsString(id) << "] = {\n\"title\": " << JsString(o.title) << ",\n\"x_label\": " << JsString(o.x_label)
    << ",\n\"y_label\": " << JsString(o.y_label) << ",\n\"log_y\": " << (o.log_y ? "true" : "false")
    << ",\n\"series\": [";
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries t = ThinnedForPlot(series[k], o.max_points_per_series);
    const size_t n = std::min(t.x.size(), t.y.size());
    s << (k ? ",\n" : "\n") << "{\"label\": " << JsString(t.label) << ", \"colour\": " << JsString(SeriesColour(t, k))
      << ", \"markers\": " << (t.markers ? "true" : "false") << ", \"x\": ";
    Numbers(s, t.x, n);
    s << ", \"y\": ";
    Numbers(s, t.y, n);
    s << "}";
  }
  s << "]\n};\n";
  return s.str();
}

std::string PlotExplorerScript() {
  return R"JS(// Concord figure explorer: zoom and a cursor readout for figures marked
// <figure data-plot="ID"> whose data window.concordPlots[ID] holds. Written
// for Concord; no dependencies.
(function () {
  "use strict";
  function niceStep(span) {
    var raw = span / 6, p = Math.pow(10, Math.floor(Math.log10(raw)));
    var m = [1, 2, 5, 10].find(function (q) { return q * p >= raw; });
    return m * p;
  }
  function fmt(v) {
    if (v === 0) return "0";
    var a = Math.abs(v);
    return (a >= 1e5 || a < 1e-3) ? v.toExponential(3) : String(Number(v.toPrecision(6)));
  }
  function explore(figure, data) {
    var img = figure.querySelector("img");
    var canvas = document.createElement("canvas");
    canvas.width = 720; canvas.height = 420;
    canvas.style.border = "1px solid #ccc"; canvas.style.cursor = "crosshair";
    var readout = document.createElement("div");
    readout.className = "readout";
    readout.style.fontFamily = "monospace"; readout.style.fontSize = "90%"; readout.style.minHeight = "1.3em";
    var L = 70, R = 10, T = 28, B = 40, W = canvas.width - L - R, H = canvas.height - T - B;
    var ty = function (y) { return data.log_y ? (y > 0 ? Math.log10(y) : NaN) : y; };
    var x0 = Infinity, x1 = -Infinity;
    data.series.forEach(function (s) {
      s.x.forEach(function (x) { if (x !== null) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); } });
    });
    if (!(x1 > x0)) { x0 = 0; x1 = 1; }
    var full = [x0, x1], view = [x0, x1], yr = [0, 1], drag = null;
    var g = canvas.getContext("2d");
    function yRange() {
      var lo = Infinity, hi = -Infinity;
      data.series.forEach(function (s) {
        for (var i = 0; i < s.x.length; ++i) {
          if (s.x[i] === null || s.y[i] === null || s.x[i] < view[0] || s.x[i] > view[1]) continue;
          var v = ty(s.y[i]);
          if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
        }
      });
      if (!isFinite(lo)) { lo = 0; hi = 1; }
      if (hi <= lo) { hi = lo + 1; lo -= 1; }
      var pad = 0.05 * (hi - lo);
      return [lo - pad, hi + pad];
    }
    function X(x) { return L + (x - view[0]) / (view[1] - view[0]) * W; }
    function Y(v) { return T + (yr[1] - v) / (yr[1] - yr[0]) * H; }
    function draw() {
      yr = yRange();
      g.fillStyle = "#fff"; g.fillRect(0, 0, canvas.width, canvas.height);
      g.fillStyle = "#000"; g.font = "13px sans-serif"; g.textAlign = "center";
      g.fillText(data.title, L + W / 2, 18);
      g.font = "11px sans-serif";
      var sx = niceStep(view[1] - view[0]);
      for (var t = Math.ceil(view[0] / sx) * sx; t <= view[1] + 1e-9 * sx; t += sx) {
        g.strokeStyle = "#e0e0e0"; g.beginPath(); g.moveTo(X(t), T); g.lineTo(X(t), T + H); g.stroke();
        g.fillText(fmt(t), X(t), T + H + 14);
      }
      g.fillText(data.x_label, L + W / 2, T + H + 32);
      var sy = niceStep(yr[1] - yr[0]);
      g.textAlign = "right";
      for (t = Math.ceil(yr[0] / sy) * sy; t <= yr[1] + 1e-9 * sy; t += sy) {
        g.strokeStyle = "#e0e0e0"; g.beginPath(); g.moveTo(L, Y(t)); g.lineTo(L + W, Y(t)); g.stroke();
        g.fillText(data.log_y ? "1e" + fmt(t) : fmt(t), L - 4, Y(t) + 4);
      }
      g.save(); g.beginPath(); g.rect(L, T, W, H); g.clip();
      data.series.forEach(function (s) {
        g.strokeStyle = s.colour; g.fillStyle = s.colour; g.lineWidth = 1.3;
        var open = false;
        g.beginPath();
        for (var i = 0; i < s.x.length; ++i) {
          var v = s.y[i] === null ? NaN : ty(s.y[i]);
          if (s.x[i] === null || !isFinite(v)) { open = false; continue; }
          if (s.markers) { g.fillRect(X(s.x[i]) - 1.5, Y(v) - 1.5, 3, 3); continue; }
          if (open) g.lineTo(X(s.x[i]), Y(v)); else g.moveTo(X(s.x[i]), Y(v));
          open = true;
        }
        if (!s.markers) g.stroke();
      });
      if (drag !== null) {
        g.fillStyle = "rgba(31,119,180,0.15)";
        g.fillRect(Math.min(drag[0], drag[1]), T, Math.abs(drag[1] - drag[0]), H);
      }
      g.restore();
      g.strokeStyle = "#000"; g.strokeRect(L, T, W, H);
      figure.setAttribute("data-x-range", fmt(view[0]) + "," + fmt(view[1]));
    }
    function dataX(px) { return view[0] + (px - L) / W * (view[1] - view[0]); }
    function offset(e) { var r = canvas.getBoundingClientRect(); return [e.clientX - r.left, e.clientY - r.top]; }
    canvas.addEventListener("mousedown", function (e) { var p = offset(e); drag = [p[0], p[0]]; });
    canvas.addEventListener("mousemove", function (e) {
      var p = offset(e);
      if (drag !== null) { drag[1] = p[0]; draw(); }
      var x = dataX(p[0]), best = null;
      data.series.forEach(function (s) {
        for (var i = 0; i < s.x.length; ++i) {
          if (s.x[i] === null || s.y[i] === null) continue;
          var v = ty(s.y[i]);
          if (!isFinite(v)) continue;
          var d = Math.hypot(X(s.x[i]) - p[0], Y(v) - p[1]);
          if (best === null || d < best.d) best = { d: d, s: s, x: s.x[i], y: s.y[i] };
        }
      });
      readout.textContent = data.x_label + " = " + fmt(x) +
        (best ? "   nearest: " + (best.s.label || "series") + " (" + fmt(best.x) + ", " + fmt(best.y) + ")" : "");
    });
    canvas.addEventListener("mouseup", function () {
      if (drag !== null && Math.abs(drag[1] - drag[0]) > 4) {
        var a = dataX(Math.min(drag[0], drag[1])), b = dataX(Math.max(drag[0], drag[1]));
        view = [Math.max(full[0], a), Math.min(full[1], b)];
      }
      drag = null; draw();
    });
    canvas.addEventListener("dblclick", function () { view = full.slice(); draw(); });
    // The static figure (its link, when it has one) makes way for the canvas.
    var shown = img.parentNode !== figure ? img.parentNode : img;
    shown.style.display = "none";
    figure.insertBefore(canvas, shown);
    figure.insertBefore(readout, shown);
    draw();
    return { zoom: function (a, b) { view = [a, b]; draw(); }, reset: function () { view = full.slice(); draw(); } };
  }
  function start() {
    var plots = window.concordPlots || {};
    document.querySelectorAll("figure[data-plot]").forEach(function (figure) {
      var data = plots[new URL(figure.getAttribute("data-plot"), document.baseURI).href];
      if (!data) return;
      var button = document.createElement("button");
      button.type = "button"; button.className = "explore";
      button.textContent = "zoom / read values";
      button.addEventListener("click", function () {
        button.remove();
        figure.concordExplorer = explore(figure, data);
      });
      figure.appendChild(button);
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
)JS";
}

}  // namespace concord::problems
