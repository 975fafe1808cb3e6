// Chapter 4's part of the scenario skeleton (scenario.h): controller kind
// `rbfnn_fault_tolerant` on reactors (4.44), for `concord simulate` and its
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
// steps down to 1e-10 s, by the closed-loop integrator), never with a crash
// or a silent NaN.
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
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/actuator_fault.h"
#include "concord/models/adaptive_integrator.h"
#include "concord/models/nonlinear_reactor.h"
#include "concord/online/rbfnn_fault_tolerant_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_controllers.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- setup from the validated problem ---------------------------------------

}  // namespace

online::RbfnnFaultTolerantControllerOptions Ch4ControllerOptions(const Problem& p) {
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
  const std::string layout = r.at("layout").get<std::string>();
  o.rbf.layout = layout == "grid" ? online::RbfCentreLayout::kGrid : online::RbfCentreLayout::kDiagonal;
  // Not given by the thesis (stated in the header of
  // rbfnn_fault_tolerant_controller.h): θ̂(0) = 0, ϑ̂(0) = 1, the coupling
  // term of (4.26) that cancels the cross term of (4.15).
  o.theta_hat0 = c.at("theta_hat0").get<double>();
  o.vartheta_hat0 = c.at("vartheta_hat0").get<double>();
  if (c.at("last_step_coupling") == "as_printed") {
    o.last_step_coupling = online::LastStepCoupling::kAsPrinted;
  }
  return o;
}

namespace {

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
  fault.rho = models::TimeFunction::Sine(f.at("rho_amplitude").get<double>(), f.at("rho_frequency_rad_s").get<double>(),
                                         f.at("rho_offset").get<double>());
  const double h_amp = f.at("h_amplitude").get<double>(), h_slope = f.at("h_slope").get<double>();
  if (h_amp != 0.0 && h_slope != 0.0) {
    throw InputError("agents[" + std::to_string(agent) + "].fault",
                     "h_amplitude and h_slope cannot both be non-zero (h(t) is a sinusoid or a ramp)", "");
  }
  fault.bias = h_slope != 0.0 ? models::TimeFunction::Linear(h_slope, f.at("h_offset").get<double>())
                              : models::TimeFunction::Sine(h_amp, f.at("h_frequency_rad_s").get<double>(),
                                                           f.at("h_offset").get<double>());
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
  double ka = 0.0, kb = 0.0;
  std::vector<std::optional<models::ActuatorFault>> faults;
  std::vector<bool> faults_enabled;
  nlohmann::json failure_state;  // the last finite state when the run ended early
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const Problem& p) : p_(p), n_(p.num_agents()) {
    std::string why;
    const online::RbfnnFaultTolerantControllerOptions o = Ch4ControllerOptions(p);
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

// ---- metrics, files, figures ---------------------------------------------------

bool SamplesFinite(const Series& s, int n) {
  for (std::size_t k = 0; k < s.t.size(); ++k)
    for (int i = 0; i < n; ++i)
      for (auto* v : {&s.x1, &s.x2, &s.theta, &s.vartheta, &s.omega, &s.uf, &s.z1, &s.z2})
        if (!std::isfinite((*v)[k][i])) return false;
  return true;
}

models::RunFailure ToRunFailure(const Failure& f) {
  models::RunStatus s = models::RunStatus::kIntegrationFailed;
  if (f.word == "constraint_violated") s = models::RunStatus::kConstraintViolated;
  if (f.word == "non_finite") s = models::RunStatus::kNonFinite;
  return {s, f.t, f.agent, f.reason};
}

nlohmann::json Ch4Summary(const Problem& p, const Ch4Run& run) {
  const Series& s = run.s;
  const int n = p.num_agents();
  double min_margin = std::numeric_limits<double>::infinity(), min_margin_t = kNaN;
  int min_margin_agent = -1;
  double max_u = 0.0, max_uf = 0.0, max_phi = 0.0, sq = 0.0;
  long count = 0;
  bool finite = run.completed && SamplesFinite(s, n);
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
  j["min_constraint_margin"] = FiniteOrNull(min_margin);
  j["min_constraint_margin_agent"] = min_margin_agent + 1;
  j["min_constraint_margin_time_s"] = FiniteOrNull(min_margin_t);
  j["tracking_rms_last_20pct"] = count > 0 ? FiniteOrNull(std::sqrt(sq / count)) : nlohmann::json(nullptr);
  j["max_abs_input"] = FiniteOrNull(max_u);
  j["max_abs_actuator_output"] = FiniteOrNull(max_uf);
  j["max_phi_squared_norm"] = FiniteOrNull(max_phi);
  if (run.failure.happened) {
    j["failure"] = {{"status", run.failure.word},
                    {"time_s", FiniteOrNull(run.failure.t)},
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
        agent_count > 0 ? FiniteOrNull(std::sqrt(agent_rms[i] / agent_count)) : nlohmann::json(nullptr);
    a["max_abs_z1_last_20pct"] = agent_count > 0 ? FiniteOrNull(agent_max_z1[i]) : nlohmann::json(nullptr);
    if (!s.t.empty()) {
      a["final_theta_hat"] = FiniteOrNull(s.theta.back()[i]);
      a["final_vartheta_hat"] = FiniteOrNull(s.vartheta.back()[i]);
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
  return j;
}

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

void WriteFigures(Recorder& w, const Series& s, double ka, double kb) {
  auto plot = [&](const std::string& name, const std::vector<PlotSeries>& series, const std::string& title,
                  const std::string& ylabel) {
    PlotOptions o;
    o.title = title;
    o.y_label = ylabel;
    w.Figure(name, series, o, title);
  };
  std::vector<PlotSeries> outputs = AgentSeries(s, s.x1, "x_{i,1}");
  outputs.push_back({"y_r", s.t, s.yr, false});
  outputs.push_back({"−k_a", s.t, std::vector<double>(s.t.size(), -ka), false});
  outputs.push_back({"k_b", s.t, std::vector<double>(s.t.size(), kb), false});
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

std::string Ch4Text(const nlohmann::json& j) {
  std::ostringstream o;
  o << j["scenario"].get<std::string>() << ": " << j["status"].get<std::string>()
    << " at t = " << BriefValueText(j["t_reached_s"]) << " s of " << BriefValueText(j["horizon_s"])
    << " s; min_constraint_margin " << BriefValueText(j["min_constraint_margin"]) << ", tracking_rms_last_20pct "
    << BriefValueText(j["tracking_rms_last_20pct"]) << ", max_abs_input " << BriefValueText(j["max_abs_input"])
    << ", finite " << BriefValueText(j["finite"]);
  if (!j["failure"].is_null()) {
    o << "\n  " << j["failure"]["status"].get<std::string>() << " at t = " << BriefValueText(j["failure"]["time_s"])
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

class Ch4Scenario final : public ContinuousScenario {
 public:
  void Configure(const ScenarioInputs& in) override {
    p_ = in.problem;
    const Problem& p = *p_;
    if (!p.leader || p.leader->signal.size() != 1) throw InputError("leader", "expects a scalar leader y_r(t)", "");
    loop_ = std::make_unique<ClosedLoop>(p);
    run_.ka = p.controller["k_a"].get<double>();
    run_.kb = p.controller["k_b"].get<double>();
    run_.faults = loop_->faults();
    run_.faults_enabled = loop_->faults_enabled();
    run_.horizon = p.time.horizon_s;
  }

  Eigen::VectorXd InitialState() override { return loop_->InitialState(); }

  models::ClosedLoopIntegrationOptions IntegrationOptions() const override {
    const double dt = p_->time.step_s;
    models::ClosedLoopIntegrationOptions o;
    o.integrator.absolute_tolerance = 1e-8;
    o.integrator.relative_tolerance = 1e-8;
    o.integrator.initial_step_s = std::fmin(1e-4, dt);
    o.integrator.max_step_s = dt;
    o.horizon_s = p_->time.horizon_s;
    o.sample_period_s = dt;
    o.samples = p_->time.steps;
    o.locate_failures = true;  // down to 1e-10 s, at most 40 retries per sample interval
    o.min_locate_step_s = 1e-10;
    o.max_locate_restarts = 40;
    return o;
  }

  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) override {
    loop_->Rhs(t, x, dx);
  }
  void BeforeStep() override { loop_->ClearRhsFailure(); }

  std::optional<models::RunFailure> Sample(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override {
    Failure f;
    if (Record(t, x, &f)) return std::nullopt;
    run_.failure = f;
    return ToRunFailure(f);
  }

  models::RunFailure ClassifyStop(double t, const Eigen::VectorXd& x,
                                  const models::AdaptiveIntegrator& integrator) override {
    run_.failure = Classify(*loop_, t, x, loop_->rhs_failure(), integrator, &run_.failure_state);
    return ToRunFailure(run_.failure);
  }

  void AfterIntegration(const models::ClosedLoopIntegrationResult& r) override {
    // The last finite state, so that the figures show the approach.
    if (r.completed || !run_.failure.happened || !std::isfinite(run_.failure.t)) return;
    if (!run_.s.t.empty() && !(run_.failure.t > run_.s.t.back())) return;
    Failure ignored;
    if (loop_->Controls(r.final_time, r.final_state.data(), &ignored)) {
      const Failure keep = run_.failure;
      (void)Record(r.final_time, r.final_state, &ignored);
      run_.failure = keep;
    }
  }

  bool SignalsFinite() const override { return SamplesFinite(run_.s, p_->num_agents()); }

  nlohmann::json Metrics(const RunRecord& rr) const override {
    Ch4Run run = run_;
    run.completed = rr.completed;
    run.status = rr.failure ? models::RunStatusWord(rr.failure->status) : "completed";
    run.t_reached = rr.t_reached_s;
    run.steps = rr.integration.steps;
    run.rhs_evaluations = rr.integration.rhs_evaluations;
    return Ch4Summary(*p_, run);
  }

  void Write(Recorder& w, const RunRecord&) const override {
    const Series& s = run_.s;
    const int every = p_->output.at("csv_every").get<int>();
    w.Csv("states", Table(s, true, {{"x1", &s.x1}, {"x2", &s.x2}}), every);
    w.Csv("inputs", Table(s, false, {{"omega", &s.omega}, {"uF", &s.uf}}), every);
    w.Csv("estimates", Table(s, false, {{"theta_hat", &s.theta}, {"vartheta_hat", &s.vartheta}}), every);
    w.Csv("errors", Table(s, false, {{"z1", &s.z1}, {"z2", &s.z2}, {"phi1_sq", &s.phi1}, {"phi2_sq", &s.phi2}}), every);
    if (w.figures()) WriteFigures(w, s, run_.ka, run_.kb);
  }

 private:
  // One sample; false (with the failure) when the controls cannot be evaluated.
  bool Record(double t, const Eigen::Ref<const Eigen::VectorXd>& state, Failure* f) {
    const int n = p_->num_agents();
    ClosedLoop& loop = *loop_;
    if (!loop.Controls(t, state.data(), f)) return false;
    Series& r = run_.s;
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
  }

  const Problem* p_ = nullptr;
  std::unique_ptr<ClosedLoop> loop_;
  Ch4Run run_;
};

const bool kRegistered = RegisterScenario([] {
  ScenarioKind k;
  k.controller_kind = "rbfnn_fault_tolerant";
  k.report_title = "fault-tolerant constrained consensus, faults on and off";
  k.make = [] { return std::make_unique<Ch4Scenario>(); };
  k.text = Ch4Text;
  // A definite finding: the run reached the horizon, or it ended where an
  // output reached its bound (located in time). Anything else is not.
  k.report_finding = [](const nlohmann::json& s) {
    return s.at("completed").get<bool>() || s.at("status") == "constraint_violated";
  };
  k.report_metrics = {"status",        "t_reached_s", "min_constraint_margin", "tracking_rms_last_20pct",
                      "max_abs_input", "finite",      "failure.time_s",        "failure.reason"};
  k.report_key_numbers = {
      {"how the run ended", "", "simulation.status", true},
      {"smallest constraint margin", "(4.2)", "simulation.min_constraint_margin", true},
      {"tracking RMS, last 20 %", "", "simulation.tracking_rms_last_20pct", true},
      {"largest |u|", "", "simulation.max_abs_input", false},
      {"largest actuator output", "", "simulation.max_abs_actuator_output", false},
      {"time reached, s", "", "simulation.t_reached_s", false},
  };
  k.nominal_name = "with_faults";
  k.nominal_caption = "With the faults of the file";
  k.variants = [](const Problem&) {
    return std::vector<ScenarioVariant>{{"without_faults", "Without faults", WithoutFaults}};
  };
  return k;
}());

}  // namespace
}  // namespace concord::problems
