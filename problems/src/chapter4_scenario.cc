// Scenario runner of Chapter 4 (issue 8): `concord simulate PROBLEM --out DIR`
// for controller kind `rbfnn_fault_tolerant` on reactors (4.44), and its
// section of `concord reproduce` (the run with and without faults).
//
// The closed loop is integrated in continuous time: the state is
// [x_{i,1}, x_{i,2}, θ̂_i, ϑ̂_i] for every agent i, the controllers
// (online::RbfnnFaultTolerantController) are evaluated inside the right-hand
// side with the neighbours' messages of the same instant, the faulty actuator
// (4.3) (models::ActuatorFault) maps ω_i to u^F_i, and the plant is
// models::NonlinearReactor. Integrator: Dormand–Prince 5(4) with error control
// (relative and absolute tolerance 1e-8, largest step = the output period
// `time.step_s`); samples every `time.step_s` by dense output.
//
// When a signal blows up — an output reaches its bound (χ → ±∞), a control
// term is not finite, or the integrator cannot continue — the run ends there
// with a status word and the time (located by restarting with ever smaller
// steps down to 1e-10 s), never with a crash or a silent NaN.
//
// Metrics (summary.json):
//  * min_constraint_margin: min over agents and samples of
//    min(x_{i,1} + k_a, k_b − x_{i,1}) (> 0 ⇔ the constraint (4.2) held);
//  * tracking_rms_last_20pct: √(mean over agents and the samples with
//    t ≥ 0.8·horizon of (y_i − y_r)²) (null when the run ended earlier);
//  * max_abs_input: max |ω_i| (the designed input) over agents and samples;
//    max_abs_actuator_output likewise for u^F_i;
//  * finite: the run reached the horizon and every sample is finite.

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/actuator_fault.h"
#include "concord/models/adaptive_integrator.h"
#include "concord/models/nonlinear_reactor.h"
#include "concord/online/rbfnn_fault_tolerant_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/scenario_registry.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Num(const nlohmann::json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

// ---- setup from the validated problem ---------------------------------------

online::RbfnnFaultTolerantControllerOptions ControllerOptions(const Problem& p) {
  const nlohmann::json& c = p.controller;
  online::RbfnnFaultTolerantControllerOptions o;
  o.order = 2;
  o.constraint = {.ka = c["k_a"].get<double>(),
                  .kb = c["k_b"].get<double>(),
                  .ka_bar = c["k_a_bar"].get<double>(),
                  .kb_bar = c["k_b_bar"].get<double>()};
  o.c = JsonToVector(c["c"]);
  o.mu = c["mu"].get<double>();
  o.tau = c["tau"].get<double>();
  o.kappa = c["kappa"].get<double>();
  o.delta = c["delta"].get<double>();
  o.epsilon = c["epsilon"].get<double>();
  const nlohmann::json& r = c["rbf"];
  o.rbf.nodes = r["nodes"].get<int>();
  o.rbf.lo = r["lower"].get<double>();
  o.rbf.hi = r["upper"].get<double>();
  o.rbf.width = r["width"].get<double>();
  const std::string layout = r.contains("layout") ? r["layout"].get<std::string>() : "diagonal";
  o.rbf.layout = layout == "grid" ? online::RbfCentreLayout::kGrid : online::RbfCentreLayout::kDiagonal;
  // Not given by the thesis (stated in the header of
  // rbfnn_fault_tolerant_controller.h): θ̂(0) = 0, ϑ̂(0) = 1, the coupling
  // term of (4.26) that cancels the cross term of (4.15).
  o.theta_hat0 = Num(c, "theta_hat0", 0.0);
  o.vartheta_hat0 = Num(c, "vartheta_hat0", 1.0);
  if (c.contains("last_step_coupling") && c["last_step_coupling"] == "as_printed") {
    o.last_step_coupling = online::LastStepCoupling::kAsPrinted;
  }
  return o;
}

models::NonlinearReactorParameters ReactorParameters(const nlohmann::json& a) {
  models::NonlinearReactorParameters r;
  r.residence_time1 = a["T1"].get<double>();
  r.residence_time2 = a["T2"].get<double>();
  r.reaction1 = a["C1"].get<double>();
  r.reaction2 = a["C2"].get<double>();
  r.volume1 = a["v1"].get<double>();
  r.volume2 = a["v2"].get<double>();
  r.recycle2 = a["R2"].get<double>();
  r.feed = a["g"].get<double>();
  return r;
}

// The `fault` map of an agent (FaultSchema in kinds/model_kinds.cc) as (4.3).
std::optional<models::ActuatorFault> Fault(const nlohmann::json& a, int agent) {
  if (!a.contains("fault") || a["fault"].is_null()) return std::nullopt;
  const nlohmann::json& f = a["fault"];
  models::ActuatorFault fault;
  fault.onset_s = f["start_s"].get<double>();
  fault.relative_to_onset = false;  // t is absolute time (the schema's statement)
  fault.rho = models::TimeFunction::Sine(Num(f, "rho_amplitude", 0.0), Num(f, "rho_frequency_rad_s", 0.0),
                                         Num(f, "rho_offset", 1.0));
  const double h_amp = Num(f, "h_amplitude", 0.0), h_slope = Num(f, "h_slope", 0.0);
  if (h_amp != 0.0 && h_slope != 0.0) {
    throw InputError("agents[" + std::to_string(agent) + "].fault",
                     "h_amplitude and h_slope cannot both be non-zero (h(t) is a sinusoid or a ramp)", "");
  }
  fault.bias = h_slope != 0.0
                   ? models::TimeFunction::Linear(h_slope, Num(f, "h_offset", 0.0))
                   : models::TimeFunction::Sine(h_amp, Num(f, "h_frequency_rad_s", 0.0), Num(f, "h_offset", 0.0));
  if (fault.Validate() != Status::kSolved) {
    throw InputError("agents[" + std::to_string(agent) + "].fault", "coefficients must be finite", "");
  }
  return fault;
}

// ---- the run ------------------------------------------------------------------

struct Failure {
  bool happened = false;
  double t = kNaN;
  int agent = -1;
  std::string word;  // constraint_violated | non_finite | integration_failed
  std::string reason;
};

struct Series {
  std::vector<double> t, yr;
  // [sample][agent]
  std::vector<std::vector<double>> x1, x2, theta, vartheta, omega, uf, z1, z2, margin, phi1, phi2;
};

struct Ch4Run {
  std::string status = "integration_failed";
  bool completed = false;
  Failure failure;
  Series s;
  double horizon = 0.0;
  double t_reached = 0.0;
  long steps = 0, rhs_evaluations = 0;
  double wall_s = 0.0;
  double ka = 0.0, kb = 0.0;
  std::vector<std::optional<models::ActuatorFault>> faults;
  std::vector<bool> faults_enabled;
  nlohmann::json failure_state;  // the last finite state when the run ended early
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const Problem& p) : p_(p), n_(p.num_agents()) {
    std::string why;
    const online::RbfnnFaultTolerantControllerOptions o = ControllerOptions(p);
    ctl_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      if (ctl_[i].Setup(o, &why) != Status::kSolved) throw InputError("controller: " + why);
      plants_.emplace_back(ReactorParameters(p.agents[i].parameters));
      faults_.push_back(Fault(p.agents[i].parameters, i));
      const nlohmann::json& a = p.agents[i].parameters;
      // Off when either the shared `model` section or the agent's entry says
      // so (the agent schema's default `true` would otherwise mask a shared
      // `model.faults_enabled: false`).
      const bool model_enabled = !p.model.contains("faults_enabled") || p.model["faults_enabled"].get<bool>();
      const bool enabled = model_enabled && (!a.contains("faults_enabled") || a["faults_enabled"].get<bool>());
      faults_enabled_.push_back(enabled);
      if (a.at("g").get<double>() / a.at("v2").get<double>() <= 0.0) {
        throw InputError("agents[" + std::to_string(i) + "].g", "g/v2 must be > 0 (sgn(g_i) = +1 is assumed)", "");
      }
    }
    messages_ = Eigen::MatrixXd::Zero(online::RbfnnFaultTolerantController::kMessageSize, n_);
    neighbours_.resize(n_);
    const Eigen::MatrixXd& adj = p.graph.adjacency();
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        if (adj(i, j) > 0.0) neighbours_[i].push_back({j, adj(i, j), messages_.col(j).data()});
      }
    }
    pinning_ = p.graph.pinning().size() == n_ ? p.graph.pinning() : Eigen::VectorXd::Zero(n_);
    omega_ = Eigen::VectorXd::Zero(n_);
    uf_ = Eigen::VectorXd::Zero(n_);
    u_ = Eigen::VectorXd::Zero(1);
    uin_ = Eigen::VectorXd::Zero(1);
    xdot_ = Eigen::VectorXd::Zero(2);
  }

  int size() const { return 4 * n_; }
  Eigen::VectorXd InitialState() const {
    Eigen::VectorXd s(4 * n_);
    for (int i = 0; i < n_; ++i) {
      s.segment(4 * i, 2) = p_.agents[i].x0;
      s[4 * i + 2] = ctl_[i].options().theta_hat0;
      s[4 * i + 3] = ctl_[i].options().vartheta_hat0;
    }
    return s;
  }
  double LeaderOutput(double t) const { return p_.leader->Evaluate(t)[0]; }

  // Evaluates every controller at (t, s); false (with `failure`) when one fails.
  bool Controls(double t, const double* s, Failure* failure) {
    for (int i = 0; i < n_; ++i) {
      // An output at or beyond its bound first (a neighbour's NaN message
      // would otherwise be blamed on the agent that receives it).
      if (std::isfinite(s[4 * i]) && !ctl_[i].transform().Contains(s[4 * i])) {
        if (failure != nullptr) {
          failure->happened = true;
          failure->t = t;
          failure->agent = i;
          failure->word = "constraint_violated";
          failure->reason = "x_{" + std::to_string(i + 1) + ",1} reached its bound (χ → ±∞)";
        }
        return false;
      }
      ctl_[i].ComputeMessage(s + 4 * i, messages_.col(i));
    }
    const double yr = LeaderOutput(t);
    for (int i = 0; i < n_; ++i) {
      ctl_[i].SetEstimates(s[4 * i + 2], s[4 * i + 3]);
      online::AgentInputs in;
      in.time_s = t;
      in.state = s + 4 * i;
      in.neighbours = neighbours_[i];
      in.leader_weight = pinning_[i];
      in.leader = &yr;
      const Status st = ctl_[i].Step(in, u_);
      if (st != Status::kSolved) {
        if (failure != nullptr) {
          failure->happened = true;
          failure->t = t;
          failure->agent = i;
          const online::RbfnnStepDiagnostics& d = ctl_[i].last_step();
          if (!d.output_inside && std::isfinite(s[4 * i])) {
            failure->word = "constraint_violated";
            failure->reason = "x_{" + std::to_string(i + 1) + ",1} reached its bound (χ → ±∞)";
          } else {
            failure->word = "non_finite";
            failure->reason = std::string("agent ") + std::to_string(i + 1) + ": " +
                              (d.reason[0] != '\0' ? d.reason : "a message or the state is not finite");
          }
        }
        return false;
      }
      omega_[i] = u_[0];
      const bool faulty = faults_enabled_[i] && faults_[i].has_value();
      uf_[i] = faulty ? faults_[i]->Apply(t, u_[0]) : u_[0];
    }
    return true;
  }

  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> ds) {
    if (!Controls(t, s.data(), &rhs_failure_)) {
      ds.setConstant(kNaN);
      return;
    }
    for (int i = 0; i < n_; ++i) {
      uin_[0] = uf_[i];
      plants_[i].Derivative(t, s.segment(4 * i, 2), uin_, xdot_);
      ds.segment(4 * i, 2) = xdot_;
      ctl_[i].EstimateDerivatives(&ds[4 * i + 2], &ds[4 * i + 3]);
    }
  }

  const online::RbfnnFaultTolerantController& controller(int i) const { return ctl_[i]; }
  double omega(int i) const { return omega_[i]; }
  double actuator_output(int i) const { return uf_[i]; }
  const Failure& rhs_failure() const { return rhs_failure_; }
  void ClearRhsFailure() { rhs_failure_ = Failure(); }
  const std::vector<std::optional<models::ActuatorFault>>& faults() const { return faults_; }
  const std::vector<bool>& faults_enabled() const { return faults_enabled_; }

 private:
  const Problem& p_;
  int n_;
  std::vector<online::RbfnnFaultTolerantController> ctl_;
  std::vector<models::NonlinearReactor> plants_;
  std::vector<std::optional<models::ActuatorFault>> faults_;
  std::vector<bool> faults_enabled_;
  Eigen::MatrixXd messages_;
  std::vector<std::vector<online::NeighbourMessage>> neighbours_;
  Eigen::VectorXd pinning_, omega_, uf_, u_, uin_, xdot_;
  Failure rhs_failure_;
};

// Why the run could not continue from the last finite state (t, state):
// an output at its bound, a finite-time escape (the state or a control term
// became non-finite within the smallest step tried), or an integrator stop.
Failure Classify(ClosedLoop& loop, double t, const Eigen::VectorXd& state, const Failure& rhs,
                 const models::AdaptiveIntegrator& integ, nlohmann::json* at_failure) {
  Failure f;
  f.happened = true;
  f.t = t;
  const int n = static_cast<int>(state.size() / 4);
  double min_margin = std::numeric_limits<double>::infinity();
  int min_agent = 0;
  nlohmann::json agents = nlohmann::json::array();
  Failure ignored;
  const bool controls = loop.Controls(t, state.data(), &ignored);
  double max_omega = 0.0;
  int max_agent = 0;
  for (int i = 0; i < n; ++i) {
    const double m = loop.controller(i).transform().Margin(state[4 * i]);
    if (m < min_margin) {
      min_margin = m;
      min_agent = i;
    }
    nlohmann::json a = {{"agent", i + 1},
                        {"x1", state[4 * i]},
                        {"x2", state[4 * i + 1]},
                        {"theta_hat", state[4 * i + 2]},
                        {"vartheta_hat", state[4 * i + 3]},
                        {"margin", m}};
    if (controls) {
      a["omega"] = loop.omega(i);
      if (std::fabs(loop.omega(i)) > max_omega) {
        max_omega = std::fabs(loop.omega(i));
        max_agent = i;
      }
    }
    agents.push_back(a);
  }
  *at_failure = {{"time_s", t}, {"agents", agents}};
  const auto& o = loop.controller(0).transform().options();
  std::ostringstream why;
  if (rhs.happened && rhs.word == "constraint_violated") {
    f.word = "constraint_violated";
    f.agent = rhs.agent;
    why << "x_{" << rhs.agent + 1 << ",1} reached its bound within 1e-10 s after t (margin at the last finite state "
        << loop.controller(rhs.agent).transform().Margin(state[4 * rhs.agent]) << ")";
  } else if (min_margin <= 1e-6 * (o.ka + o.kb)) {
    f.word = "constraint_violated";
    f.agent = min_agent;
    why << "x_{" << min_agent + 1 << ",1} reached its bound (margin " << min_margin << ")";
  } else if (rhs.happened || integ.last_stop() == models::IntegrationStop::kNonFiniteState) {
    f.word = "non_finite";
    f.agent = controls ? max_agent : (rhs.agent >= 0 ? rhs.agent : min_agent);
    why << "finite-time escape: the closed-loop state became non-finite within 1e-10 s after t";
    if (controls) why << " (largest |ω| = " << max_omega << " at agent " << max_agent + 1 << ")";
    why << "; smallest output margin then " << min_margin << " (agent " << min_agent + 1 << ")";
  } else {
    f.word = "integration_failed";
    f.agent = min_agent;
    why << models::IntegrationStopName(integ.last_stop());
  }
  f.reason = why.str();
  return f;
}

Ch4Run Run(const Problem& p, ProgressReporter* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!p.leader || p.leader->signal.size() != 1) throw InputError("leader", "expects a scalar leader y_r(t)", "");
  ClosedLoop loop(p);
  Ch4Run run;
  run.ka = p.controller["k_a"].get<double>();
  run.kb = p.controller["k_b"].get<double>();
  run.faults = loop.faults();
  run.faults_enabled = loop.faults_enabled();
  const int n = p.num_agents();
  const double dt = p.time.step_s;
  run.horizon = p.time.horizon_s;

  models::AdaptiveIntegratorOptions io;
  io.absolute_tolerance = 1e-8;
  io.relative_tolerance = 1e-8;
  io.initial_step_s = std::fmin(1e-4, dt);
  io.max_step_s = dt;
  models::AdaptiveIntegrator integ([&loop](double t, const Eigen::Ref<const Eigen::VectorXd>& s,
                                           Eigen::Ref<Eigen::VectorXd> ds) { loop.Rhs(t, s, ds); },
                                   io);
  const Eigen::VectorXd s0 = loop.InitialState();
  integ.Initialize(0.0, s0);

  Eigen::VectorXd s(s0.size());
  auto record = [&](double t, const Eigen::VectorXd& state) -> bool {
    Failure f;
    if (!loop.Controls(t, state.data(), &f)) {
      run.failure = f;
      return false;
    }
    Series& r = run.s;
    r.t.push_back(t);
    r.yr.push_back(loop.LeaderOutput(t));
    auto push = [n](std::vector<std::vector<double>>& v) { v.emplace_back(n, kNaN); };
    for (auto* v : {&r.x1, &r.x2, &r.theta, &r.vartheta, &r.omega, &r.uf, &r.z1, &r.z2, &r.margin, &r.phi1, &r.phi2})
      push(*v);
    for (int i = 0; i < n; ++i) {
      const online::RbfnnFaultTolerantController& c = loop.controller(i);
      r.x1.back()[i] = state[4 * i];
      r.x2.back()[i] = state[4 * i + 1];
      r.theta.back()[i] = state[4 * i + 2];
      r.vartheta.back()[i] = state[4 * i + 3];
      r.omega.back()[i] = loop.omega(i);
      r.uf.back()[i] = loop.actuator_output(i);
      r.z1.back()[i] = c.z()[0];
      r.z2.back()[i] = c.z()[1];
      r.margin.back()[i] = c.last_step().margin;
      r.phi1.back()[i] = c.phi_squared_norms()[0];
      r.phi2.back()[i] = c.phi_squared_norms()[1];
    }
    return true;
  };

  bool ok = record(0.0, s0);
  const long samples = p.time.steps;
  int restarts = 0;
  long steps_before_restarts = 0;
  if (progress != nullptr) progress->Begin("simulate " + p.name);
  for (long k = 1; ok && k <= samples; ++k) {
    const double t = (k == samples) ? run.horizon : k * dt;
    while (integ.t_now() < t) {
      loop.ClearRhsFailure();
      const Status st = integ.Step();
      if (st == Status::kSolved) continue;
      // A failed step: retry from the last accepted state with a ten times
      // smaller step until the failure is located to within 1e-10 s.
      const double tried = std::fmax(integ.t_now() - integ.t_prev(), io.initial_step_s);
      const double next_try = (restarts == 0 ? std::fmin(tried, dt) : tried) * 0.1;
      const Failure rhs = loop.rhs_failure();
      if (next_try >= 1e-10 && restarts < 40) {
        ++restarts;
        steps_before_restarts += integ.steps();
        integ.Initialize(integ.t_now(), integ.state(), next_try);
        continue;
      }
      run.failure = Classify(loop, integ.t_now(), integ.state(), rhs, integ, &run.failure_state);
      ok = false;
      break;
    }
    if (!ok) break;
    restarts = 0;
    integ.Interpolate(t, s);
    ok = record(t, s);
    if (progress != nullptr && k % 100 == 0) progress->Update(static_cast<double>(k) / samples);
  }
  if (progress != nullptr) progress->End();
  if (!ok && run.failure.happened && std::isfinite(run.failure.t) &&
      (run.s.t.empty() || run.failure.t > run.s.t.back())) {
    // The last finite state, so that the figures show the approach.
    Failure ignored;
    if (loop.Controls(integ.t_now(), integ.state().data(), &ignored)) {
      const Failure keep = run.failure;
      (void)record(integ.t_now(), integ.state());
      run.failure = keep;
    }
  }
  run.t_reached = run.s.t.empty() ? 0.0 : run.s.t.back();
  if (run.failure.happened && std::isfinite(run.failure.t)) run.t_reached = std::fmax(run.t_reached, run.failure.t);
  run.completed = ok;
  run.status = ok ? "completed" : run.failure.word;
  run.steps = steps_before_restarts + integ.steps();
  run.rhs_evaluations = integ.rhs_evaluations();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

// ---- metrics, files, figures ---------------------------------------------------

nlohmann::json JsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json Summary(const Problem& p, const Ch4Run& run) {
  const Series& s = run.s;
  const int n = p.num_agents();
  double min_margin = std::numeric_limits<double>::infinity(), min_margin_t = kNaN;
  int min_margin_agent = -1;
  double max_u = 0.0, max_uf = 0.0, max_phi = 0.0, sq = 0.0;
  long count = 0;
  bool finite = run.completed;
  std::vector<double> agent_rms(n, 0.0), agent_max_z1(n, 0.0);
  long agent_count = 0;
  const double tail_start = 0.8 * run.horizon;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const bool tail = run.completed && s.t[k] >= tail_start - 1e-9;
    if (tail) ++agent_count;
    for (int i = 0; i < n; ++i) {
      const double m = std::fmin(s.x1[k][i] + run.ka, run.kb - s.x1[k][i]);
      if (m < min_margin) {
        min_margin = m;
        min_margin_t = s.t[k];
        min_margin_agent = i;
      }
      max_u = std::fmax(max_u, std::fabs(s.omega[k][i]));
      max_uf = std::fmax(max_uf, std::fabs(s.uf[k][i]));
      max_phi = std::fmax(max_phi, std::fmax(s.phi1[k][i], s.phi2[k][i]));
      for (auto* v : {&s.x1, &s.x2, &s.theta, &s.vartheta, &s.omega, &s.uf, &s.z1, &s.z2})
        finite = finite && std::isfinite((*v)[k][i]);
      if (tail) {
        const double e = s.x1[k][i] - s.yr[k];
        sq += e * e;
        ++count;
        agent_rms[i] += e * e;
        agent_max_z1[i] = std::fmax(agent_max_z1[i], std::fabs(s.z1[k][i]));
      }
    }
  }
  // The run that ended at a bound: the margin there is 0 (the state reached it).
  if (run.failure.word == "constraint_violated") {
    min_margin = 0.0;
    min_margin_t = run.failure.t;
    min_margin_agent = run.failure.agent;
  }
  nlohmann::json j;
  j["scenario"] = p.name;
  j["controller_kind"] = p.controller_kind;
  j["status"] = run.status;
  j["completed"] = run.completed;
  j["finite"] = finite;
  j["horizon_s"] = run.horizon;
  j["t_reached_s"] = run.t_reached;
  j["min_constraint_margin"] = JsonNumber(min_margin);
  j["min_constraint_margin_agent"] = min_margin_agent + 1;
  j["min_constraint_margin_time_s"] = JsonNumber(min_margin_t);
  j["tracking_rms_last_20pct"] = count > 0 ? JsonNumber(std::sqrt(sq / count)) : nlohmann::json(nullptr);
  j["max_abs_input"] = JsonNumber(max_u);
  j["max_abs_actuator_output"] = JsonNumber(max_uf);
  j["max_phi_squared_norm"] = JsonNumber(max_phi);
  if (run.failure.happened) {
    j["failure"] = {{"status", run.failure.word},
                    {"time_s", JsonNumber(run.failure.t)},
                    {"agent", run.failure.agent + 1},
                    {"reason", run.failure.reason},
                    {"last_finite_state", run.failure_state}};
  } else {
    j["failure"] = nullptr;
  }
  nlohmann::json agents = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    nlohmann::json a;
    a["agent"] = i + 1;
    a["tracking_rms_last_20pct"] =
        agent_count > 0 ? JsonNumber(std::sqrt(agent_rms[i] / agent_count)) : nlohmann::json(nullptr);
    a["max_abs_z1_last_20pct"] = agent_count > 0 ? JsonNumber(agent_max_z1[i]) : nlohmann::json(nullptr);
    if (!s.t.empty()) {
      a["final_theta_hat"] = JsonNumber(s.theta.back()[i]);
      a["final_vartheta_hat"] = JsonNumber(s.vartheta.back()[i]);
    }
    const auto& f = run.faults[i];
    a["fault_enabled"] = run.faults_enabled[i] && f.has_value();
    if (f.has_value()) {
      a["fault_kind"] = std::string(models::ActuatorFaultKindName(f->Kind()));
      a["fault_onset_s"] = f->onset_s;
      a["fault_rho"] = f->rho.ToString();
      a["fault_h"] = f->bias.ToString();
      const models::Table41Check check = f->CheckTable41(0.0, run.horizon);
      a["fault_table41_satisfied"] = check.satisfied;
      a["fault_rho_range"] = {check.rho_min, check.rho_max};
      a["fault_h_range"] = {check.bias_min, check.bias_max};
      if (!check.message.empty()) a["fault_table41_message"] = check.message;
    }
    agents.push_back(a);
  }
  j["agents"] = agents;
  j["integrator"] = {{"method", "dormand_prince5"}, {"relative_tolerance", 1e-8},
                     {"absolute_tolerance", 1e-8},  {"max_step_s", p.time.step_s},
                     {"steps", run.steps},          {"rhs_evaluations", run.rhs_evaluations}};
  j["wall_time_s"] = run.wall_s;
  return j;
}

std::string TextSummary(const nlohmann::json& j);

// One CSV table: time (and y_r), then the per-agent columns of each block.
TimeSeriesTable Table(const Series& s, bool with_yr,
                      const std::vector<std::pair<std::string, const std::vector<std::vector<double>>*>>& blocks) {
  TimeSeriesTable table;
  table.columns.push_back("t_s");
  if (with_yr) table.columns.push_back("y_r");
  const std::size_t n = s.t.empty() ? 0 : blocks.front().second->front().size();
  for (const auto& [name, data] : blocks) {
    for (std::size_t i = 0; i < n; ++i) table.columns.push_back(name + "_" + std::to_string(i + 1));
  }
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    std::vector<double> row{s.t[k]};
    if (with_yr) row.push_back(s.yr[k]);
    for (const auto& [name, data] : blocks) {
      for (std::size_t i = 0; i < n; ++i) row.push_back((*data)[k][i]);
    }
    table.AddRow(std::move(row));
  }
  return table;
}

std::vector<PlotSeries> AgentSeries(const Series& s, const std::vector<std::vector<double>>& v,
                                    const std::string& symbol) {
  std::vector<PlotSeries> out;
  const std::size_t n = s.t.empty() ? 0 : v.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    PlotSeries ps;
    ps.label = symbol + " agent " + std::to_string(i + 1);
    ps.x = s.t;
    for (const auto& row : v) ps.y.push_back(row[i]);
    out.push_back(std::move(ps));
  }
  return out;
}

void WriteFigures(ResultsWriter& w, const Ch4Run& run, const std::string& tag) {
  const Series& s = run.s;
  auto plot = [&](const std::string& name, const std::vector<PlotSeries>& series, const std::string& title,
                  const std::string& ylabel) {
    PlotOptions o;
    o.title = title + tag;
    o.y_label = ylabel;
    w.WriteFigure(name, series, o, title);
  };
  std::vector<PlotSeries> outputs = AgentSeries(s, s.x1, "x_{i,1}");
  outputs.push_back({"y_r", s.t, s.yr, false});
  outputs.push_back({"−k_a", s.t, std::vector<double>(s.t.size(), -run.ka), false});
  outputs.push_back({"k_b", s.t, std::vector<double>(s.t.size(), run.kb), false});
  plot("fig4_4_outputs", outputs, "Fig. 4.4: outputs x_{i,1}, leader y_r and the bounds (4.2)", "x_{i,1}");
  plot("fig4_5_states_x2", AgentSeries(s, s.x2, "x_{i,2}"), "Fig. 4.5: states x_{i,2}", "x_{i,2}");
  std::vector<PlotSeries> est = AgentSeries(s, s.theta, "θ̂");
  for (PlotSeries& ps : AgentSeries(s, s.vartheta, "ϑ̂")) est.push_back(std::move(ps));
  plot("fig4_6_estimates", est, "Fig. 4.6: estimates θ̂_i (4.13) and ϑ̂_i (4.33)", "estimate");
  std::vector<PlotSeries> in = AgentSeries(s, s.omega, "ω");
  for (PlotSeries& ps : AgentSeries(s, s.uf, "u^F")) in.push_back(std::move(ps));
  plot("fig4_7_inputs", in, "Fig. 4.7: designed input ω_i (4.31) and actuator output u^F_i (4.3)", "input");
  std::vector<PlotSeries> err = AgentSeries(s, s.z1, "z_{i,1}");
  for (PlotSeries& ps : AgentSeries(s, s.z2, "z_{i,2}")) err.push_back(std::move(ps));
  plot("fig4_8_errors", err, "Fig. 4.8: errors z_{i,1} (4.6) and z_{i,2}", "error");
}

// Runs, writes CSVs, figures, summary.json and index.html into `dir`;
// returns the summary. `files` receives the written files (relative to dir).
nlohmann::json RunAndWrite(const Problem& p, const std::filesystem::path& dir, const std::string& tag,
                           ProgressReporter* progress, std::vector<std::string>* files) {
  const Ch4Run run = Run(p, progress);
  ResultsWriter w(dir, "Chapter 4: " + p.name + tag);
  const Series& s = run.s;
  const int every = p.output.contains("csv_every") ? p.output["csv_every"].get<int>() : 1;
  w.WriteCsv("states", Table(s, true, {{"x1", &s.x1}, {"x2", &s.x2}}), every);
  w.WriteCsv("inputs", Table(s, false, {{"omega", &s.omega}, {"uF", &s.uf}}), every);
  w.WriteCsv("estimates", Table(s, false, {{"theta_hat", &s.theta}, {"vartheta_hat", &s.vartheta}}), every);
  w.WriteCsv("errors", Table(s, false, {{"z1", &s.z1}, {"z2", &s.z2}, {"phi1_sq", &s.phi1}, {"phi2_sq", &s.phi2}}),
             every);
  const bool figures = !p.output.contains("figures") || p.output["figures"].get<bool>();
  if (figures) WriteFigures(w, run, tag);
  nlohmann::json summary = Summary(p, run);
  w.Finish(summary, TextSummary(summary), files);
  return summary;
}

std::string Fmt(const nlohmann::json& v) { return BriefValueText(v); }

std::string TextSummary(const nlohmann::json& j) {
  std::ostringstream o;
  o << j["scenario"].get<std::string>() << ": " << j["status"].get<std::string>() << " at t = " << Fmt(j["t_reached_s"])
    << " s of " << Fmt(j["horizon_s"]) << " s; min_constraint_margin " << Fmt(j["min_constraint_margin"])
    << ", tracking_rms_last_20pct " << Fmt(j["tracking_rms_last_20pct"]) << ", max_abs_input "
    << Fmt(j["max_abs_input"]) << ", finite " << Fmt(j["finite"]);
  if (!j["failure"].is_null()) {
    o << "\n  " << j["failure"]["status"].get<std::string>() << " at t = " << Fmt(j["failure"]["time_s"])
      << " s: " << j["failure"]["reason"].get<std::string>();
  }
  return o.str();
}

// The problem with every actuator fault switched off.
Problem WithoutFaults(const Problem& p) {
  Problem q = p;
  q.model["faults_enabled"] = false;
  for (AgentSpec& a : q.agents) a.parameters["faults_enabled"] = false;
  return q;
}

const bool kRegistered = [] {
  RegisterSimulator("rbfnn_fault_tolerant", [](const SimulateRequest& r) {
    SimulateOutcome out;
    if (!r.gains_path.empty()) {
      throw InputError("--gains", "controller kind rbfnn_fault_tolerant has no offline design (no gains file)",
                       r.gains_path);
    }
    out.summary = RunAndWrite(*r.problem, r.out_dir, "", r.progress, nullptr);
    out.exit_code = out.summary["completed"].get<bool>() ? 0 : 1;
    out.text = TextSummary(out.summary);
    return out;
  });
  RegisterReportSection(
      "rbfnn_fault_tolerant",
      {"Chapter 4: RBFNN fault-tolerant consensus, with and without actuator faults", [](const ReportContext& ctx) {
         ReportSection sec;
         sec.title = "Chapter 4 (" + ctx.problem->name + "): fault-tolerant constrained consensus, faults on and off";
         std::ostringstream html;
         bool all_ok = true;
         for (const bool faulty : {true, false}) {
           const std::string sub = faulty ? "with_faults" : "without_faults";
           const Problem q = faulty ? *ctx.problem : WithoutFaults(*ctx.problem);
           std::vector<std::string> files;
           // The run with the file's faults is the simulation section's, when it ran.
           const bool reuse = faulty && ctx.simulation_summary != nullptr;
           const nlohmann::json j = reuse ? *ctx.simulation_summary
                                          : RunAndWrite(q, ctx.scenario_dir / sub,
                                                        faulty ? " (faults)" : " (no faults)", ctx.progress, &files);
           if (reuse) sec.links.push_back("simulation/index.html");
           // A definite finding: the run reached the horizon, or it ended where
           // an output reached its bound (located in time). Anything else is not.
           all_ok = all_ok && (j["completed"].get<bool>() || j["status"] == "constraint_violated");
           for (const char* key : {"status", "t_reached_s", "min_constraint_margin", "tracking_rms_last_20pct",
                                   "max_abs_input", "finite"}) {
             sec.metrics[sub + "." + key] = j[key];
           }
           if (!j["failure"].is_null()) {
             sec.metrics[sub + ".failure_time_s"] = j["failure"]["time_s"];
             sec.metrics[sub + ".failure_reason"] = j["failure"]["reason"];
           }
           html << "<p><b>" << (faulty ? "With the faults of the file" : "Without faults") << ":</b> "
                << HtmlEscape(TextSummary(j)) << "</p>\n";
           for (const std::string& f : files) {
             const std::string rel = sub + "/" + f;
             if (f.ends_with(".svg")) {
               sec.figures.push_back(rel);
             } else {
               sec.links.push_back(rel);
             }
           }
         }
         sec.html = html.str();
         sec.exit_code = all_ok ? 0 : 1;
         return sec;
       }});
  return true;
}();

}  // namespace
}  // namespace concord::problems
