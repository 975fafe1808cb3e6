#pragma once
// Chapter 6 scenes made from a seed: the planar double integrators (6.1)
// under the LQR consensus law (6.3) and the ZBF-QP (6.24), with the Section
// 6.4 constants (α = 1 m/s², β = 0.5 m/s unless drawn, D_s = 0.1 m,
// Q, R of (6.25)–(6.26), T = 0.01 s), as problem-file text (JSON, which the
// problem loader reads as YAML: LoadProblemString).
//
//  * SwapScene: N robots on a circle swap to the antipodal points (an angular
//    jitter of ±jitter slots breaks the symmetry that deadlocks any barrier
//    method);
//  * CrowdScene: N robots from random starts to random goals in a square,
//    starts and goals each at least min_separation apart;
//  * RandomScene: the Monte-Carlo campaign's scene — N, the square, starts,
//    goals, static obstacles and the speed limits β_i all drawn from the seed.
//
// The random numbers are Python's random.Random(seed) stream (MT19937 with
// Python's seeding), so SwapScene and CrowdScene reproduce the shipped
// problems/data/ch6_swap_n*.yaml and ch6_crowd.yaml that
// problems/data/generate_ch6_scenarios.py wrote. Every generated scene starts
// safe: at rest, every pair farther apart than D_s and every robot farther
// than D_s + r from every obstacle, so every barrier (6.15) is positive
// (checked here; a scene that is not is never returned).

#include <cstdint>
#include <string>

namespace concord::problems {

struct SwapSceneSpec {
  int agents = 10;
  double radius_m = 1.5;
  double jitter_slots = 0.2;  // angular jitter, in slots of 2π/N
  double horizon_s = 60.0;
  double gamma = 0.1;  // γ of (6.18)
  std::uint64_t seed = 10;
};

struct CrowdSceneSpec {
  int agents = 200;
  double half_width_m = 5.0;
  double min_separation_m = 0.4;
  double horizon_s = 90.0;
  double gamma = 1.0;
  std::uint64_t seed = 200;
};

struct RandomSceneSpec {
  int min_agents = 10, max_agents = 500;  // N in [min, max]
  bool log_uniform_agents = true;         // ln N uniform (else N uniform)
  double area_per_agent_m2 = 1.0;         // the square's side is √(N·area)
  double min_separation_m = 0.4;          // between starts, between goals
  double goal_range_m = 2.0;              // each goal within this of its start (0: anywhere in the square)
  int max_obstacles = 3;                  // 0 … max obstacles, uniform
  double obstacle_radius_min_m = 0.1, obstacle_radius_max_m = 0.5;
  double obstacle_clearance_m = 0.3;        // starts and goals at least this far beyond an obstacle's edge
  double speed_min = 0.3, speed_max = 0.8;  // β_i uniform in [min, max], m/s
  double max_acceleration = 1.0;            // α_i, m/s²
  double horizon_s = 6.0;
  double gamma = 1.0;
  std::string qp = "distributed";  // "centralized", or "alternate": odd seeds distributed, even centralized
  std::uint64_t seed = 1;
};

// The scene's problem text, named `name` (empty: a name from the spec).
// Throws std::invalid_argument for a spec it cannot meet (e.g. no room for
// the starts at that separation) or a scene that would not start safe.
std::string SwapScene(const SwapSceneSpec& spec, const std::string& name = "");
std::string CrowdScene(const CrowdSceneSpec& spec, const std::string& name = "");
std::string RandomScene(const RandomSceneSpec& spec, const std::string& name = "");

}  // namespace concord::problems
