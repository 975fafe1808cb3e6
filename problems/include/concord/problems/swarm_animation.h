#pragma once
// An animation of planar robots for the report pages: a data script (the
// positions, thinned to what a canvas can show) and a player script (our own
// JavaScript: a canvas, play / pause and a scrub bar), both plain files loaded
// with <script src>, so a page works offline from file:// (no fetch, no
// third-party code).
//
// A page shows it with
//   <div class="concord-swarm"></div>
//   <script src="swarm_data.js"></script><script src="swarm_player.js"></script>
// The player fills every .concord-swarm element with the next data set that
// the data scripts pushed to window.concordSwarms, and keeps the frame shown in
// the element's data-frame attribute (what a browser test reads).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace concord::problems {

struct SwarmTrack {
  std::string title;
  std::vector<double> t_s;                              // sample times
  std::vector<std::vector<Eigen::Vector2d>> positions;  // positions[k][i]: robot i at t_s[k], m
  std::vector<Eigen::Vector2d> goals;                   // one per robot (may be empty)
  std::vector<Eigen::Vector2d> obstacle_centres;
  std::vector<double> obstacle_radii_m;
  double robot_radius_m = 0.0;  // drawn size of a robot (half the safety distance)
};

struct SwarmAnimationOptions {
  int max_frames = 400;           // at most this many frames (evenly spaced samples, the last one kept)
  long max_coordinates = 250000;  // and at most this many numbers for the positions (frames · N · 2)
  double resolution_m = 1e-3;     // positions written rounded to this
};

// The sample indices the animation keeps: evenly spaced, the first and the
// last always, at most max_frames and max_coordinates / (2N) of them.
std::vector<size_t> SwarmFrameIndices(size_t samples, size_t robots, const SwarmAnimationOptions& options);

// `(window.concordSwarms = window.concordSwarms || []).push({...});`
// Throws std::invalid_argument when the track's sizes disagree.
std::string SwarmDataScript(const SwarmTrack& track, const SwarmAnimationOptions& options = {});
// The player (the same text every time).
std::string SwarmPlayerScript();

}  // namespace concord::problems
