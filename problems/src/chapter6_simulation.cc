// Scenario runner of Chapter 6 (issue 6): `concord simulate PROBLEM --out DIR`
// for controller kind `lqr_zbf_qp` on planar double integrators (6.1), and
// its section of `concord reproduce`.
//
// Closed loop, sampled: at every control instant t_k = k·T (T = time.step_s)
//  1. the leader state x_r(t_k) (a set-point [p_r, v_r] of size 4, or a signal
//     of size 2 read as p_r(t) with v_r = ṗ_r(t));
//  2. the nominal LQR consensus input (6.3), brackets fixed, offsets δ_i
//     (online::LqrConsensusController) with K, c from the gains file or the
//     registered `lqr_zbf_qp` designer (lqr_consensus_design.cc), read and
//     re-checked by the gains reader (scenario_gains.h);
//  3. the deadlock-breaking rule (below) on the nominal input;
//  4. the safe input: per-agent QPs (6.24) (online::ZbfQpController, exact
//     2-D solver) or, with controller.qp = centralized, one sparse QP
//     (6.19)–(6.21) over all 2N inputs (online::SparseQpSolver, CHOLMOD,
//     warm-started from the previous step; if it does not end kSolved the
//     per-agent inputs are applied and the step counts as a fallback step);
//  5. zero-order hold over [t_k, t_k + T]: the double integrators are
//     integrated by models::Rk4Integrator in kSubsteps steps (exact for the
//     piecewise-quadratic motion), and the barriers and clearances are
//     sampled at every sub-step as well as at t_k.
//
// Velocity limits ‖v_i‖∞ ≤ β_i: the first-order barrier of
// zbf_qp_controller.h with gain k_v = 1/T (exact under the zero-order hold).
//
// Deadlock-breaking rule (CHOICE, documented in summary.json): a robot is
// stalled when ‖v_i‖₂ < 0.05·β_i, it is farther than goal_tolerance from its
// goal p_r + δ_i, and its last safe input differed from its nominal by more
// than 0.01·α_i (a barrier is holding it). A stalled robot adds
// 0.3·α_i·J·ê_i to its nominal input, ê_i the unit vector to its goal and J
// the rotation by −90° (every robot turns right: a roundabout). The barrier
// constraints are untouched, so safety is unaffected; only the nominal moves.
//
// Metrics (summary.json): min_barrier = min h_ij (6.15) (continued into the
// unsafe set as −√(2α(D − ‖Δp‖)) + ḋ, so a violation is a negative number) over robot pairs
// within the neighbour radius and robot–obstacle pairs (within any distance),
// over all samples; min_clearance = min (‖Δp‖ − D_s [− obstacle radius]) over
// the same pairs and samples (pairs beyond the radius have clearance ≥ radius −
// D_s); qp_infeasible_steps = control steps where at least one per-agent QP
// (6.24) had no feasible point; repaired_agent_steps = agent-steps whose
// infeasible QP was resolved by the neighbourhood repair (controller.repair,
// zbf_qp_controller.h); fallback_steps = agent-steps left on the
// minimal-slack fallback after it (centralized: steps that fell back to the
// per-agent inputs);
// final_tracking_error = max_i ‖p_i − (p_r + δ_i)‖₂ at the end; arrived =
// robots within controller.goal_tolerance of their goal at the end;
// qp_time_us_mean / _p99 over control steps of the time per QP: distributed =
// (time of ZbfQpController::Step, i.e. neighbour search + constraints + all
// QPs) / N; centralized = the sparse solve of the step.

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/double_integrator.h"
#include "concord/models/rk4_integrator.h"
#include "concord/online/lqr_consensus_controller.h"
#include "concord/online/neighbour_grid.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/zbf.h"
#include "concord/online/zbf_qp_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/scenario_gains.h"
#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

constexpr int kSubsteps = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Ch6Config {
  int n = 0;
  std::vector<Eigen::Vector2d> p0, v0, offsets;
  std::vector<double> alpha, beta;
  online::ZbfQpOptions zbf;
  bool centralized = false;
  bool allow_unsafe_start = false;
  double goal_tolerance = 0.05;
  double T = 0.01;
  int steps = 0;
  Eigen::Matrix<double, 2, 4> K = Eigen::Matrix<double, 2, 4>::Zero();
  double c = 0.0;
  std::string gains_source;
  Eigen::VectorXd pinning;
};

double Number(const nlohmann::json& j, const std::string& key, const std::string& path) {
  if (!j.contains(key) || !j[key].is_number()) throw InputError(path + "." + key, "a number is required", "");
  return j[key].get<double>();
}

Ch6Config Configure(const Problem& p, const std::string& gains_path) {
  Ch6Config cfg;
  cfg.n = p.num_agents();
  if (p.state_dim != 4 || p.input_dim != 2)
    throw InputError("model.kind", "lqr_zbf_qp needs the planar double integrator", p.model_kind);
  const nlohmann::json& c = p.controller;
  cfg.T = p.time.step_s;
  cfg.steps = p.time.steps;
  for (int i = 0; i < cfg.n; ++i) {
    const AgentSpec& a = p.agents[i];
    const std::string path = "agents[" + std::to_string(i) + "]";
    cfg.p0.emplace_back(a.x0[0], a.x0[1]);
    cfg.v0.emplace_back(a.x0[2], a.x0[3]);
    cfg.alpha.push_back(Number(a.parameters, "max_acceleration", path));
    cfg.beta.push_back(Number(a.parameters, "max_speed", path));
  }
  const nlohmann::json& offs = c["offsets"];
  for (std::size_t i = 0; i < offs.size(); ++i) {
    const Eigen::VectorXd d = JsonToVector(offs[i]);
    cfg.offsets.emplace_back(d[0], d[1]);
  }
  if (static_cast<int>(cfg.offsets.size()) != cfg.n)
    throw InputError("controller.offsets", "one offset per robot", std::to_string(cfg.offsets.size()));
  online::ZbfQpOptions& z = cfg.zbf;
  z.safety_distance_m = c["safety_distance"].get<double>();
  z.gamma = c["gamma"].get<double>();
  z.alpha = cfg.alpha;
  z.beta = cfg.beta;
  z.sensing_radius_m =
      c.contains("sensing_radius") && c["sensing_radius"].is_number() ? c["sensing_radius"].get<double>() : 0.0;
  z.allow_short_radius = c.value("allow_short_radius", false);
  z.enforce_velocity_limits = true;
  z.share_rule = c.value("share_rule", std::string("capacity")) == "alpha_ratio" ? online::ZbfShareRule::kAlphaRatio
                                                                                 : online::ZbfShareRule::kCapacity;
  z.repair = c.value("repair", std::string("neighbourhood")) == "none" ? online::ZbfRepair::kNone
                                                                       : online::ZbfRepair::kNeighbourhood;
  z.velocity_barrier_gain_per_s = 1.0 / cfg.T;
  if (c.contains("obstacles")) {
    for (const auto& o : c["obstacles"]) {
      const Eigen::VectorXd pos = JsonToVector(o["position"]);
      z.obstacles.push_back({Eigen::Vector2d(pos[0], pos[1]), o.value("radius", 0.0)});
    }
  }
  cfg.centralized = c.value("qp", std::string("distributed")) == "centralized";
  cfg.allow_unsafe_start = c.value("allow_unsafe_start", false);
  cfg.goal_tolerance = c.value("goal_tolerance", 0.05);
  cfg.pinning = p.graph.pinning().size() == cfg.n ? p.graph.pinning() : Eigen::VectorXd::Zero(cfg.n);

  // Gains: the file, or the registered designer in process; either way through the reader.
  gains::LqrConsensusGains g;
  if (!gains_path.empty()) {
    g = LoadLqrConsensusGains(p, gains_path);
    cfg.gains_source = "gains file " + gains_path;
  } else {
    const Designer* d = FindDesigner("lqr_zbf_qp");
    if (d == nullptr) throw std::runtime_error("no designer registered for lqr_zbf_qp");
    DesignRequest req;
    req.problem = &p;
    const DesignOutcome out = (*d)(req);
    if (out.exit_code != 0 || out.gains.is_null())
      throw std::runtime_error("the lqr_zbf_qp design did not produce certified gains: " + out.text);
    g = LqrConsensusGainsFromDesign(p, out.gains);
    cfg.gains_source = "lqr_zbf_qp designer (in process)";
  }
  cfg.K = g.K;
  cfg.c = g.c;
  return cfg;
}

struct LeaderState {
  Eigen::Vector2d p, v;
};

LeaderState Leader(const Problem& p, double t) {
  const Eigen::VectorXd x = p.leader->Evaluate(t, 0);
  if (x.size() == 4) return {x.head<2>(), x.tail<2>()};
  if (x.size() == 2) {
    const Eigen::VectorXd xd = p.leader->Evaluate(t, 1);
    return {x, xd};
  }
  throw InputError("leader", "the leader signal must have size 4 ([p_r, v_r]) or 2 (p_r)", std::to_string(x.size()));
}

// h_ij (6.15) extended continuously into the unsafe set ‖Δp‖ < D as
// −√(2α(D − ‖Δp‖)) + ḋ, so that a violation shows as a negative number.
double SignedBarrier(const Eigen::Vector2d& pi, const Eigen::Vector2d& vi, const Eigen::Vector2d& pj,
                     const Eigen::Vector2d& vj, double asum, double D) {
  const Eigen::Vector2d dp = pi - pj;
  const double d = dp.norm();
  const double ddot = d > 0.0 ? dp.dot(vi - vj) / d : 0.0;
  const double gap = d - D;
  return (gap >= 0.0 ? std::sqrt(2.0 * asum * gap) : -std::sqrt(-2.0 * asum * gap)) + ddot;
}

struct Sampler {
  // Min barrier and clearance over pairs within `radius` and all obstacles.
  online::NeighbourGrid grid;
  double radius = 0.0;
  void Sample(const Ch6Config& cfg, const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& v,
              double& min_h, double& min_clear, double& min_h_obstacle) {
    grid.Build(p);
    const double D = cfg.zbf.safety_distance_m;
    for (int i = 0; i < cfg.n; ++i) {
      grid.ForEachNeighbour(i, radius, [&](int j, double d) {
        if (j < i) return;
        min_clear = std::min(min_clear, d - D);
        min_h = std::min(min_h, SignedBarrier(p[i], v[i], p[j], v[j], cfg.alpha[i] + cfg.alpha[j], D));
      });
      for (const auto& ob : cfg.zbf.obstacles) {
        const double off = D + ob.radius_m;
        const double d = (p[i] - ob.centre).norm();
        min_clear = std::min(min_clear, d - off);
        const double h = SignedBarrier(p[i], v[i], ob.centre, Eigen::Vector2d::Zero(), cfg.alpha[i], off);
        min_h = std::min(min_h, h);
        min_h_obstacle = std::min(min_h_obstacle, h);
      }
    }
  }
};

struct Ch6Run {
  nlohmann::json summary;
  TimeSeriesTable states, barrier;
  std::vector<std::vector<Eigen::Vector2d>> trajectory;  // per sample, all positions
  std::vector<double> t_traj;
  std::vector<Eigen::Vector2d> goals;
  std::vector<online::CircularObstacle> obstacles;
  std::vector<std::pair<int, int>> pairs;  // pairs tracked individually (small N)
};

Ch6Run Run(const Problem& p, const std::string& gains_path) {
  const Ch6Config cfg = Configure(p, gains_path);
  const int n = cfg.n;
  Ch6Run run;
  online::ZbfQpController zbf;
  if (zbf.Setup(n, cfg.zbf) != Status::kSolved) {
    const std::string& m = zbf.message();
    if (m.find("sensing_radius_m") != std::string::npos) throw InputError("controller.sensing_radius", m, "");
    throw InputError("controller", m, "");
  }
  online::LqrConsensusController lqr;
  if (lqr.Setup(cfg.K, cfg.c, p.graph, cfg.pinning, cfg.offsets) != Status::kSolved)
    throw InputError("controller", lqr.message(), "");

  std::vector<Eigen::Vector2d> pos = cfg.p0, vel = cfg.v0, u_nom(n), u(n), u_prev_nom(n, Eigen::Vector2d::Zero()),
                               u_prev(n, Eigen::Vector2d::Zero());
  double max_radius = 0.0;
  for (int i = 0; i < n; ++i) max_radius = std::max(max_radius, zbf.radius(i));
  Sampler sampler;
  sampler.radius = max_radius;
  sampler.grid.Setup(n, max_radius);

  // A start inside the unsafe set is bad input unless allowed.
  {
    double h0 = kInf, c0 = kInf, ho = kInf;
    sampler.Sample(cfg, pos, vel, h0, c0, ho);
    if ((h0 < 0.0 || c0 < 0.0) && !cfg.allow_unsafe_start) {
      std::ostringstream v;
      v << "min h_ij = " << h0 << ", min clearance = " << c0 << " m";
      throw InputError("agents[*].x0", "the start is inside the unsafe set (set controller.allow_unsafe_start)",
                       v.str());
    }
  }

  // Pairs recorded individually (Fig. 6.7) when N is small.
  if (n <= 10) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) run.pairs.emplace_back(i, j);
  }
  run.obstacles = cfg.zbf.obstacles;
  run.states.columns = {"t_s"};
  for (int i = 0; i < n; ++i)
    for (const char* q : {"px", "py", "vx", "vy", "ux", "uy"})
      run.states.columns.push_back(std::string(q) + "_" + std::to_string(i));
  run.barrier.columns = {"t_s", "min_barrier", "min_clearance_m"};
  for (const auto& [i, j] : run.pairs)
    run.barrier.columns.push_back("h_" + std::to_string(i) + "_" + std::to_string(j));
  for (int i = 0; i < n && n <= 10; ++i)
    for (std::size_t o = 0; o < cfg.zbf.obstacles.size(); ++o)
      run.barrier.columns.push_back("h_" + std::to_string(i) + "_obstacle" + std::to_string(o));

  const int csv_every = std::max(1, p.output.value("csv_every", 1));
  models::Rk4Integrator rk4(4 * n, models::Rk4Options{cfg.T / kSubsteps, 100'000'000});
  Eigen::VectorXd X(4 * n);
  const models::OdeRhs f = [&](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xd) {
    for (int i = 0; i < n; ++i) {
      xd.segment<2>(4 * i) = x.segment<2>(4 * i + 2);
      xd.segment<2>(4 * i + 2) = u[i];  // zero-order hold
    }
  };
  double min_h = kInf, min_clear = kInf, min_h_obs = kInf, max_speed = 0.0, max_acc = 0.0, max_kkt = 0.0;
  int qp_infeasible_steps = 0, fallback_steps = 0, deadlock_activations = 0, centralized_failures = 0;
  int repaired_agent_steps = 0, repair_max_group = 0;
  std::vector<double> qp_us;
  qp_us.reserve(cfg.steps);
  std::map<std::string, int> centralized_failure_status;
  int centralized_cold_retries = 0;
  online::SparseQpSolver sparse;
  online::SparseQpResult prev_sparse;
  Eigen::SparseMatrix<double> prev_A;
  bool finite = true;
  double t = 0.0;
  auto record = [&](double time, bool control_instant, int k) {
    double h = kInf, cl = kInf, ho = kInf;
    sampler.Sample(cfg, pos, vel, h, cl, ho);
    min_h = std::min(min_h, h);
    min_clear = std::min(min_clear, cl);
    min_h_obs = std::min(min_h_obs, ho);
    for (int i = 0; i < n; ++i) max_speed = std::max(max_speed, vel[i].lpNorm<Eigen::Infinity>());
    if (!control_instant || (k % csv_every != 0 && k != cfg.steps)) return;
    std::vector<double> row = {time};
    for (int i = 0; i < n; ++i) {
      for (double q : {pos[i].x(), pos[i].y(), vel[i].x(), vel[i].y(), u[i].x(), u[i].y()}) row.push_back(q);
    }
    run.states.AddRow(std::move(row));
    std::vector<double> brow = {time, h, cl};
    for (const auto& [i, j] : run.pairs)
      brow.push_back(
          SignedBarrier(pos[i], vel[i], pos[j], vel[j], cfg.alpha[i] + cfg.alpha[j], cfg.zbf.safety_distance_m));
    for (int i = 0; i < n && n <= 10; ++i)
      for (const auto& ob : cfg.zbf.obstacles)
        brow.push_back(SignedBarrier(pos[i], vel[i], ob.centre, Eigen::Vector2d::Zero(), cfg.alpha[i],
                                     cfg.zbf.safety_distance_m + ob.radius_m));
    run.barrier.AddRow(std::move(brow));
    run.t_traj.push_back(time);
    run.trajectory.push_back(pos);
  };

  for (int k = 0; k < cfg.steps && finite; ++k) {
    t = k * cfg.T;
    const LeaderState lr = Leader(p, t);
    if (lqr.Compute(pos, vel, lr.p, lr.v, u_nom) != Status::kSolved) {
      finite = false;
      break;
    }
    // Deadlock-breaking rule (see the file comment).
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d to_goal = lr.p + cfg.offsets[i] - pos[i];
      const bool held = k > 0 && (u_prev[i] - u_prev_nom[i]).norm() > 0.01 * cfg.alpha[i];
      if (held && vel[i].norm() < 0.05 * cfg.beta[i] && to_goal.norm() > cfg.goal_tolerance) {
        const Eigen::Vector2d e = to_goal.normalized();
        u_nom[i] += 0.3 * cfg.alpha[i] * Eigen::Vector2d(e.y(), -e.x());
        ++deadlock_activations;
      }
    }
    record(t, true, k);
    // Per-agent QPs (and the neighbourhood repair): the controller in
    // distributed mode, the fallback in centralized mode (computed there only
    // when the sparse solve does not end kSolved).
    auto distributed_step = [&]() {
      const auto t0 = std::chrono::steady_clock::now();
      const Status st = zbf.Step(pos, vel, u_nom, u);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      max_kkt = std::max(max_kkt, zbf.stats().max_kkt_residual);
      return std::pair{st, us};
    };
    if (!cfg.centralized) {
      const auto [st, elapsed_us] = distributed_step();
      if (st == Status::kInvalidInput) {
        finite = false;
        break;
      }
      qp_us.push_back(elapsed_us / n);
      if (zbf.stats().infeasible > 0) ++qp_infeasible_steps;
      fallback_steps += zbf.stats().fallbacks;
      repaired_agent_steps += zbf.stats().repaired;
      repair_max_group = std::max(repair_max_group, zbf.stats().repair_max_group);
    } else {
      online::SparseQpProblem qp;
      if (!zbf.AssembleCentralized(pos, vel, u_nom, qp)) {
        finite = false;
        break;
      }
      online::SparseQpWarmStart w;
      // Warm start from the last step; neighbour pairs come and go, so the
      // row multipliers are carried over by row pattern (sparse_qp.h).
      const bool warm = prev_sparse.x.size() == 2 * n && prev_sparse.y.size() == prev_A.rows();
      if (warm) w = {prev_sparse.x, online::CarryRowMultipliers(prev_A, prev_sparse.y, qp.A)};
      online::SparseQpResult r = sparse.Solve(qp, warm ? &w : nullptr);
      double solve_s = r.solve_time_s;
      if (warm && r.status != Status::kSolved) {
        // A warm start near the boundary can stall the interior-point method:
        // retry cold before falling back (counted in centralized_cold_retries).
        r = sparse.Solve(qp, nullptr);
        solve_s += r.solve_time_s;
        ++centralized_cold_retries;
      }
      qp_us.push_back(solve_s * 1e6);
      if (r.status == Status::kSolved) {
        for (int i = 0; i < n; ++i) u[i] = r.x.segment<2>(2 * i);
        prev_sparse = r;
        prev_A = qp.A;
      } else {
        if (r.status == Status::kPrimalInfeasible) ++qp_infeasible_steps;
        if (distributed_step().first == Status::kInvalidInput) {
          finite = false;
          break;
        }
        ++fallback_steps;  // the per-agent inputs of zbf.Step() (repaired where needed) are applied
        ++centralized_failures;
        ++centralized_failure_status[std::string(StatusName(r.status))];
        prev_sparse = online::SparseQpResult{};
      }
    }
    for (int i = 0; i < n; ++i) max_acc = std::max(max_acc, u[i].lpNorm<Eigen::Infinity>());
    u_prev = u;
    u_prev_nom = u_nom;
    for (int i = 0; i < n; ++i) X.segment<2>(4 * i) = pos[i], X.segment<2>(4 * i + 2) = vel[i];
    for (int s = 0; s < kSubsteps; ++s) {
      if (rk4.Step(f, t + s * cfg.T / kSubsteps, X, cfg.T / kSubsteps) != Status::kSolved) {
        finite = false;
        break;
      }
      for (int i = 0; i < n; ++i) pos[i] = X.segment<2>(4 * i), vel[i] = X.segment<2>(4 * i + 2);
      if (s + 1 < kSubsteps) record(t + (s + 1) * cfg.T / kSubsteps, false, k);
    }
  }
  const double t_end = cfg.steps * cfg.T;
  const LeaderState lr = Leader(p, t_end);
  record(t_end, true, cfg.steps);
  double final_err = 0.0;
  int arrived = 0;
  for (int i = 0; i < n; ++i) {
    const double e = (pos[i] - (lr.p + cfg.offsets[i])).norm();
    final_err = std::max(final_err, e);
    arrived += e <= cfg.goal_tolerance;
    run.goals.push_back(lr.p + cfg.offsets[i]);
  }
  double mean_us = 0.0;
  for (double q : qp_us) mean_us += q;
  mean_us /= std::max<std::size_t>(1, qp_us.size());
  std::vector<double> sorted = qp_us;
  std::sort(sorted.begin(), sorted.end());
  const double p99 =
      sorted.empty() ? 0.0
                     : sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(0.99 * (sorted.size() - 1) + 0.5))];
  nlohmann::json& s = run.summary;
  s["scenario"] = p.name;
  s["controller"] = "lqr_zbf_qp";
  s["qp"] = cfg.centralized ? "centralized" : "distributed";
  s["num_agents"] = n;
  s["control_period_s"] = cfg.T;
  s["steps"] = cfg.steps;
  s["horizon_s"] = t_end;
  s["completed"] = finite;
  s["min_barrier"] = min_h;
  s["min_barrier_obstacles"] = cfg.zbf.obstacles.empty() ? nlohmann::json(nullptr) : nlohmann::json(min_h_obs);
  s["min_clearance"] = min_clear;
  s["qp_infeasible_steps"] = qp_infeasible_steps;
  s["fallback_steps"] = fallback_steps;
  s["repair"] = cfg.zbf.repair == online::ZbfRepair::kNone ? "none" : "neighbourhood";
  s["repaired_agent_steps"] = repaired_agent_steps;
  s["repair_max_group"] = repair_max_group;
  s["centralized_failures"] = centralized_failures;
  s["centralized_failure_statuses"] = centralized_failure_status;
  s["centralized_cold_retries"] = centralized_cold_retries;
  s["final_tracking_error"] = final_err;
  s["arrived"] = arrived;
  s["goal_tolerance_m"] = cfg.goal_tolerance;
  s["qp_time_us_mean"] = mean_us;
  s["qp_time_us_p99"] = p99;
  s["qp_time_note"] = cfg.centralized ? "centralized sparse solve per control step"
                                      : "ZbfQpController::Step time (neighbour search + constraints + QPs) / N";
  s["max_kkt_residual_per_agent_qp"] = max_kkt;
  s["max_speed_observed"] = max_speed;
  s["max_acceleration_applied"] = max_acc;
  s["deadlock_rule_activations"] = deadlock_activations;
  s["deadlock_rule"] =
      "stalled (‖v‖ < 0.05β, not at goal, barrier active): nominal += 0.3α·J·ê_goal, J = rotation by −90°";
  s["share_rule"] = cfg.zbf.share_rule == online::ZbfShareRule::kAlphaRatio ? "alpha_ratio (6.22)" : "capacity";
  s["velocity_barrier"] = "u_c ≤ (β − v_c)/T, −u_c ≤ (β + v_c)/T (first-order barrier, exact under zero-order hold)";
  s["samples_per_control_period"] = kSubsteps;
  s["neighbour_radius_m"] = max_radius;
  s["corrected_6_23_radius_m"] = zbf.corrected_radius(0);
  s["gains_source"] = cfg.gains_source;
  s["K"] = MatrixToJson(cfg.K);
  s["c"] = cfg.c;
  return run;
}

std::vector<std::string> WriteFigures(ResultsWriter& w, const Ch6Run& run, int n) {
  std::vector<std::string> figs;
  const std::vector<double> t = run.states.Column("t_s");
  if (n <= 10) {
    for (const char* axis : {"x", "y"}) {
      std::vector<PlotSeries> ser;
      for (int i = 0; i < n; ++i) {
        ser.push_back({"p_" + std::string(axis) + "," + std::to_string(i + 1), t,
                       run.states.Column("p" + std::string(axis) + "_" + std::to_string(i)), false});
        const double g = axis[0] == 'x' ? run.goals[i].x() : run.goals[i].y();
        ser.push_back({"goal " + std::to_string(i + 1), {t.front(), t.back()}, {g, g}, false});
      }
      PlotOptions o;
      o.title = std::string(axis[0] == 'x' ? "Fig. 6.4" : "Fig. 6.5") + ": tracking in " + axis;
      o.y_label = std::string(axis) + " (m)";
      const std::string name = std::string(axis[0] == 'x' ? "fig6_4_x" : "fig6_5_y");
      w.WriteFigure(name, ser, o, o.title);
      figs.push_back(name + ".svg");
    }
  }
  {
    std::vector<PlotSeries> ser;
    const int shown = std::min(n, 100);
    for (int i = 0; i < shown; ++i) {
      PlotSeries s{n <= 10 ? "robot " + std::to_string(i + 1) : "", {}, {}, false};
      for (const auto& snap : run.trajectory) {
        s.x.push_back(snap[i].x());
        s.y.push_back(snap[i].y());
      }
      ser.push_back(std::move(s));
    }
    for (std::size_t o = 0; o < run.obstacles.size(); ++o) {
      PlotSeries c{"obstacle " + std::to_string(o + 1), {}, {}, false};
      const double r = std::max(run.obstacles[o].radius_m, 0.01);
      for (int k = 0; k <= 64; ++k) {
        const double a = 2 * M_PI * k / 64;
        c.x.push_back(run.obstacles[o].centre.x() + r * std::cos(a));
        c.y.push_back(run.obstacles[o].centre.y() + r * std::sin(a));
      }
      ser.push_back(std::move(c));
    }
    PlotSeries goals{"goals", {}, {}, true};
    for (const auto& g : run.goals) goals.x.push_back(g.x()), goals.y.push_back(g.y());
    ser.push_back(std::move(goals));
    PlotOptions o;
    o.title = "Fig. 6.6: trajectories in the plane" + std::string(n > shown ? " (first 100 robots)" : "");
    o.x_label = "x (m)";
    o.y_label = "y (m)";
    w.WriteFigure("fig6_6_plane", ser, o, o.title);
    figs.push_back("fig6_6_plane.svg");
  }
  {
    std::vector<PlotSeries> ser;
    const std::vector<double> tb = run.barrier.Column("t_s");
    for (std::size_t k = 3; k < run.barrier.columns.size(); ++k)
      ser.push_back({run.barrier.columns[k], tb, run.barrier.Column(run.barrier.columns[k]), false});
    ser.push_back({"min over pairs", tb, run.barrier.Column("min_barrier"), false});
    PlotOptions o;
    o.title = "Fig. 6.7: barrier functions h_ij (6.15)";
    o.y_label = "h";
    w.WriteFigure("fig6_7_barrier", ser, o, o.title);
    figs.push_back("fig6_7_barrier.svg");
  }
  return figs;
}

nlohmann::json RunAndWrite(const Problem& p, const std::string& gains_path, const std::filesystem::path& dir,
                           std::vector<std::string>* files) {
  Ch6Run run = Run(p, gains_path);
  ResultsWriter w(dir, "Chapter 6: " + p.name);
  w.WriteCsv("states", run.states);
  w.WriteCsv("barrier", run.barrier);
  std::vector<std::string> figs;
  if (p.output.value("figures", true)) figs = WriteFigures(w, run, p.num_agents());
  run.summary["files"] = {"states.csv", "barrier.csv", "summary.json"};
  for (const auto& f : figs) run.summary["files"].push_back(f);
  w.WriteSummary(run.summary);
  w.WriteIndex();
  if (files != nullptr)
    for (const auto& f : run.summary["files"]) files->push_back(f.get<std::string>());
  return run.summary;
}

std::string TextSummary(const nlohmann::json& s) {
  std::ostringstream o;
  o << s["scenario"].get<std::string>() << " (" << s["qp"].get<std::string>() << ", N = " << s["num_agents"]
    << "): min_barrier " << s["min_barrier"] << ", min_clearance " << s["min_clearance"] << " m, arrived "
    << s["arrived"] << "/" << s["num_agents"] << ", final_tracking_error " << s["final_tracking_error"]
    << " m, qp_infeasible_steps " << s["qp_infeasible_steps"] << ", fallback_steps " << s["fallback_steps"]
    << ", qp_time_us_mean " << s["qp_time_us_mean"];
  return o.str();
}

const bool kRegistered = [] {
  RegisterSimulator("lqr_zbf_qp", [](const SimulateRequest& r) {
    SimulateOutcome out;
    out.summary = RunAndWrite(*r.problem, r.gains_path, r.out_dir, nullptr);
    out.exit_code = out.summary["completed"].get<bool>() ? 0 : 1;
    out.text = TextSummary(out.summary);
    return out;
  });
  RegisterReportSection(
      "lqr_zbf_qp",
      {"Chapter 6: ZBF-QP safe consensus", [](const ReportContext& ctx) {
         ReportSection sec;
         sec.title = "Chapter 6 (" + ctx.problem->name + "): LQR consensus with ZBF-QP safety";
         std::vector<std::string> files;
         const nlohmann::json j = RunAndWrite(*ctx.problem, "", ctx.scenario_dir, &files);
         for (const char* key : {"min_barrier", "min_clearance", "qp_infeasible_steps", "fallback_steps",
                                 "final_tracking_error", "arrived", "num_agents", "qp_time_us_mean", "qp_time_us_p99"})
           sec.metrics[key] = j[key];
         sec.html = "<p>" + HtmlEscape(TextSummary(j)) + "</p>\n";
         for (const auto& f : files) {
           if (f.ends_with(".svg")) {
             sec.figures.push_back(f);
           } else {
             sec.links.push_back(f);
           }
         }
         sec.exit_code = j["completed"].get<bool>() ? 0 : 1;
         return sec;
       }});
  return true;
}();

}  // namespace
}  // namespace concord::problems
