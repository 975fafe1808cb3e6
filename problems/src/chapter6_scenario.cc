// Chapter 6's part of the scenario skeleton (scenario.h): controller kind
// `lqr_zbf_qp` on planar double integrators (6.1), for `concord simulate` and
// its section of `concord reproduce`.
//
// Closed loop, sampled: at every control instant t_k = k·T (T = time.step_s)
//  1. the leader state x_r(t_k) (a set-point [p_r, v_r] of size 4, or a signal
//     of size 2 read as p_r(t) with v_r = ṗ_r(t));
//  2. the nominal LQR consensus input (6.3), brackets fixed, offsets δ_i
//     (online::LqrConsensusController) with K, c from the gains file or the
//     `lqr_zbf_qp` designer in process (chapter6_design.cc), read and
//     re-checked by the gains reader (the scenario runner does that);
//  3. the deadlock-breaking rule (below) on the nominal input;
//  4. the safe input: per-agent QPs (6.24) (online::ZbfQpController, exact
//     2-D solver) or, with controller.qp = centralized, one sparse QP
//     (6.19)–(6.21) over all 2N inputs (online::ProjectionQpSolver: the exact
//     active-set projection warm-started from the previous step's active
//     set, with CHOLMOD on the held rows, and the interior point
//     online::SparseQpSolver when that set must be found afresh; if it does
//     not end kSolved the per-agent inputs are applied and the step counts as
//     a fallback step);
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
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/double_integrator.h"
#include "concord/models/rk4_integrator.h"
#include "concord/online/lqr_consensus_controller.h"
#include "concord/online/neighbour_grid.h"
#include "concord/online/projection_qp.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/zbf.h"
#include "concord/online/zbf_qp_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario.h"
#include "concord/problems/swarm_animation.h"

namespace concord::problems {
namespace {

constexpr int kSubsteps = 4;
constexpr int kLegendRobots = 12;  // more robots than this: a swarm (no per-robot legend)
constexpr int kPlaneRobots = 100;  // at most this many trajectories in the plane figure
constexpr long kFrames = 600;      // about this many recorded frames for the figures and the animation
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
  Eigen::VectorXd pinning;
};

double Number(const nlohmann::json& j, const std::string& key, const std::string& path) {
  if (!j.contains(key) || !j[key].is_number()) throw InputError(path + "." + key, "a number is required", "");
  return j[key].get<double>();
}

// The configuration but the gains (K, c), which Configure adds.
Ch6Config ConfigureFrom(const Problem& p) {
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
  z.allow_short_radius = c.at("allow_short_radius").get<bool>();
  z.enforce_velocity_limits = true;
  z.share_rule =
      c.at("share_rule") == "alpha_ratio" ? online::ZbfShareRule::kAlphaRatio : online::ZbfShareRule::kCapacity;
  z.repair = c.at("repair") == "none" ? online::ZbfRepair::kNone : online::ZbfRepair::kNeighbourhood;
  z.velocity_barrier_gain_per_s = 1.0 / cfg.T;
  for (const auto& o : c.at("obstacles")) {
    const Eigen::VectorXd pos = JsonToVector(o.at("position"));
    z.obstacles.push_back({Eigen::Vector2d(pos[0], pos[1]), o.at("radius").get<double>()});
  }
  cfg.centralized = c.at("qp") == "centralized";
  cfg.allow_unsafe_start = c.at("allow_unsafe_start").get<bool>();
  cfg.goal_tolerance = c.at("goal_tolerance").get<double>();
  cfg.pinning = p.graph.pinning().size() == cfg.n ? p.graph.pinning() : Eigen::VectorXd::Zero(cfg.n);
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

// The closed loop, one control period per Step() (see the file comment).
class Ch6Scenario final : public SampledScenario {
 public:
  void Configure(const ScenarioInputs& in) override {
    ConfigureProblem(*in.problem);
    cfg_.K = in.lqr_consensus_gains->K;
    cfg_.c = in.lqr_consensus_gains->c;
    if (lqr_.Setup(cfg_.K, cfg_.c, p_->graph, cfg_.pinning, cfg_.offsets) != Status::kSolved)
      throw InputError("controller", lqr_.message(), "");
  }

  // Everything Configure does but the gains: ScenarioKind::check runs this alone.
  void ConfigureProblem(const Problem& problem) {
    p_ = &problem;
    cfg_ = ConfigureFrom(*p_);
    Leader(*p_, 0.0);  // its size
    const int n = cfg_.n;
    if (zbf_.Setup(n, cfg_.zbf) != Status::kSolved) {
      const std::string& m = zbf_.message();
      if (m.find("sensing_radius_m") != std::string::npos) throw InputError("controller.sensing_radius", m, "");
      throw InputError("controller", m, "");
    }
    pos_ = cfg_.p0;
    vel_ = cfg_.v0;
    u_nom_.assign(n, Eigen::Vector2d::Zero());
    u_.assign(n, Eigen::Vector2d::Zero());
    u_prev_nom_.assign(n, Eigen::Vector2d::Zero());
    u_prev_.assign(n, Eigen::Vector2d::Zero());
    for (int i = 0; i < n; ++i) max_radius_ = std::max(max_radius_, zbf_.radius(i));
    sampler_.radius = max_radius_;
    sampler_.grid.Setup(n, max_radius_);
    // A start inside the unsafe set is bad input unless allowed.
    double h0 = kInf, c0 = kInf, ho = kInf;
    sampler_.Sample(cfg_, pos_, vel_, h0, c0, ho);
    if ((h0 < 0.0 || c0 < 0.0) && !cfg_.allow_unsafe_start) {
      std::ostringstream v;
      v << "min h_ij = " << h0 << ", min clearance = " << c0 << " m";
      throw InputError("agents[*].x0", "the start is inside the unsafe set (set controller.allow_unsafe_start)",
                       v.str());
    }
    // Pairs recorded individually (Fig. 6.7) when N is small.
    if (n <= 10) {
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) pairs_.emplace_back(i, j);
    }
    states_.columns = {"t_s"};
    for (int i = 0; i < n; ++i)
      for (const char* q : {"px", "py", "vx", "vy", "ux", "uy"})
        states_.columns.push_back(std::string(q) + "_" + std::to_string(i));
    barrier_.columns = {"t_s", "min_barrier", "min_clearance_m"};
    for (const auto& [i, j] : pairs_) barrier_.columns.push_back("h_" + std::to_string(i) + "_" + std::to_string(j));
    for (int i = 0; i < n && n <= 10; ++i)
      for (std::size_t o = 0; o < cfg_.zbf.obstacles.size(); ++o)
        barrier_.columns.push_back("h_" + std::to_string(i) + "_obstacle" + std::to_string(o));
    csv_every_ = p_->output.at("csv_every").get<int>();
    frame_every_ = std::max<long>(1, cfg_.steps / kFrames);
    rk4_ = std::make_unique<models::Rk4Integrator>(4 * n, models::Rk4Options{cfg_.T / kSubsteps, 100'000'000});
    X_.resize(4 * n);
    qp_us_.reserve(cfg_.steps);
  }

  long steps() const override { return cfg_.steps; }

  std::optional<models::RunFailure> Step(long step) override {
    const int n = cfg_.n;
    const int k = static_cast<int>(step);
    const double t = k * cfg_.T;
    const LeaderState lr = Leader(*p_, t);
    if (lqr_.Compute(pos_, vel_, lr.p, lr.v, u_nom_) != Status::kSolved)
      return models::RunFailure{models::RunStatus::kNonFinite, t, -1,
                                "the LQR consensus input (6.3): " + lqr_.message()};
    // Deadlock-breaking rule (see the file comment).
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d to_goal = lr.p + cfg_.offsets[i] - pos_[i];
      const bool held = k > 0 && (u_prev_[i] - u_prev_nom_[i]).norm() > 0.01 * cfg_.alpha[i];
      if (held && vel_[i].norm() < 0.05 * cfg_.beta[i] && to_goal.norm() > cfg_.goal_tolerance) {
        const Eigen::Vector2d e = to_goal.normalized();
        u_nom_[i] += 0.3 * cfg_.alpha[i] * Eigen::Vector2d(e.y(), -e.x());
        ++deadlock_activations_;
      }
    }
    Record(t, true, k);
    // Per-agent QPs (and the neighbourhood repair): the controller in
    // distributed mode, the fallback in centralized mode (computed there only
    // when the sparse solve does not end kSolved).
    auto distributed_step = [&]() {
      const auto t0 = std::chrono::steady_clock::now();
      const Status st = zbf_.Step(pos_, vel_, u_nom_, u_);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      max_kkt_ = std::max(max_kkt_, zbf_.stats().max_kkt_residual);
      return std::pair{st, us};
    };
    const auto invalid = [&]() {
      return models::RunFailure{models::RunStatus::kNonFinite, t, -1,
                                "the ZBF-QP controller got a non-finite state or input: " + zbf_.message()};
    };
    if (!cfg_.centralized) {
      const auto [st, elapsed_us] = distributed_step();
      if (st == Status::kInvalidInput) return invalid();
      qp_us_.push_back(elapsed_us / n);
      if (zbf_.stats().infeasible > 0) ++qp_infeasible_steps_;
      fallback_steps_ += zbf_.stats().fallbacks;
      repaired_agent_steps_ += zbf_.stats().repaired;
      repair_max_group_ = std::max(repair_max_group_, zbf_.stats().repair_max_group);
    } else {
      online::SparseQpProblem qp;
      if (!zbf_.AssembleCentralized(pos_, vel_, u_nom_, qp)) return invalid();
      online::SparseQpWarmStart w;
      // Warm start from the last step; neighbour pairs come and go, so the
      // row multipliers are carried over by row pattern (sparse_qp.h).
      const bool warm = prev_sparse_.x.size() == 2 * n && prev_sparse_.y.size() == prev_A_.rows();
      if (warm) w = {prev_sparse_.x, online::CarryRowMultipliers(prev_A_, prev_sparse_.y, qp.A)};
      online::ProjectionQpResult r = sparse_.Solve(qp, warm ? &w : nullptr);
      double solve_s = r.solve_time_s;
      bool interior_point = r.used_interior_point;
      if (warm && r.status != Status::kSolved) {
        // A warm start near the boundary can stall the interior-point method:
        // retry cold before falling back (counted in centralized_cold_retries).
        r = sparse_.Solve(qp, nullptr);
        solve_s += r.solve_time_s;
        ++centralized_cold_retries_;
        interior_point = true;
      }
      centralized_interior_point_steps_ += interior_point;
      qp_us_.push_back(solve_s * 1e6);
      if (r.status == Status::kSolved) {
        for (int i = 0; i < n; ++i) u_[i] = r.x.segment<2>(2 * i);
        prev_sparse_ = r;
        prev_A_ = qp.A;
      } else {
        if (r.status == Status::kPrimalInfeasible) ++qp_infeasible_steps_;
        if (distributed_step().first == Status::kInvalidInput) return invalid();
        ++fallback_steps_;  // the per-agent inputs of zbf.Step() (repaired where needed) are applied
        ++centralized_failures_;
        ++centralized_failure_status_[std::string(StatusName(r.status))];
        prev_sparse_ = online::SparseQpResult{};
      }
    }
    for (int i = 0; i < n; ++i) max_acc_ = std::max(max_acc_, u_[i].lpNorm<Eigen::Infinity>());
    u_prev_ = u_;
    u_prev_nom_ = u_nom_;
    for (int i = 0; i < n; ++i) X_.segment<2>(4 * i) = pos_[i], X_.segment<2>(4 * i + 2) = vel_[i];
    const models::OdeRhs f = [this, n](double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                       Eigen::Ref<Eigen::VectorXd> xd) {
      for (int i = 0; i < n; ++i) {
        xd.segment<2>(4 * i) = x.segment<2>(4 * i + 2);
        xd.segment<2>(4 * i + 2) = u_[i];  // zero-order hold
      }
    };
    for (int s = 0; s < kSubsteps; ++s) {
      if (rk4_->Step(f, t + s * cfg_.T / kSubsteps, X_, cfg_.T / kSubsteps) != Status::kSolved)
        return models::RunFailure{models::RunStatus::kNonFinite, t + s * cfg_.T / kSubsteps, -1,
                                  "the double integrators' state became non-finite"};
      for (int i = 0; i < n; ++i) pos_[i] = X_.segment<2>(4 * i), vel_[i] = X_.segment<2>(4 * i + 2);
      if (s + 1 < kSubsteps) Record(t + (s + 1) * cfg_.T / kSubsteps, false, k);
    }
    return std::nullopt;
  }

  void Finish(long steps_done) override {
    const double t_end = steps_done * cfg_.T;
    const LeaderState lr = Leader(*p_, t_end);
    Record(t_end, true, static_cast<int>(steps_done));
    for (int i = 0; i < cfg_.n; ++i) {
      const double e = (pos_[i] - (lr.p + cfg_.offsets[i])).norm();
      final_err_ = std::max(final_err_, e);
      arrived_ += e <= cfg_.goal_tolerance;
      goals_.push_back(lr.p + cfg_.offsets[i]);
    }
  }

  bool SignalsFinite() const override {
    for (int i = 0; i < cfg_.n; ++i)
      if (!pos_[i].allFinite() || !vel_[i].allFinite() || !u_[i].allFinite()) return false;
    return true;
  }

  nlohmann::json Metrics(const RunRecord&) const override {
    double mean_us = 0.0;
    for (double q : qp_us_) mean_us += q;
    mean_us /= std::max<std::size_t>(1, qp_us_.size());
    std::vector<double> sorted = qp_us_;
    std::sort(sorted.begin(), sorted.end());
    const double p99 =
        sorted.empty()
            ? 0.0
            : sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(0.99 * (sorted.size() - 1) + 0.5))];
    nlohmann::json s;
    s["qp"] = cfg_.centralized ? "centralized" : "distributed";
    s["num_agents"] = cfg_.n;
    s["control_period_s"] = cfg_.T;
    s["steps"] = cfg_.steps;
    s["min_barrier"] = min_h_;
    s["min_barrier_obstacles"] = cfg_.zbf.obstacles.empty() ? nlohmann::json(nullptr) : nlohmann::json(min_h_obs_);
    s["min_clearance"] = min_clear_;
    s["qp_infeasible_steps"] = qp_infeasible_steps_;
    s["fallback_steps"] = fallback_steps_;
    s["repair"] = cfg_.zbf.repair == online::ZbfRepair::kNone ? "none" : "neighbourhood";
    s["repaired_agent_steps"] = repaired_agent_steps_;
    s["repair_max_group"] = repair_max_group_;
    s["centralized_failures"] = centralized_failures_;
    s["centralized_failure_statuses"] = centralized_failure_status_;
    s["centralized_cold_retries"] = centralized_cold_retries_;
    s["centralized_interior_point_steps"] = centralized_interior_point_steps_;
    s["final_tracking_error"] = final_err_;
    s["arrived"] = arrived_;
    s["goal_tolerance_m"] = cfg_.goal_tolerance;
    s["qp_time_us_mean"] = mean_us;
    s["qp_time_us_p99"] = p99;
    s["qp_time_note"] = cfg_.centralized
                            ? "centralized sparse solve per control step (active set, interior point when needed)"
                            : "ZbfQpController::Step time (neighbour search + constraints + QPs) / N";
    s["max_kkt_residual_per_agent_qp"] = max_kkt_;
    s["max_speed_observed"] = max_speed_;
    s["max_acceleration_applied"] = max_acc_;
    s["deadlock_rule_activations"] = deadlock_activations_;
    s["deadlock_rule"] =
        "stalled (‖v‖ < 0.05β, not at goal, barrier active): nominal += 0.3α·J·ê_goal, J = rotation by −90°";
    s["share_rule"] = cfg_.zbf.share_rule == online::ZbfShareRule::kAlphaRatio ? "alpha_ratio (6.22)" : "capacity";
    s["velocity_barrier"] = "u_c ≤ (β − v_c)/T, −u_c ≤ (β + v_c)/T (first-order barrier, exact under zero-order hold)";
    s["samples_per_control_period"] = kSubsteps;
    s["neighbour_radius_m"] = max_radius_;
    s["corrected_6_23_radius_m"] = zbf_.corrected_radius(0);
    s["K"] = MatrixToJson(cfg_.K);
    s["c"] = cfg_.c;
    return s;
  }

  void Write(Recorder& out, const RunRecord&) const override {
    out.Csv("states", states_, 1);
    out.Csv("barrier", barrier_, 1);
    if (out.figures()) {
      WriteFigures(out);
      WriteAnimation(out);
    }
  }

 private:
  // Barrier, clearance and speed at every sample; the CSV rows at control
  // instants (every csv_every-th, and the last).
  void Record(double time, bool control_instant, int k) {
    const int n = cfg_.n;
    double h = kInf, cl = kInf, ho = kInf;
    sampler_.Sample(cfg_, pos_, vel_, h, cl, ho);
    min_h_ = std::min(min_h_, h);
    min_clear_ = std::min(min_clear_, cl);
    min_h_obs_ = std::min(min_h_obs_, ho);
    for (int i = 0; i < n; ++i) max_speed_ = std::max(max_speed_, vel_[i].lpNorm<Eigen::Infinity>());
    frame_min_clear_ = std::min(frame_min_clear_, cl);
    if (control_instant && (k % frame_every_ == 0 || k == cfg_.steps)) {
      frames_.push_back(pos_);
      frame_t_.push_back(time);
      frame_clearance_.push_back(frame_min_clear_);
      frame_min_clear_ = kInf;
    }
    if (!control_instant || (k % csv_every_ != 0 && k != cfg_.steps)) return;
    std::vector<double> row = {time};
    for (int i = 0; i < n; ++i) {
      for (double q : {pos_[i].x(), pos_[i].y(), vel_[i].x(), vel_[i].y(), u_[i].x(), u_[i].y()}) row.push_back(q);
    }
    states_.AddRow(std::move(row));
    std::vector<double> brow = {time, h, cl};
    for (const auto& [i, j] : pairs_)
      brow.push_back(
          SignedBarrier(pos_[i], vel_[i], pos_[j], vel_[j], cfg_.alpha[i] + cfg_.alpha[j], cfg_.zbf.safety_distance_m));
    for (int i = 0; i < n && n <= 10; ++i)
      for (const auto& ob : cfg_.zbf.obstacles)
        brow.push_back(SignedBarrier(pos_[i], vel_[i], ob.centre, Eigen::Vector2d::Zero(), cfg_.alpha[i],
                                     cfg_.zbf.safety_distance_m + ob.radius_m));
    barrier_.AddRow(std::move(brow));
  }

  void WriteFigures(Recorder& w) const;
  // swarm_data.js and swarm_player.js (swarm_animation.h): the robots moving,
  // from the recorded positions, thinned to what the canvas shows.
  void WriteAnimation(Recorder& w) const;

  const Problem* p_ = nullptr;
  Ch6Config cfg_;
  online::ZbfQpController zbf_;
  online::LqrConsensusController lqr_;
  std::vector<Eigen::Vector2d> pos_, vel_, u_nom_, u_, u_prev_nom_, u_prev_;
  double max_radius_ = 0.0;
  Sampler sampler_;
  std::vector<std::pair<int, int>> pairs_;  // pairs tracked individually (small N)
  TimeSeriesTable states_, barrier_;
  // Every frame_every_-th control instant (about kFrames over the run, and
  // the last): all positions, and the smallest clearance over every sample
  // since the previous frame (figures and the animation; the CSVs keep their rows).
  std::vector<std::vector<Eigen::Vector2d>> frames_;
  std::vector<double> frame_t_, frame_clearance_;
  long frame_every_ = 1;
  double frame_min_clear_ = kInf;
  std::vector<Eigen::Vector2d> goals_;
  int csv_every_ = 1;
  std::unique_ptr<models::Rk4Integrator> rk4_;
  Eigen::VectorXd X_;
  double min_h_ = kInf, min_clear_ = kInf, min_h_obs_ = kInf, max_speed_ = 0.0, max_acc_ = 0.0, max_kkt_ = 0.0;
  int qp_infeasible_steps_ = 0, fallback_steps_ = 0, deadlock_activations_ = 0, centralized_failures_ = 0;
  int repaired_agent_steps_ = 0, repair_max_group_ = 0;
  std::vector<double> qp_us_;
  std::map<std::string, int> centralized_failure_status_;
  int centralized_cold_retries_ = 0;
  // Centralized steps whose active set the interior point had to find (the
  // first step, and any whose warm active set did not settle).
  int centralized_interior_point_steps_ = 0;
  online::ProjectionQpSolver sparse_;
  online::SparseQpResult prev_sparse_;
  Eigen::SparseMatrix<double> prev_A_;
  double final_err_ = 0.0;
  int arrived_ = 0;
};

void Ch6Scenario::WriteFigures(Recorder& w) const {
  const int n = cfg_.n;
  const std::vector<double> t = states_.Column("t_s");
  if (n <= 10) {
    for (const char* axis : {"x", "y"}) {
      std::vector<PlotSeries> ser;
      for (int i = 0; i < n; ++i) {
        ser.push_back({"p_" + std::string(axis) + "," + std::to_string(i + 1), t,
                       states_.Column("p" + std::string(axis) + "_" + std::to_string(i)), false});
        const double g = axis[0] == 'x' ? goals_[i].x() : goals_[i].y();
        ser.push_back({"goal " + std::to_string(i + 1), {t.front(), t.back()}, {g, g}, false});
      }
      PlotOptions o;
      o.title = std::string(axis[0] == 'x' ? "Fig. 6.4" : "Fig. 6.5") + ": tracking in " + axis;
      o.y_label = std::string(axis) + " (m)";
      const std::string name = std::string(axis[0] == 'x' ? "fig6_4_x" : "fig6_5_y");
      w.Figure(name, ser, o, o.title);
    }
  }
  {
    // Planar trajectories on equal axis scales. A swarm (N > 12) has no
    // per-robot legend: each robot is coloured by its start angle about the
    // swarm's centre, with its start (ring) and goal (cross) marked; at most
    // 100 robots are drawn, evenly spread over the numbering.
    const bool swarm = n > kLegendRobots;
    const int stride = std::max(1, (n + kPlaneRobots - 1) / kPlaneRobots);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) centre += frames_.front()[i] / n;
    std::vector<PlotSeries> ser;
    PlotSeries starts{"start", {}, {}, true}, goals{"goal", {}, {}, true};
    starts.marker = MarkerShape::kRing;
    goals.marker = MarkerShape::kCross;
    goals.colour = starts.colour = swarm ? "#555" : "";
    int drawn = 0;
    for (int i = 0; i < n; i += stride, ++drawn) {
      PlotSeries s{swarm ? "" : "robot " + std::to_string(i + 1), {}, {}, false};
      for (const auto& snap : frames_) {
        s.x.push_back(snap[i].x());
        s.y.push_back(snap[i].y());
      }
      if (swarm) {
        const Eigen::Vector2d d = frames_.front()[i] - centre;
        s.colour = WheelColour((std::atan2(d.y(), d.x()) + 2 * M_PI) / (2 * M_PI));
        s.line_width = 0.8;
      }
      starts.x.push_back(s.x.front());
      starts.y.push_back(s.y.front());
      goals.x.push_back(goals_[i].x());
      goals.y.push_back(goals_[i].y());
      ser.push_back(std::move(s));
    }
    for (std::size_t o = 0; o < cfg_.zbf.obstacles.size(); ++o) {
      PlotSeries c{"obstacle " + std::to_string(o + 1), {}, {}, false};
      const double r = std::max(cfg_.zbf.obstacles[o].radius_m, 0.01);
      for (int k = 0; k <= 64; ++k) {
        const double a = 2 * M_PI * k / 64;
        c.x.push_back(cfg_.zbf.obstacles[o].centre.x() + r * std::cos(a));
        c.y.push_back(cfg_.zbf.obstacles[o].centre.y() + r * std::sin(a));
      }
      c.colour = "#444";
      ser.push_back(std::move(c));
    }
    ser.push_back(std::move(starts));
    ser.push_back(std::move(goals));
    PlotOptions o;
    o.title = "Fig. 6.6: trajectories in the plane" +
              (drawn < n ? " (" + std::to_string(drawn) + " of " + std::to_string(n) + " robots)" : std::string());
    o.x_label = "x (m)";
    o.y_label = "y (m)";
    o.equal_axes = true;
    o.width_px = 720;
    o.height_px = 560;
    if (swarm) {
      o.legend_note = "colour: start angle";
      o.max_points_per_series = 400;
    }
    w.Figure("fig6_6_plane", ser, o, o.title);
  }
  {
    // The smallest clearance ‖Δp‖ − D_s (minus an obstacle's radius) over
    // every tracked pair at each recorded instant: below zero is a collision.
    const std::vector<double>& tb = frame_t_;
    PlotSeries clearance{"min clearance", tb, frame_clearance_, false};
    PlotSeries zero{"D_s reached (0)", {tb.front(), tb.back()}, {0.0, 0.0}, false};
    zero.colour = "#d62728";
    zero.line_width = 1.0;
    clearance.colour = "#1f77b4";
    PlotOptions o;
    o.title = "Minimum clearance over time (N = " + std::to_string(n) + ")";
    o.y_label = "min ‖p_i − p_j‖ − D_s (m)";
    w.Figure("min_clearance", {clearance, zero}, o, o.title);
  }
  {
    std::vector<PlotSeries> ser;
    const std::vector<double> tb = barrier_.Column("t_s");
    for (std::size_t k = 3; k < barrier_.columns.size(); ++k)
      ser.push_back({barrier_.columns[k], tb, barrier_.Column(barrier_.columns[k]), false});
    ser.push_back({"min over pairs", tb, barrier_.Column("min_barrier"), false});
    PlotOptions o;
    o.title = "Fig. 6.7: barrier functions h_ij (6.15)";
    o.y_label = "h";
    w.Figure("fig6_7_barrier", ser, o, o.title);
  }
}

void Ch6Scenario::WriteAnimation(Recorder& w) const {
  if (frames_.empty()) return;
  SwarmTrack track;
  track.title = p_->name;
  track.t_s = frame_t_;
  track.positions = frames_;
  track.goals = goals_;
  for (const auto& ob : cfg_.zbf.obstacles) {
    track.obstacle_centres.push_back(ob.centre);
    track.obstacle_radii_m.push_back(ob.radius_m);
  }
  track.robot_radius_m = 0.5 * cfg_.zbf.safety_distance_m;
  w.Text("swarm_data.js", SwarmDataScript(track));
  w.Text("swarm_player.js", SwarmPlayerScript());
}

std::string Ch6Text(const nlohmann::json& s) {
  std::ostringstream o;
  o << s["scenario"].get<std::string>() << " (" << s["qp"].get<std::string>() << ", N = " << s["num_agents"]
    << "): min_barrier " << s["min_barrier"] << ", min_clearance " << s["min_clearance"] << " m, arrived "
    << s["arrived"] << "/" << s["num_agents"] << ", final_tracking_error " << s["final_tracking_error"]
    << " m, qp_infeasible_steps " << s["qp_infeasible_steps"] << ", fallback_steps " << s["fallback_steps"]
    << ", qp_time_us_mean " << s["qp_time_us_mean"];
  return o.str();
}

const bool kRegistered = RegisterScenario([] {
  ScenarioKind k;
  k.controller_kind = "lqr_zbf_qp";
  k.report_title = "LQR consensus with ZBF-QP safety";
  k.gains = OfflineGains::kLqrConsensus;
  k.make = [] { return std::make_unique<Ch6Scenario>(); };
  k.check = [](const Problem& p) { Ch6Scenario().ConfigureProblem(p); };
  k.text = Ch6Text;
  k.report_metrics = {"status",          "min_barrier",          "min_clearance", "qp_infeasible_steps",
                      "fallback_steps",  "final_tracking_error", "arrived",       "num_agents",
                      "qp_time_us_mean", "qp_time_us_p99"};
  k.report_key_numbers = {
      {"K, the LQR consensus gain", "(6.27)", "simulation.K", false},
      {"c, the coupling gain", "(6.3)", "simulation.c", false},
      {"smallest barrier h_ij", "(6.15)", "simulation.min_barrier", true},
      {"smallest clearance ‖Δp‖ − D_s, m", "", "simulation.min_clearance", true},
      {"robots arrived", "", "simulation.arrived", true},
      {"of", "", "simulation.num_agents", false},
      {"final tracking error, m", "", "simulation.final_tracking_error", false},
      {"corrected neighbour radius, m", "(6.23)", "simulation.corrected_6_23_radius_m", false},
      {"control steps with an infeasible QP", "(6.24)", "simulation.qp_infeasible_steps", false},
      {"agent-steps on the fallback", "", "simulation.fallback_steps", false},
      {"mean QP time per robot, µs (a timing)", "", "simulation.qp_time_us_mean", false},
  };
  return k;
}());

}  // namespace
}  // namespace concord::problems
