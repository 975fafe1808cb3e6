#include "concord/problems/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

#include "internal/mersenne_twister.h"

namespace concord::problems {
namespace {

using Point = std::pair<double, double>;
using ordered = nlohmann::ordered_json;
constexpr double kSafetyDistance = 0.1;  // D_s of Section 6.4, m

struct Obstacle {
  Point centre;
  double radius;
};

double Distance(const Point& a, const Point& b) { return std::hypot(a.first - b.first, a.second - b.second); }

// A point in the square [−h, h]² at least `separation` from every point of
// `taken` and `clearance` beyond every obstacle's edge (rejection sampling,
// two uniforms per candidate: x, then y).
Point Draw(internal::MersenneTwister& rng, double h, double separation, const std::vector<Point>& taken,
           const std::vector<Obstacle>& obstacles, double clearance) {
  for (long attempt = 0; attempt < 1'000'000; ++attempt) {
    const Point p{rng.Uniform(-h, h), rng.Uniform(-h, h)};
    const bool apart =
        std::all_of(taken.begin(), taken.end(), [&](const Point& q) { return Distance(p, q) >= separation; });
    const bool clear = std::all_of(obstacles.begin(), obstacles.end(),
                                   [&](const Obstacle& o) { return Distance(p, o.centre) >= o.radius + clearance; });
    if (apart && clear) return p;
  }
  throw std::invalid_argument("scene generator: no room for " + std::to_string(taken.size() + 1) +
                              " points at separation " + std::to_string(separation) + " m in a square of side " +
                              std::to_string(2 * h) + " m");
}

// A point within `range` of `centre` (uniform on the disc), inside the
// square [−h, h]², with the same separation and clearance rules as Draw();
// when the disc has no room left, the square (Draw) is used.
Point DrawNear(internal::MersenneTwister& rng, const Point& centre, double range, double h, double separation,
               const std::vector<Point>& taken, const std::vector<Obstacle>& obstacles, double clearance) {
  for (long attempt = 0; attempt < 100'000; ++attempt) {
    const Point p{centre.first + rng.Uniform(-range, range), centre.second + rng.Uniform(-range, range)};
    if (Distance(p, centre) > range || std::abs(p.first) > h || std::abs(p.second) > h) continue;
    const bool apart =
        std::all_of(taken.begin(), taken.end(), [&](const Point& q) { return Distance(p, q) >= separation; });
    const bool clear = std::all_of(obstacles.begin(), obstacles.end(),
                                   [&](const Obstacle& o) { return Distance(p, o.centre) >= o.radius + clearance; });
    if (apart && clear) return p;
  }
  return Draw(rng, h, separation, taken, obstacles, clearance);
}

// At rest every barrier (6.15) is √(2(α_i+α_j)(‖Δp‖ − D)) > 0 iff ‖Δp‖ > D.
void CheckStartsSafe(const std::vector<Point>& starts, const std::vector<Obstacle>& obstacles) {
  for (size_t i = 0; i < starts.size(); ++i) {
    for (size_t j = i + 1; j < starts.size(); ++j)
      if (!(Distance(starts[i], starts[j]) > kSafetyDistance))
        throw std::invalid_argument("scene generator: robots " + std::to_string(i) + " and " + std::to_string(j) +
                                    " start within D_s");
    for (const Obstacle& o : obstacles)
      if (!(Distance(starts[i], o.centre) > kSafetyDistance + o.radius))
        throw std::invalid_argument("scene generator: robot " + std::to_string(i) +
                                    " starts within D_s of an obstacle");
  }
}

ordered Scene(const std::string& name, const std::string& description, const std::vector<Point>& starts,
              const std::vector<Point>& goals, double horizon_s, double gamma, double max_speed,
              const std::vector<double>& speeds, double max_acceleration, const std::vector<Obstacle>& obstacles,
              const std::string& qp) {
  CheckStartsSafe(starts, obstacles);
  const int n = static_cast<int>(starts.size());
  ordered agents = ordered::array();
  for (int i = 0; i < n; ++i) {
    ordered a = {{"x0", {starts[i].first, starts[i].second, 0, 0}}};
    if (!speeds.empty()) a["max_speed"] = speeds[i];
    agents.push_back(a);
  }
  ordered offsets = ordered::array();
  for (const Point& g : goals) offsets.push_back({g.first, g.second});
  ordered controller = {{"kind", "lqr_zbf_qp"},
                        {"safety_distance", kSafetyDistance},
                        {"gamma", gamma},
                        {"offsets", offsets},
                        {"goal_tolerance", 0.1}};
  if (!obstacles.empty()) {
    ordered obs = ordered::array();
    for (const Obstacle& o : obstacles)
      obs.push_back({{"position", {o.centre.first, o.centre.second}}, {"radius", o.radius}});
    controller["obstacles"] = obs;
  }
  if (!qp.empty()) controller["qp"] = qp;
  return {{"name", name},
          {"chapter", 6},
          {"description", description},
          {"time", {{"step_s", 0.01}, {"horizon_s", horizon_s}}},
          {"model", {{"kind", "double_integrator"}, {"max_acceleration", max_acceleration}, {"max_speed", max_speed}}},
          {"agents", agents},
          {"graph", {{"directed", false}, {"generator", "ring"}, {"b", std::vector<int>(n, 1)}}},
          {"leader", {{"kind", "setpoint"}, {"value", {0, 0, 0, 0}}}},
          {"controller", controller},
          {"design",
           {{"Q", {{0.05, 0, 0, 0}, {0, 0.05, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},  // (6.25)
            {"R", {{1, 0}, {0, 1}}}}},                                              // (6.26)
          {"output", {{"csv_every", std::max(1, n / 2)}}}};
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene generator: " + what);
}

}  // namespace

std::string SwapScene(const SwapSceneSpec& s, const std::string& name) {
  Require(s.agents >= 1 && s.radius_m > 0 && s.horizon_s > 0 && s.gamma > 0 && s.jitter_slots >= 0,
          "swap: needs agents ≥ 1 and a positive radius, horizon and gamma");
  internal::MersenneTwister rng(s.seed);
  std::vector<Point> starts, goals;
  for (int i = 0; i < s.agents; ++i) {
    const double a = 2 * M_PI * (i + rng.Uniform(-s.jitter_slots, s.jitter_slots)) / s.agents;
    const double x = s.radius_m * std::cos(a), y = s.radius_m * std::sin(a);
    starts.push_back({x, y});
    goals.push_back({-x, -y});
  }
  return Scene(name.empty() ? "ch6_swap_n" + std::to_string(s.agents) + "_seed" + std::to_string(s.seed) : name,
               std::to_string(s.agents) + " robots on a circle of radius " + std::to_string(s.radius_m) +
                   " m swap to the antipodal points (seed " + std::to_string(s.seed) + ")",
               starts, goals, s.horizon_s, s.gamma, 0.5, {}, 1.0, {}, "")
      .dump();
}

std::string CrowdScene(const CrowdSceneSpec& s, const std::string& name) {
  Require(s.agents >= 1 && s.half_width_m > 0 && s.min_separation_m > kSafetyDistance && s.horizon_s > 0 && s.gamma > 0,
          "crowd: needs agents ≥ 1, a positive half width, horizon and gamma, and a separation > D_s = 0.1 m");
  internal::MersenneTwister rng(s.seed);
  std::vector<Point> starts, goals;
  for (int i = 0; i < s.agents; ++i) starts.push_back(Draw(rng, s.half_width_m, s.min_separation_m, starts, {}, 0));
  for (int i = 0; i < s.agents; ++i) goals.push_back(Draw(rng, s.half_width_m, s.min_separation_m, goals, {}, 0));
  return Scene(name.empty() ? "ch6_crowd_n" + std::to_string(s.agents) + "_seed" + std::to_string(s.seed) : name,
               std::to_string(s.agents) + " robots from random starts to random goals (seed " + std::to_string(s.seed) +
                   ")",
               starts, goals, s.horizon_s, s.gamma, 0.5, {}, 1.0, {}, "")
      .dump();
}

std::string RandomScene(const RandomSceneSpec& s, const std::string& name) {
  Require(s.min_agents >= 1 && s.max_agents >= s.min_agents, "random: needs 1 ≤ min_agents ≤ max_agents");
  Require(s.area_per_agent_m2 > 0 && s.min_separation_m > kSafetyDistance && s.max_obstacles >= 0 &&
              s.obstacle_radius_min_m >= 0 && s.obstacle_radius_max_m >= s.obstacle_radius_min_m &&
              s.obstacle_clearance_m > kSafetyDistance && s.speed_min > 0 && s.speed_max >= s.speed_min &&
              s.max_acceleration > 0 && s.horizon_s > 0 && s.gamma > 0,
          "random: positive area, separation and clearance above D_s = 0.1 m, ordered ranges, positive speeds, "
          "acceleration, horizon and gamma");
  Require(s.qp == "distributed" || s.qp == "centralized" || s.qp == "alternate",
          "random: qp must be distributed, centralized or alternate, got '" + s.qp + "'");
  // alternate: odd seeds distributed, even seeds centralized.
  const std::string qp = s.qp != "alternate" ? s.qp : (s.seed % 2 == 1 ? "distributed" : "centralized");
  Require(s.goal_range_m >= 0, "random: goal_range_m must be ≥ 0");
  internal::MersenneTwister rng(s.seed);
  const double u = rng.Random();
  const int span = s.max_agents - s.min_agents;
  const int n = s.log_uniform_agents
                    ? std::clamp(static_cast<int>(std::lround(std::exp(
                                     std::log(s.min_agents) + u * (std::log(s.max_agents) - std::log(s.min_agents))))),
                                 s.min_agents, s.max_agents)
                    : s.min_agents + std::min(span, static_cast<int>(u * (span + 1)));
  const double h = 0.5 * std::sqrt(n * s.area_per_agent_m2);
  const int count = std::min(s.max_obstacles, static_cast<int>(rng.Random() * (s.max_obstacles + 1)));
  std::vector<Obstacle> obstacles;
  for (int k = 0; k < count; ++k) {
    const Point c{rng.Uniform(-h, h), rng.Uniform(-h, h)};
    obstacles.push_back({c, rng.Uniform(s.obstacle_radius_min_m, s.obstacle_radius_max_m)});
  }
  std::vector<Point> starts, goals;
  for (int i = 0; i < n; ++i)
    starts.push_back(Draw(rng, h, s.min_separation_m, starts, obstacles, s.obstacle_clearance_m));
  for (int i = 0; i < n; ++i)
    goals.push_back(s.goal_range_m > 0 ? DrawNear(rng, starts[i], s.goal_range_m, h, s.min_separation_m, goals,
                                                  obstacles, s.obstacle_clearance_m)
                                       : Draw(rng, h, s.min_separation_m, goals, obstacles, s.obstacle_clearance_m));
  std::vector<double> speeds;
  for (int i = 0; i < n; ++i) speeds.push_back(rng.Uniform(s.speed_min, s.speed_max));
  return Scene(name.empty() ? "ch6_random_seed" + std::to_string(s.seed) : name,
               std::to_string(n) + " robots, " + std::to_string(count) + " obstacles, random starts, goals within " +
                   std::to_string(s.goal_range_m) + " m and speed limits (seed " + std::to_string(s.seed) + ")",
               starts, goals, s.horizon_s, s.gamma, s.speed_max, speeds, s.max_acceleration, obstacles, qp)
      .dump();
}

}  // namespace concord::problems
