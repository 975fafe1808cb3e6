#include "concord/problems/swarm_animation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "internal/js_string.h"

namespace concord::problems {

namespace {

// A coordinate rounded to the resolution, as short text ("-1.234").
void Coordinate(std::ostringstream& s, double v, double resolution) {
  const double r = std::round(v / resolution) * resolution;
  s << (std::abs(r) < 0.5 * resolution ? 0.0 : r);
}

using internal::JsString;

}  // namespace

std::vector<size_t> SwarmFrameIndices(size_t samples, size_t robots, const SwarmAnimationOptions& o) {
  std::vector<size_t> out;
  if (samples == 0) return out;
  size_t frames = std::min<size_t>(samples, static_cast<size_t>(std::max(2, o.max_frames)));
  if (robots > 0)
    frames = std::min<size_t>(frames, std::max<size_t>(2, static_cast<size_t>(o.max_coordinates) / (2 * robots)));
  if (frames >= samples) {
    for (size_t k = 0; k < samples; ++k) out.push_back(k);
    return out;
  }
  for (size_t f = 0; f < frames; ++f) {
    const size_t k = static_cast<size_t>(
        std::llround(static_cast<double>(f) * static_cast<double>(samples - 1) / static_cast<double>(frames - 1)));
    if (out.empty() || out.back() != k) out.push_back(k);
  }
  return out;
}

std::string SwarmDataScript(const SwarmTrack& track, const SwarmAnimationOptions& o) {
  if (track.t_s.size() != track.positions.size())
    throw std::invalid_argument("SwarmDataScript: " + std::to_string(track.t_s.size()) + " times for " +
                                std::to_string(track.positions.size()) + " position samples");
  const size_t n = track.positions.empty() ? 0 : track.positions.front().size();
  for (const auto& snap : track.positions)
    if (snap.size() != n) throw std::invalid_argument("SwarmDataScript: samples with different numbers of robots");
  if (!track.goals.empty() && track.goals.size() != n)
    throw std::invalid_argument("SwarmDataScript: " + std::to_string(track.goals.size()) + " goals for " +
                                std::to_string(n) + " robots");
  if (track.obstacle_centres.size() != track.obstacle_radii_m.size())
    throw std::invalid_argument("SwarmDataScript: obstacle centres and radii differ in number");
  const std::vector<size_t> keep = SwarmFrameIndices(track.t_s.size(), n, o);
  std::ostringstream s;
  s.precision(10);
  s << "(window.concordSwarms = window.concordSwarms || []).push({\n";
  s << "\"title\": " << JsString(track.title) << ",\n\"robots\": " << n << ",\n\"samples\": " << track.t_s.size()
    << ",\n\"robot_radius_m\": " << track.robot_radius_m << ",\n\"t\": [";
  for (size_t f = 0; f < keep.size(); ++f) s << (f ? "," : "") << track.t_s[keep[f]];
  s << "],\n\"xy\": [";  // frame-major: x0,y0,x1,y1,… of every kept frame
  for (size_t f = 0; f < keep.size(); ++f) {
    s << (f ? ",\n" : "");
    for (size_t i = 0; i < n; ++i) {
      s << (i ? "," : "");
      Coordinate(s, track.positions[keep[f]][i].x(), o.resolution_m);
      s << ",";
      Coordinate(s, track.positions[keep[f]][i].y(), o.resolution_m);
    }
  }
  s << "],\n\"goals\": [";
  for (size_t i = 0; i < track.goals.size(); ++i) {
    s << (i ? "," : "");
    Coordinate(s, track.goals[i].x(), o.resolution_m);
    s << ",";
    Coordinate(s, track.goals[i].y(), o.resolution_m);
  }
  s << "],\n\"obstacles\": [";
  for (size_t k = 0; k < track.obstacle_centres.size(); ++k) {
    s << (k ? "," : "") << "[";
    Coordinate(s, track.obstacle_centres[k].x(), o.resolution_m);
    s << ",";
    Coordinate(s, track.obstacle_centres[k].y(), o.resolution_m);
    s << "," << track.obstacle_radii_m[k] << "]";
  }
  s << "]\n});\n";
  return s.str();
}

std::string SwarmPlayerScript() {
  return R"JS(// Concord swarm player: draws window.concordSwarms into each .concord-swarm
// element (canvas, play/pause, scrub bar). Written for Concord; no dependencies.
(function () {
  "use strict";
  function colourOf(fraction) {
    fraction -= Math.floor(fraction);
    return "hsl(" + (Math.round(360 * fraction) % 360) + ",80%,42%)";
  }
  function makePlayer(host, data) {
    var n = data.robots, frames = data.t.length;
    var xs = data.xy;
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    function widen(x, y, r) {
      lo[0] = Math.min(lo[0], x - r); lo[1] = Math.min(lo[1], y - r);
      hi[0] = Math.max(hi[0], x + r); hi[1] = Math.max(hi[1], y + r);
    }
    for (var k = 0; k < xs.length; k += 2) widen(xs[k], xs[k + 1], 0);
    for (k = 0; k < data.goals.length; k += 2) widen(data.goals[k], data.goals[k + 1], 0);
    data.obstacles.forEach(function (o) { widen(o[0], o[1], o[2]); });
    if (!isFinite(lo[0])) { lo = [-1, -1]; hi = [1, 1]; }
    var pad = 0.05 * Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-3);
    lo[0] -= pad; lo[1] -= pad; hi[0] += pad; hi[1] += pad;
    // Colour by start angle about the swarm's centre, as the plane figure.
    var cx = 0, cy = 0;
    for (var i = 0; i < n; ++i) { cx += xs[2 * i]; cy += xs[2 * i + 1]; }
    cx /= Math.max(1, n); cy /= Math.max(1, n);
    var colours = [];
    for (i = 0; i < n; ++i)
      colours.push(colourOf((Math.atan2(xs[2 * i + 1] - cy, xs[2 * i] - cx) + 2 * Math.PI) / (2 * Math.PI)));

    host.innerHTML = "";
    var title = document.createElement("div");
    title.textContent = data.title + " (" + n + " robots, " + frames + " of " + data.samples + " samples)";
    var canvas = document.createElement("canvas");
    canvas.width = 640; canvas.height = 480;
    canvas.style.border = "1px solid #ccc";
    var bar = document.createElement("div");
    var button = document.createElement("button");
    button.type = "button";
    var scrub = document.createElement("input");
    scrub.type = "range"; scrub.min = 0; scrub.max = frames - 1; scrub.step = 1; scrub.value = 0;
    scrub.style.width = "420px";
    scrub.setAttribute("aria-label", "time");
    var label = document.createElement("span");
    bar.appendChild(button); bar.appendChild(scrub); bar.appendChild(label);
    host.appendChild(title); host.appendChild(canvas); host.appendChild(bar);

    var g = canvas.getContext("2d");
    // Equal scales on both axes.
    var scale = Math.min(canvas.width / (hi[0] - lo[0]), canvas.height / (hi[1] - lo[1]));
    var ox = 0.5 * (canvas.width - scale * (hi[0] - lo[0])), oy = 0.5 * (canvas.height - scale * (hi[1] - lo[1]));
    function X(x) { return ox + (x - lo[0]) * scale; }
    function Y(y) { return canvas.height - oy - (y - lo[1]) * scale; }
    var radius = Math.max(1.5, data.robot_radius_m * scale);
    var frame = 0, timer = null;
    function draw() {
      g.fillStyle = "#fff"; g.fillRect(0, 0, canvas.width, canvas.height);
      g.strokeStyle = "#999"; g.lineWidth = 1;
      data.obstacles.forEach(function (o) {
        g.beginPath(); g.arc(X(o[0]), Y(o[1]), Math.max(2, o[2] * scale), 0, 2 * Math.PI); g.stroke();
      });
      g.strokeStyle = "#bbb";
      for (var k = 0; k < data.goals.length; k += 2) {
        var gx = X(data.goals[k]), gy = Y(data.goals[k + 1]);
        g.beginPath(); g.moveTo(gx - 3, gy - 3); g.lineTo(gx + 3, gy + 3);
        g.moveTo(gx - 3, gy + 3); g.lineTo(gx + 3, gy - 3); g.stroke();
      }
      var base = frame * 2 * n;
      for (var i = 0; i < n; ++i) {
        g.fillStyle = colours[i];
        g.beginPath(); g.arc(X(xs[base + 2 * i]), Y(xs[base + 2 * i + 1]), radius, 0, 2 * Math.PI); g.fill();
      }
      label.textContent = " t = " + data.t[frame].toFixed(2) + " s";
      scrub.value = frame;
      host.setAttribute("data-frame", String(frame));
    }
    function stop() {
      if (timer !== null) clearInterval(timer);
      timer = null;
      button.textContent = "play";
      host.setAttribute("data-playing", "false");
    }
    function play() {
      if (frame >= frames - 1) frame = 0;
      button.textContent = "pause";
      host.setAttribute("data-playing", "true");
      timer = setInterval(function () {
        if (frame >= frames - 1) { stop(); return; }
        frame += 1;
        draw();
      }, 40);
    }
    button.addEventListener("click", function () { if (timer === null) play(); else stop(); });
    scrub.addEventListener("input", function () { stop(); frame = Number(scrub.value); draw(); });
    stop();
    draw();
    return { play: play, stop: stop, frame: function () { return frame; } };
  }
  function start() {
    var hosts = document.querySelectorAll(".concord-swarm");
    var data = window.concordSwarms || [];
    window.concordSwarmPlayers = [];
    for (var h = 0; h < hosts.length && h < data.length; ++h)
      window.concordSwarmPlayers.push(makePlayer(hosts[h], data[h]));
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
)JS";
}

}  // namespace concord::problems
