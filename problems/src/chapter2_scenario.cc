// Chapter 2's part of the scenario skeleton (scenario.h): controller kind
// `ismc_event_triggered`, for `concord simulate` and its section of
// `concord reproduce`.
//
// Gain: with controller.gain = designed (default) the `selected` design of
// the Theorem 2.1 designer (chapter2_design.cc), from --gains FILE or
// designed in process, read and re-checked by the gains reader (the scenario
// runner does that): the certified design at the file's (ε, τ_M) if one
// exists, otherwise the certified one at epsilon_max. The trigger (2.10)
// runs at controller.epsilon when the file gives it, else at the design's
// ε. The run is "certified" when the gains passed the reader, the trigger's ε ≤ the
// certified ε (feasibility is monotone in ε, theorem_2_1_search.h) and the
// simulated delay bound ⌊d⌋ ≤ delay_max_steps ≤ the certified τ_M. With
// controller.gain = thesis the printed K runs with Ψ = I (the thesis prints
// no Ψ): uncertified.
//
// Closed loop per step k: d(k) from model.delay_profile rounded by
// model.delay_rounding (≤ delay_max_steps); w(k) per column of D from
// model.disturbance; every agent Observe()s x_i(k) (event decision), the
// transmitted states are exchanged, every agent Step()s (2.28), the plants
// (2.1) advance (online/ismc_scaled_consensus_controller.h states the
// sliding-surface index convention). A periodic run (transmit every step,
// Figs. 2.5–2.6) uses the same gain when controller.periodic_comparison; it
// advances beside the event-triggered one, step by step.
//
// Outputs: x.csv, z.csv ((2.32)), u.csv, events.csv, summary.json with
// events_per_agent, transmission_ratio = Σ events / (N · steps),
// final_scaled_disagreement = max_ij ‖x_i/α_i − x_j/α_j‖_∞ at the last
// step, the same under "periodic", and the gain record; figures like
// Figs. 2.2–2.6.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/linear_delay_agent.h"
#include "concord/online/ismc_scaled_consensus_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_runner.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {
namespace {

// The gain a run uses: the certified design, or the thesis' printed K.
struct Ch2Gain {
  Eigen::MatrixXd K, Psi, M;  // M empty: (BᵀB)⁻¹Bᵀ of the model (the printed-gain run)
  double design_epsilon = std::numeric_limits<double>::quiet_NaN();
  double design_tau_max = std::numeric_limits<double>::quiet_NaN();
  double gamma = std::numeric_limits<double>::quiet_NaN();
  std::string condition;  // "lmi_2_19", "analysis", "thesis_printed"
  std::string source;     // "design_in_process", the gains file path, "thesis"
  bool designed = false;
};

std::vector<double> Disturbance(const std::vector<std::string>& kinds, long k) {
  std::vector<double> w;
  for (const std::string& s : kinds) {
    const double kk = static_cast<double>(k);
    w.push_back(s == "abs_sin_k" ? std::abs(std::sin(kk)) : s == "abs_cos_k" ? std::abs(std::cos(kk)) : 0.0);
  }
  return w;
}

models::DelayRounding Rounding(const std::string& s) {
  if (s == "floor") return models::DelayRounding::kFloor;
  if (s == "ceil") return models::DelayRounding::kCeil;
  return models::DelayRounding::kNearest;
}

// What one loop recorded.
struct Ch2Run {
  std::vector<double> t;
  std::vector<Eigen::MatrixXd> x, z, u;  // per step: n×N, n×N, m×N
  std::vector<std::vector<double>> event_times;
  std::vector<long> events;
  std::vector<double> disagreement;  // max_ij ‖x_i/α_i − x_j/α_j‖_∞ per step
  bool finite = true;
  std::optional<models::RunFailure> failure;
};

double ScaledDisagreement(const Eigen::MatrixXd& X, const Eigen::VectorXd& alpha) {
  double worst = 0.0;
  for (int i = 0; i < X.cols(); ++i)
    for (int j = 0; j < X.cols(); ++j)
      worst = std::max(worst, (X.col(i) / alpha(i) - X.col(j) / alpha(j)).cwiseAbs().maxCoeff());
  return worst;
}

// One closed loop of N agents (2.1) with their ISMC controllers (2.28):
// event-triggered, or periodic (transmit every step).
class Ch2Loop {
 public:
  Ch2Loop(const Problem& p, const Ch2Gain& gain, double epsilon, bool periodic) : p_(p) {
    const int N = p.num_agents(), n = p.state_dim, m = p.input_dim;
    model_.A = JsonToMatrix(p.model.at("A"));
    model_.A_d = JsonToMatrix(p.model.at("Ad"));
    model_.B = JsonToMatrix(p.model.at("B"));
    model_.D = JsonToMatrix(p.model.at("D"));
    alpha_ = JsonToVector(p.controller.at("scales"));
    max_delay_ = p.model.at("delay_max_steps").get<int>();
    profile_ = p.model.at("delay_profile").get<std::string>();
    rounding_ = Rounding(p.model.at("delay_rounding").get<std::string>());
    dist_ = p.model.at("disturbance").get<std::vector<std::string>>();
    const Eigen::MatrixXd BtB = model_.B.transpose() * model_.B;
    // The design's M (gains file); (BᵀB)⁻¹Bᵀ (design.M = pseudo_inverse) for the printed gain.
    const Eigen::MatrixXd M = gain.M.size() ? gain.M : Eigen::MatrixXd(BtB.ldlt().solve(model_.B.transpose()));
    ctrl_.resize(N);
    for (int i = 0; i < N; ++i) {
      agents_.emplace_back(model_, max_delay_);
      agents_.back().Reset(p.agents[i].x0);
      online::IsmcScaledConsensusOptions o;
      o.model = model_;
      o.M = M;
      o.K = gain.K;
      o.Omega = JsonToMatrix(p.controller.at("Omega"));
      o.Psi = gain.Psi;
      o.epsilon = epsilon;
      o.boundary_layer = p.controller.at("phi").get<double>();
      o.disturbance_bound = p.controller.at("disturbance_bound").get<double>();
      o.scales = alpha_;
      o.agent_index = i;
      o.max_delay_steps = max_delay_;
      o.delay_rounding = rounding_;
      o.periodic = periodic;
      if (ctrl_[i].Setup(o) != Status::kSolved) throw InputError("controller", ctrl_[i].message(), "");
    }
    messages_ = Eigen::MatrixXd::Zero(n, N);
    nb_.resize(N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j)
        if (p.graph.adjacency()(i, j) > 0.0) nb_[i].push_back({j, p.graph.adjacency()(i, j), messages_.col(j).data()});
    r_.event_times.resize(N);
    u_.resize(m);
    msg_.resize(n);
    w_.resize(model_.D.cols());
    X_.resize(n, N);
    U_.resize(m, N);
  }

  bool failed() const { return r_.failure.has_value(); }

  // Step k: record x(k), decide the events, exchange, control (2.28), advance (2.1).
  void Step(long k) {
    if (failed()) return;
    const int N = p_.num_agents();
    Record(k);
    const double d_real = profile_ == "abs_sin_k" ? std::abs(std::sin(static_cast<double>(k))) : 0.0;
    const int d = models::RoundDelay(d_real, rounding_, max_delay_);
    const std::vector<double> wk = Disturbance(dist_, k);
    for (size_t c = 0; c < wk.size(); ++c) w_(c) = wk[c];
    bool ok = true;
    for (int i = 0; i < N; ++i) {
      ok = ok && ctrl_[i].SetDelay(d_real) == Status::kSolved;
      ok = ok && ctrl_[i].Observe(agents_[i].state().data()) == Status::kSolved;
      if (ctrl_[i].transmitted_this_step()) r_.event_times[i].push_back(k * p_.time.step_s);
    }
    for (int i = 0; i < N; ++i) {
      ctrl_[i].WriteMessage(msg_);
      messages_.col(i) = msg_;
    }
    for (int i = 0; i < N; ++i) {
      online::AgentInputs in;
      in.time_s = k * p_.time.step_s;
      in.state = agents_[i].state().data();
      in.neighbours = nb_[i];
      ok = ok && ctrl_[i].Step(in, u_) == Status::kSolved;
      U_.col(i) = u_;
    }
    r_.u.push_back(U_);
    for (int i = 0; i < N; ++i) ok = ok && agents_[i].Step(U_.col(i), w_, d) == Status::kSolved;
    if (!ok) {
      r_.failure = models::RunFailure{models::RunStatus::kControllerFailed, k * p_.time.step_s, -1,
                                      "a controller or plant step failed at k = " + std::to_string(k)};
      r_.finite = false;
    }
  }

  // After the last step: x(steps) and the event counts.
  const Ch2Run& Finish(long steps) {
    if (!failed()) Record(steps);
    for (const auto& c : ctrl_) r_.events.push_back(c.trigger().events());
    return r_;
  }

 private:
  void Record(long k) {
    const int N = p_.num_agents(), n = p_.state_dim;
    for (int i = 0; i < N; ++i) X_.col(i) = agents_[i].state();
    Eigen::MatrixXd Zk(n, N);
    for (int i = 0; i < N; ++i) {
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
      for (int j = 0; j < N; ++j) s += (alpha_(i) / alpha_(j)) * X_.col(j);
      Zk.col(i) = X_.col(i) - s / N;  // (2.32)
    }
    r_.t.push_back(k * p_.time.step_s);
    r_.x.push_back(X_);
    r_.z.push_back(Zk);
    r_.disagreement.push_back(ScaledDisagreement(X_, alpha_));
    r_.finite = r_.finite && X_.allFinite();
  }

  const Problem& p_;
  models::LinearDelayModel model_;
  Eigen::VectorXd alpha_;
  int max_delay_ = 0;
  std::string profile_;
  models::DelayRounding rounding_ = models::DelayRounding::kNearest;
  std::vector<std::string> dist_;
  std::vector<models::LinearDelayAgent> agents_;
  std::vector<online::IsmcScaledConsensusController> ctrl_;
  Eigen::MatrixXd messages_;
  std::vector<std::vector<online::NeighbourMessage>> nb_;
  Ch2Run r_;
  Eigen::VectorXd u_, msg_, w_;
  Eigen::MatrixXd X_, U_;
};

nlohmann::json RunSummary(const Problem& p, const Ch2Run& r) {
  long total = 0;
  for (long e : r.events) total += e;
  const int steps = p.time.steps;
  double max_abs = 0.0;
  for (const auto& X : r.x) max_abs = std::max(max_abs, X.cwiseAbs().maxCoeff());
  return {{"events_per_agent", r.events},
          {"total_events", total},
          {"transmission_ratio", static_cast<double>(total) / (p.num_agents() * static_cast<double>(steps))},
          {"final_scaled_disagreement",
           r.disagreement.empty() ? nlohmann::json(nullptr) : FiniteOrNull(r.disagreement.back())},
          {"initial_scaled_disagreement",
           r.disagreement.empty() ? nlohmann::json(nullptr) : FiniteOrNull(r.disagreement[0])},
          {"max_abs_state", FiniteOrNull(max_abs)},
          {"all_signals_finite", r.finite}};
}

void WriteRun(Recorder& w, const Problem& p, const Ch2Run& r, const std::string& prefix, const std::string& mode) {
  const int N = p.num_agents(), n = p.state_dim, m = p.input_dim;
  const Eigen::VectorXd alpha = JsonToVector(p.controller.at("scales"));
  TimeSeriesTable xt, zt, ut;
  xt.columns = zt.columns = ut.columns = {"t_s"};
  for (int i = 0; i < N; ++i)
    for (int q = 0; q < n; ++q) {
      xt.columns.push_back("x_" + std::to_string(i + 1) + "_" + std::to_string(q + 1));
      zt.columns.push_back("z_" + std::to_string(i + 1) + "_" + std::to_string(q + 1));
    }
  for (int i = 0; i < N; ++i)
    for (int q = 0; q < m; ++q) ut.columns.push_back("u_" + std::to_string(i + 1) + "_" + std::to_string(q + 1));
  for (size_t k = 0; k < r.x.size(); ++k) {
    std::vector<double> xr{r.t[k]}, zr{r.t[k]};
    for (int i = 0; i < N; ++i)
      for (int q = 0; q < n; ++q) {
        xr.push_back(r.x[k](q, i));
        zr.push_back(r.z[k](q, i));
      }
    xt.AddRow(xr);
    zt.AddRow(zr);
  }
  for (size_t k = 0; k < r.u.size(); ++k) {
    std::vector<double> ur{r.t[k]};
    for (int i = 0; i < N; ++i)
      for (int q = 0; q < m; ++q) ur.push_back(r.u[k](q, i));
    ut.AddRow(ur);
  }
  w.Csv(prefix + "x", xt, 1);
  w.Csv(prefix + "z", zt, 1);
  w.Csv(prefix + "u", ut, 1);
  TimeSeriesTable et;
  et.columns = {"t_s", "agent"};
  for (int i = 0; i < N; ++i)
    for (double t : r.event_times[i]) et.AddRow({t, static_cast<double>(i + 1)});
  w.Csv(prefix + "events", et, 1);

  // Fig. 2.2 / 2.5: state errors of scaled consensus x_i/α_i − mean_j x_j/α_j.
  std::vector<PlotSeries> err;
  for (int i = 0; i < N; ++i)
    for (int q = 0; q < n; ++q) {
      PlotSeries s{"agent " + std::to_string(i + 1) + ", x" + std::to_string(q + 1), r.t, {}, false};
      for (const auto& X : r.x) {
        double mean = 0.0;
        for (int j = 0; j < N; ++j) mean += X(q, j) / alpha(j);
        s.y.push_back(X(q, i) / alpha(i) - mean / N);
      }
      err.push_back(std::move(s));
    }
  PlotOptions o;
  o.title = "state errors of scaled consensus x_i/α_i − mean_j x_j/α_j (" + mode + ")";
  o.y_label = "scaled error";
  w.Figure(prefix + (mode == "periodic" ? "fig2_5_state_errors" : "fig2_2_state_errors"), err, o,
           (mode == "periodic" ? "Fig. 2.5" : "Fig. 2.2") + std::string(" analogue: ") + o.title);
  // Fig. 2.3 / 2.6: z_i1 and z_i2 of (2.32).
  for (int q = 0; q < n; ++q) {
    std::vector<PlotSeries> zs;
    for (int i = 0; i < N; ++i) {
      PlotSeries s{"z_" + std::to_string(i + 1) + "," + std::to_string(q + 1), r.t, {}, false};
      for (const auto& Z : r.z) s.y.push_back(Z(q, i));
      zs.push_back(std::move(s));
    }
    PlotOptions oz;
    oz.title = "controlled output z_i" + std::to_string(q + 1) + " of (2.32) (" + mode + ")";
    oz.y_label = "z";
    const std::string name = (mode == "periodic" ? "fig2_6_z" : "fig2_3_z") + std::to_string(q + 1);
    w.Figure(prefix + name, zs, oz, (mode == "periodic" ? "Fig. 2.6" : "Fig. 2.3") + std::string(" analogue"));
  }
  if (mode != "periodic") {
    std::vector<PlotSeries> ev;
    for (int i = 0; i < N; ++i)
      ev.push_back({"agent " + std::to_string(i + 1), r.event_times[i],
                    std::vector<double>(r.event_times[i].size(), i + 1.0), true});
    PlotOptions oe;
    oe.title = "event instants k_l^i of each agent (2.10)";
    oe.y_label = "agent";
    w.Figure(prefix + "fig2_4_events", ev, oe, "Fig. 2.4 analogue: release instants");
  }
  PlotOptions od;
  od.title = "scaled disagreement max_ij ‖x_i/α_i − x_j/α_j‖∞ (" + mode + ")";
  od.y_label = "disagreement";
  od.log_y = true;
  w.Figure(prefix + "scaled_disagreement", {{"disagreement", r.t, r.disagreement, false}}, od, od.title);
}

bool PrintedGain(const Problem& p) { return p.controller.at("gain") == "thesis"; }

class Ch2Scenario final : public SampledScenario {
 public:
  static void CheckEpsilon(double epsilon) {
    if (!(epsilon >= 0.0 && epsilon < 1.0))
      throw InputError("controller.epsilon", "the threshold of (2.10) must satisfy 0 ≤ ε < 1", std::to_string(epsilon));
  }
  // The checks of Configure that need no gains (ScenarioKind::check).
  static void CheckProblem(const Problem& p) {
    if (p.model.at("history_value").get<double>() != 1.0)
      throw InputError("model.history_value", "the Chapter 2 simulator supports only 1 (φ ≡ x_i(0))",
                       std::to_string(p.model.at("history_value").get<double>()));
    if (PrintedGain(p) && (!p.controller.contains("thesis_K") || !p.controller["thesis_K"].is_array()))
      throw InputError("controller.thesis_K", "controller.gain = thesis needs the printed gain thesis_K", "absent");
    if (p.controller.contains("epsilon") && p.controller["epsilon"].is_number())
      CheckEpsilon(p.controller["epsilon"].get<double>());
  }

  void Configure(const ScenarioInputs& in) override {
    p_ = in.problem;
    const Problem& p = *p_;
    CheckProblem(p);
    if (PrintedGain(p)) {
      gain_.K = JsonToMatrix(p.controller["thesis_K"]);
      gain_.Psi = Eigen::MatrixXd::Identity(p.state_dim, p.state_dim);  // the thesis prints no Ψ
      gain_.condition = "thesis_printed";
      gain_.source = "thesis";
      gain_.gamma = p.controller.contains("thesis_gamma") ? p.controller["thesis_gamma"].get<double>() : std::nan("");
      gain_.design_epsilon = p.design.at("epsilon").get<double>();
      gain_.design_tau_max = p.design.at("tau_max").get<double>();
    } else {
      const gains::IsmcGains& g = *in.ismc_gains;
      gain_.K = g.K;
      gain_.Psi = g.Psi;
      gain_.M = g.M;
      gain_.design_epsilon = g.epsilon;
      gain_.design_tau_max = g.tau_max;
      gain_.gamma = g.gamma;
      gain_.condition = gains::ConditionName(g.condition);
      gain_.source = in.gains_source;
      gain_.designed = true;
    }
    const bool eps_given = p.controller.contains("epsilon") && p.controller["epsilon"].is_number();
    epsilon_ = eps_given ? p.controller["epsilon"].get<double>() : gain_.design_epsilon;
    CheckEpsilon(epsilon_);
    triggered_ = std::make_unique<Ch2Loop>(p, gain_, epsilon_, false);
    if (p.controller.at("periodic_comparison").get<bool>())
      periodic_ = std::make_unique<Ch2Loop>(p, gain_, epsilon_, true);
  }

  long steps() const override { return p_->time.steps; }

  std::optional<models::RunFailure> Step(long k) override {
    triggered_->Step(k);
    if (periodic_) periodic_->Step(k);
    if (triggered_->failed() || (periodic_ && periodic_->failed())) {
      // The run stops with the first loop that failed; the other one has
      // completed step k and is recorded at k + 1.
      Finish(k + 1);
      if (et_.failure) return et_.failure;
      models::RunFailure f = *per_.failure;
      f.reason = "periodic comparison: " + f.reason;
      return f;
    }
    return std::nullopt;
  }

  void Finish(long steps_done) override {
    if (finished_) return;
    finished_ = true;
    et_ = triggered_->Finish(steps_done);
    if (periodic_) per_ = periodic_->Finish(steps_done);
  }

  bool SignalsFinite() const override { return et_.finite && (!periodic_ || per_.finite); }

  nlohmann::json Metrics(const RunRecord&) const override {
    const Problem& p = *p_;
    nlohmann::json s = RunSummary(p, et_);
    const int max_delay = p.model.at("delay_max_steps").get<int>();
    const bool certified = gain_.designed && epsilon_ <= gain_.design_epsilon && max_delay <= gain_.design_tau_max;
    s["gain"] = {{"K", MatrixToJson(gain_.K)},
                 {"Psi", MatrixToJson(gain_.Psi)},
                 {"condition", gain_.condition},
                 {"source", gain_.source},
                 {"gamma", FiniteOrNull(gain_.gamma)},
                 {"design_epsilon", FiniteOrNull(gain_.design_epsilon)},
                 {"design_tau_max", FiniteOrNull(gain_.design_tau_max)}};
    s["epsilon"] = epsilon_;
    s["condition"] = gain_.condition;
    s["certified"] = certified;
    s["certified_rule"] =
        "gains re-checked by the reader, trigger epsilon <= certified epsilon, delay_max_steps <= certified tau_max";
    if (gain_.condition == "thesis_printed") s["note"] = "thesis' printed K with Psi = I (the thesis prints no Psi)";
    const Eigen::MatrixXd B = JsonToMatrix(p.model.at("B")), D = JsonToMatrix(p.model.at("D"));
    const double md = (B.transpose() * B).ldlt().solve(B.transpose() * D).norm();
    s["rho"] = p.controller.at("disturbance_bound").get<double>() * md;
    s["steps"] = p.time.steps;
    if (periodic_) {
      s["periodic"] = RunSummary(p, per_);
      s["periodic"]["completed"] = !per_.failure;
      s["periodic"]["failure"] = RunFailureJson(per_.failure);
    }
    return s;
  }

  void Write(Recorder& out, const RunRecord&) const override {
    WriteRun(out, *p_, et_, "", "event-triggered");
    if (periodic_) WriteRun(out, *p_, per_, "periodic_", "periodic");
  }

 private:
  const Problem* p_ = nullptr;
  Ch2Gain gain_;
  double epsilon_ = 0.0;
  std::unique_ptr<Ch2Loop> triggered_, periodic_;
  Ch2Run et_, per_;
  bool finished_ = false;
};

std::string Ch2Text(const nlohmann::json& j) {
  std::ostringstream o;
  o << std::setprecision(4);
  o << j.value("scenario", "") << ": " << j.value("status", "");
  if (j.contains("gain")) {
    o << "; gain " << j["gain"]["K"].dump() << " (" << j["condition"].get<std::string>() << ", "
      << (j["certified"].get<bool>() ? "certified" : "uncertified") << "), epsilon " << j["epsilon"].get<double>();
    o << "; events " << j["events_per_agent"].dump() << ", transmission_ratio " << j["transmission_ratio"].get<double>()
      << ", final_scaled_disagreement " << j["final_scaled_disagreement"].dump();
    if (j.contains("periodic"))
      o << "; periodic: final_scaled_disagreement " << j["periodic"]["final_scaled_disagreement"].dump();
  } else if (j["failure"].is_object()) {
    o << " — " << j["failure"].value("reason", "");
  }
  return o.str();
}

std::string Ch2ReportNotes(const Problem& p, const nlohmann::json&, const nlohmann::json* design) {
  std::ostringstream h;
  h << std::setprecision(5);
  h << "<p>Thesis claim (Section 2.4): K = " << HtmlEscape(p.controller.value("thesis_K", nlohmann::json()).dump())
    << ", gamma = " << HtmlEscape(p.controller.value("thesis_gamma", nlohmann::json()).dump())
    << " from (2.19) at epsilon = " << p.design.at("epsilon").get<double>()
    << ", tau_M = " << p.design.at("tau_max").get<double>() << ".</p>\n";
  if (design != nullptr && design->is_object() && design->contains("lmi_2_19")) {
    const nlohmann::json& d = *design;
    h << "<p>Concord on that data: LMI (2.19) " << HtmlEscape(d["lmi_2_19"]["status"].get<std::string>());
    if (d.contains("analysis_search"))  // objective min_gamma
      h << "; analysis condition with an NLopt gain search "
        << HtmlEscape(d["analysis_search"]["status"].get<std::string>()) << " (gamma "
        << HtmlEscape(d["analysis_search"]["gamma"].dump())
        << "); epsilon_max = " << HtmlEscape(d["epsilon_max"]["epsilon"].dump()) << " ("
        << HtmlEscape(d["epsilon_max"]["condition"].get<std::string>())
        << ", (2.19) alone: " << HtmlEscape(d["epsilon_max"]["lmi_2_19"]["epsilon"].dump())
        << "); tau_max_max at the file's epsilon = " << HtmlEscape(d["tau_max_max"]["tau_max"].dump());
    if (d.contains("max_epsilon"))  // objective max_epsilon
      h << "; the gain certifying the largest epsilon at tau_M: epsilon = "
        << HtmlEscape(BriefValueText(d["max_epsilon"]["epsilon"]))
        << ", gamma = " << HtmlEscape(BriefValueText(d["max_epsilon"]["gamma"]));
    h << ".";
    if (d.contains("thesis"))
      h << " The printed K gives spectral radii of A − λBK "
        << HtmlEscape(d["thesis"]["spectral_radius_A_minus_lambda_BK"].dump())
        << " for λ = " << HtmlEscape(d["thesis"]["lambdas"].dump()) << ".";
    h << "</p>\n";
  }
  if (design != nullptr && design->contains("front") && (*design)["front"]["knee"].is_number_integer()) {
    const nlohmann::json& f = (*design)["front"];
    const nlohmann::json& k = f["along_epsilon"]["points"][f["knee"].get<int>()];
    h << "<p>Trade-off (objective front): the knee of gamma(epsilon) at tau_M = "
      << HtmlEscape(BriefValueText(f["along_epsilon"]["tau_max"]))
      << " is epsilon = " << HtmlEscape(BriefValueText(k["epsilon"]))
      << " with gamma = " << HtmlEscape(BriefValueText(k["gamma"]))
      << " (certificate re-checked: " << HtmlEscape(BriefValueText(k["certificate"]["passed"])) << ", worst margin "
      << HtmlEscape(BriefValueText(k["certificate"]["worst_margin"])) << "); its transmission ratio "
      << HtmlEscape(BriefValueText(k["simulation"]["transmission_ratio"])) << " against 1 for the periodic controller. "
      << HtmlEscape(f["knee_rule"].get<std::string>()) << ".</p>\n";
  }
  return h.str();
}

// The front of the design (objective front): ε_max over τ_M, and γ(ε) and the
// transmission ratio at one τ_M, with the knee marked.
std::vector<std::string> Ch2FrontFigures(const Problem&, const nlohmann::json* design,
                                         const std::filesystem::path& dir) {
  if (design == nullptr || !design->contains("front")) return {};
  const nlohmann::json& f = (*design)["front"];
  const auto points = [](const nlohmann::json& list, const char* x_key, const char* y_key) {
    PlotSeries s{"", {}, {}, false};
    for (const auto& q : list)
      if (q.contains("certificate") && q["certificate"].value("passed", false) && q[y_key].is_number()) {
        s.x.push_back(q[x_key].get<double>());
        s.y.push_back(q[y_key].get<double>());
      }
    return s;
  };
  std::vector<std::string> names;
  PlotSeries over = points(f["over_tau"], "tau_max", "epsilon");
  over.label = "largest certified epsilon";
  PlotSeries over_marks = over;
  over_marks.markers = true;
  over_marks.label = "";
  PlotOptions o1;
  o1.title = "Front: the largest event threshold certified at each delay bound (analysis condition of Theorem 2.1)";
  o1.x_label = "tau_M (steps)";
  o1.y_label = "epsilon_max";
  WriteSvgPlot((dir / "front_epsilon_max_vs_tau.svg").string(), {over, over_marks}, o1);
  names.push_back("front_epsilon_max_vs_tau.svg");

  const nlohmann::json& along = f["along_epsilon"]["points"];
  PlotSeries gamma = points(along, "epsilon", "gamma");
  gamma.label = "smallest certified gamma";
  std::vector<PlotSeries> g{gamma};
  PlotSeries ratio{"transmission ratio (event-triggered)", {}, {}, false};
  for (const auto& q : along)
    if (q.contains("simulation")) {
      ratio.x.push_back(q["epsilon"].get<double>());
      ratio.y.push_back(q["simulation"]["transmission_ratio"].get<double>());
    }
  if (f["knee"].is_number_integer()) {
    const nlohmann::json& k = along[f["knee"].get<int>()];
    g.push_back({"knee", {k["epsilon"].get<double>()}, {k["gamma"].get<double>()}, true});
  }
  PlotOptions o2;
  o2.title = "Front at tau_M = " + BriefValueText(f["along_epsilon"]["tau_max"]) + ": gamma(epsilon)";
  o2.x_label = "epsilon (event threshold of (2.10))";
  o2.y_label = "gamma";
  o2.log_y = true;
  WriteSvgPlot((dir / "front_gamma_vs_epsilon.svg").string(), g, o2);
  names.push_back("front_gamma_vs_epsilon.svg");
  if (!ratio.x.empty()) {
    PlotSeries periodic{"periodic (every step)", {ratio.x.front(), ratio.x.back()}, {1.0, 1.0}, false};
    PlotOptions o3;
    o3.title = "Front at tau_M = " + BriefValueText(f["along_epsilon"]["tau_max"]) +
               ": simulated transmission ratio at each certified epsilon";
    o3.x_label = "epsilon (event threshold of (2.10))";
    o3.y_label = "transmissions / (N steps)";
    WriteSvgPlot((dir / "front_transmission_vs_epsilon.svg").string(), {ratio, periodic}, o3);
    names.push_back("front_transmission_vs_epsilon.svg");
  }
  return names;
}

const bool kRegistered = RegisterScenario([] {
  ScenarioKind k;
  k.controller_kind = "ismc_event_triggered";
  k.report_title = "Theorem 2.1 design and event-triggered ISMC scaled consensus";
  k.gains = OfflineGains::kIsmc;
  k.uses_gains = [](const Problem& p) { return !PrintedGain(p); };
  k.make = [] { return std::make_unique<Ch2Scenario>(); };
  k.check = Ch2Scenario::CheckProblem;
  k.text = Ch2Text;
  k.report_metrics = {"status",
                      "condition",
                      "certified",
                      "epsilon",
                      "transmission_ratio",
                      "final_scaled_disagreement",
                      "total_events",
                      "periodic.final_scaled_disagreement",
                      "gain.gamma"};
  k.report_key_numbers = {
      {"K, the gain the run used", "(2.28)", "simulation.gain.K", false},
      {"Ψ, its certificate's matrix", "(2.19)", "simulation.gain.Psi", false},
      {"γ certified for it", "(2.19)", "simulation.gain.gamma", true},
      {"ε of the run's trigger", "(2.10)", "simulation.epsilon", true},
      {"ε the design certified", "Theorem 2.1", "simulation.gain.design_epsilon", false},
      {"τ_M the design certified", "Theorem 2.1", "simulation.gain.design_tau_max", false},
      {"the run is certified", "", "simulation.certified", false},
      {"LMI (2.19) at the printed ε, τ_M", "", "design.lmi_2_19.status", true},
      {"largest certified ε at the printed τ_M", "Theorem 2.1", "design.epsilon_max.epsilon", false},
      {"transmissions / (N · steps)", "(2.10)", "simulation.transmission_ratio", true},
      {"events per agent", "(2.10)", "simulation.events_per_agent", false},
      {"final scaled disagreement max ‖x_i/α_i − x_j/α_j‖∞", "", "simulation.final_scaled_disagreement", false},
      {"the same, periodic transmission", "", "simulation.periodic.final_scaled_disagreement", false},
      {"the printed K's spectral radii ρ(A − λBK)", "Section 2.4", "design.thesis.spectral_radius_A_minus_lambda_BK",
       false},
      {"for λ =", "", "design.thesis.lambdas", false},
  };
  k.report_notes = Ch2ReportNotes;
  k.report_figures = Ch2FrontFigures;
  return k;
}());

}  // namespace
}  // namespace concord::problems
