// Chapter 3's part of the scenario skeleton (scenario.h): controller kind
// `adaptive_backstepping_event_triggered`, for `concord simulate` and its
// section of `concord reproduce`.
//
// Agents: `manipulator` (3.49) with hysteresis (3.50) — φ_{i,1} = 0,
// φ_{i,2} = sin x_{i,1}, θ_i = −m_i l_i g/(2M_i), b_i = 1/M_i as the
// controller's parametrisation; the plant is models::RoboticManipulator — or
// `strict_feedback_3rd_example` (registered here), the third-order example
// of this runner: ẋ_1 = x_2 + θ_1 sin x_1, ẋ_2 = x_3, ẋ_3 = b u + θ_2 sin x_2
// + d_amplitude·sin t (φ_1 = (sin x_1, 0), φ_2 = 0, φ_3 = (0, sin x_2)).
//
// The closed loop: online::AdaptiveBacksteppingClosedLoop (continuous time,
// Dormand–Prince 5(4) with dense output, trigger instants located between
// steps to `event_time_tolerance_s`; adaptive_backstepping_closed_loop.h), on
// the closed-loop integrator with the options of
// online::NetworkIntegrationOptions, exactly as SimulateAdaptiveBacksteppingNetwork.
// Samples every `time.step_s`; horizon `time.horizon_s`.
//
// Metrics (summary.json): final_output_disagreement = max_ij |y_i − y_j| at
// the horizon, events_per_agent, total_events, periodic_updates (N·(⌊T/Ts⌋+1)
// at `periodic_period_s`), update_ratio, min_inter_event_time_s,
// all_signals_finite, finite (all signals finite and the horizon reached),
// plus the thesis' hysteresis assumption c_i > H_i per agent.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/backlash_hysteresis.h"
#include "concord/models/robotic_manipulator.h"
#include "concord/online/adaptive_backstepping_closed_loop.h"
#include "concord/online/adaptive_backstepping_network.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_controllers.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {
namespace {

using online::backstepping::C;
template <class T>
using Bare = std::remove_cv_t<std::remove_pointer_t<T>>;

constexpr const char* kKind = "adaptive_backstepping_event_triggered";
constexpr const char* kThirdOrder = "strict_feedback_3rd_example";

std::shared_ptr<const online::BacksteppingRegressor> ManipulatorRegressor() {
  return online::MakeBacksteppingRegressor(2, 1, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::sin;
    phi[0] = q == 2 ? S(sin(x[0])) : C<S>(0.0);
  });
}

std::shared_ptr<const online::BacksteppingRegressor> ThirdOrderRegressor() {
  return online::MakeBacksteppingRegressor(3, 2, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::sin;
    phi[0] = q == 1 ? S(sin(x[0])) : C<S>(0.0);
    phi[1] = q == 3 ? S(sin(x[1])) : C<S>(0.0);
  });
}

}  // namespace

online::AdaptiveBacksteppingOptions Ch3ControllerOptions(const Problem& p) {
  const nlohmann::json& c = p.controller;
  online::AdaptiveBacksteppingOptions o;
  o.order = p.state_dim;
  o.k = c["k"].get<std::vector<double>>();
  if (static_cast<int>(o.k.size()) != o.order) {
    throw InputError("controller.k", "must hold one gain per state (n = " + std::to_string(o.order) + ")",
                     c["k"].dump());
  }
  o.rho = c["rho"].get<double>();
  o.gamma_psi = c["gamma"].get<double>();
  o.zeta = c["zeta"].get<double>();
  o.gamma_theta = c["Gamma"].get<double>();
  o.gamma_neighbour =
      c.contains("Gamma_neighbour") ? c["Gamma_neighbour"].get<double>() : o.gamma_theta;  // default: Gamma
  o.trigger.absolute_threshold = c["mu"].get<double>();
  o.trigger.decay_rate_per_s = c["alpha"].get<double>();
  o.trigger.relative_threshold = c["epsilon"].get<double>();
  o.trigger.min_dwell_s = c.at("dwell_time_s").get<double>();
  o.eta_initial = c["eta0"].get<double>();
  o.eta_decay_per_s = c["eta_decay"].get<double>();
  o.include_auxiliary_derivative = c.at("include_dalpha_dz").get<bool>();
  if (!(o.trigger.relative_threshold < 1.0)) {
    throw InputError("controller.epsilon", "must be < 1 (0 < δ_i < 1 in (3.29))", c["epsilon"].dump());
  }
  std::string why;
  if (o.Validate(&why) != Status::kSolved) throw InputError(why);
  return o;
}

std::vector<online::BacksteppingAgentSetup> Ch3AgentSetups(const Problem& p) {
  std::vector<online::BacksteppingAgentSetup> agents;
  const online::AdaptiveBacksteppingOptions base = Ch3ControllerOptions(p);
  for (int i = 0; i < p.num_agents(); ++i) {
    const nlohmann::json& a = p.agents[i].parameters;
    online::BacksteppingAgentSetup ag;
    ag.controller = base;
    ag.x0 = p.agents[i].x0;
    ag.hysteresis.a = a["hysteresis_a"].get<double>();
    ag.hysteresis.c = a["hysteresis_c"].get<double>();
    ag.hysteresis.H = a["hysteresis_H"].get<double>();
    ag.u0 = a.at("hysteresis_u0").get<double>();
    if (ag.hysteresis.Validate() != Status::kSolved) {
      throw InputError("agents[" + std::to_string(i) + "].hysteresis", "needs a >= 0 and c > 0", a.dump());
    }
    if (p.model_kind == "manipulator") {
      models::RoboticManipulatorParameters mp;
      mp.inertia = a["inertia_M"].get<double>();
      mp.mass = a["mass_m"].get<double>();
      mp.length = a["length_l"].get<double>();
      mp.gravity = a.at("gravity").get<double>();
      mp.disturbance_gain = a.contains("disturbance") && a["disturbance"] == "zero" ? 0.0 : 1.0;
      ag.plant = std::make_shared<models::RoboticManipulator>(mp);
      ag.regressor = ManipulatorRegressor();
      ag.controller.b_sign = 1.0;  // b_i = 1/M_i > 0
    } else if (p.model_kind == kThirdOrder) {
      const Eigen::VectorXd theta = JsonToVector(a["theta"]);
      const double b = a["b"].get<double>();
      const double amp = a.at("d_amplitude").get<double>();
      ag.regressor = ThirdOrderRegressor();
      ag.plant = online::MakeStrictFeedbackPlant(
          ag.regressor, theta, b,
          [amp](double t, const Eigen::Ref<const Eigen::VectorXd>&) { return amp * std::sin(t); });
      ag.controller.b_sign = b > 0 ? 1.0 : -1.0;
    } else {
      throw InputError("model.kind", "controller " + std::string(kKind) + " runs manipulator or " + kThirdOrder,
                       p.model_kind);
    }
    agents.push_back(std::move(ag));
  }
  return agents;
}

namespace {

struct Ch3Setup {
  std::vector<online::BacksteppingAgentSetup> agents;
  online::AdaptiveBacksteppingNetworkOptions options;
  std::vector<bool> c_greater_than_H;
};

Ch3Setup Build(const Problem& p) {
  Ch3Setup s;
  s.agents = Ch3AgentSetups(p);
  for (const auto& ag : s.agents) s.c_greater_than_H.push_back(ag.hysteresis.SatisfiesThesisAssumption());
  const nlohmann::json& c = p.controller;
  s.options.horizon_s = p.time.horizon_s;
  s.options.record_period_s = p.time.step_s;
  s.options.periodic_sample_period_s = c.at("periodic_period_s").get<double>();
  s.options.event_time_tolerance_s = c.at("event_time_tolerance_s").get<double>();
  s.options.max_step_s = std::min(0.01, p.time.step_s);
  return s;
}

struct Ch3Run {
  online::AdaptiveBacksteppingNetworkResult r;
  Ch3Setup setup;
};

nlohmann::json Ch3Summary(const Problem& p, const Ch3Run& run) {
  const auto& r = run.r;
  nlohmann::json j;
  j["model"] = p.model_kind;
  j["order_n"] = p.state_dim;
  j["agents"] = p.num_agents();
  j["final_output_disagreement"] = FiniteOrNull(r.final_output_disagreement);
  j["max_output_disagreement_last_second"] = FiniteOrNull(r.max_output_disagreement_last_second);
  double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
  for (const auto& a : run.setup.agents) {
    y_lo = std::min(y_lo, a.x0[0]);
    y_hi = std::max(y_hi, a.x0[0]);
  }
  j["initial_output_disagreement"] = y_hi - y_lo;
  j["events_per_agent"] = r.events_per_agent;
  j["total_events"] = r.total_events;
  j["periodic_period_s"] = run.setup.options.periodic_sample_period_s;
  j["periodic_updates"] = r.periodic_updates;
  j["update_ratio"] = r.periodic_updates > 0 ? static_cast<double>(r.total_events) / r.periodic_updates : 0.0;
  j["min_inter_event_time_s"] = FiniteOrNull(r.min_inter_event_s);
  nlohmann::json per = nlohmann::json::array();
  for (const auto& a : r.agents) per.push_back(FiniteOrNull(a.min_inter_event_s));
  j["min_inter_event_time_per_agent_s"] = per;
  j["event_time_tolerance_s"] = run.setup.options.event_time_tolerance_s;
  j["max_event_bracket_s"] = r.max_event_bracket_s;
  j["unconverged_event_locations"] = r.unconverged_event_locations;
  j["all_signals_finite"] = r.all_finite;
  nlohmann::json cgh = nlohmann::json::array();
  bool all_cgh = true;
  for (bool b : run.setup.c_greater_than_H) {
    cgh.push_back(b);
    all_cgh = all_cgh && b;
  }
  j["hysteresis_c_greater_than_H"] = cgh;
  j["hysteresis_assumption_holds"] = all_cgh;
  j["include_dalpha_dz"] = run.setup.agents.front().controller.include_auxiliary_derivative;
  j["integrator"] = {{"method", "dormand_prince5"},
                     {"relative_tolerance", run.setup.options.relative_tolerance},
                     {"absolute_tolerance", run.setup.options.absolute_tolerance},
                     {"max_step_s", run.setup.options.max_step_s},
                     {"steps", r.steps},
                     {"rhs_evaluations", r.rhs_evaluations}};
  j["controller_failures"] = r.controller_failures;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

std::vector<double> Strided(const std::vector<double>& v, int stride, int offset) {
  std::vector<double> out;
  for (std::size_t k = offset; k < v.size(); k += stride) out.push_back(v[k]);
  return out;
}

void Ch3WriteResults(Recorder& out, const Problem& p, const Ch3Run& run) {
  const auto& r = run.r;
  const int N = p.num_agents(), n = p.state_dim;
  // states.csv, inputs.csv, estimates.csv, events.csv
  {
    std::vector<std::string> h = {"t_s"};
    std::vector<std::vector<double>> c = {r.t};
    for (int i = 0; i < N; ++i) {
      for (int m = 0; m < n; ++m) {
        h.push_back("x_" + std::to_string(i + 1) + "_" + std::to_string(m + 1));
        c.push_back(Strided(r.agents[i].x, n, m));
      }
    }
    out.Csv("states", TimeSeriesTable::FromColumns(h, c), 1);
  }
  {
    std::vector<std::string> h = {"t_s"};
    std::vector<std::vector<double>> c = {r.t};
    for (int i = 0; i < N; ++i) {
      const std::string s = std::to_string(i + 1);
      h.insert(h.end(), {"u_" + s, "w_" + s, "v_" + s});
      c.push_back(r.agents[i].u);
      c.push_back(r.agents[i].w);
      c.push_back(r.agents[i].v);
    }
    out.Csv("inputs", TimeSeriesTable::FromColumns(h, c), 1);
  }
  {
    std::vector<std::string> h = {"t_s"};
    std::vector<std::vector<double>> c = {r.t};
    for (int i = 0; i < N; ++i) {
      const std::string s = std::to_string(i + 1);
      const int pc = run.setup.agents[i].regressor->parameter_count();
      h.push_back("z_" + s);
      c.push_back(r.agents[i].z);
      for (int k = 0; k < pc; ++k) {
        h.push_back("theta_hat_" + s + "_" + std::to_string(k + 1));
        c.push_back(Strided(r.agents[i].theta_hat, pc, k));
      }
      h.insert(h.end(), {"psi_hat_" + s, "D_hat_" + s, "p_hat_" + s});
      c.push_back(r.agents[i].psi_hat);
      c.push_back(r.agents[i].d_hat);
      c.push_back(r.agents[i].p_hat);
    }
    out.Csv("estimates", TimeSeriesTable::FromColumns(h, c), 1);
  }
  {
    TimeSeriesTable events;
    events.columns = {"t_s", "agent"};
    for (int i = 0; i < N; ++i)
      for (double t : r.agents[i].event_times) events.AddRow({t, static_cast<double>(i + 1)});
    out.Csv("events", events, 1);
  }
  auto plot = [&](const std::string& name, const std::vector<PlotSeries>& series, const std::string& title,
                  const std::string& ylabel) {
    PlotOptions o;
    o.title = title;
    o.y_label = ylabel;
    out.Figure(name.substr(0, name.size() - 4), series, o, title);
  };
  auto per_agent = [&](auto get, const std::string& sym) {
    std::vector<PlotSeries> s;
    for (int i = 0; i < N; ++i) s.push_back({sym + " agent " + std::to_string(i + 1), r.t, get(i), false});
    return s;
  };
  std::vector<PlotSeries> states;
  for (int m = 0; m < n; ++m) {
    for (auto& ps :
         per_agent([&](int i) { return Strided(r.agents[i].x, n, m); }, "x_{i," + std::to_string(m + 1) + "}")) {
      states.push_back(std::move(ps));
    }
  }
  plot("fig3_4_states.svg", states, "Fig. 3.4: states x_i", "x");
  std::vector<PlotSeries> est;
  for (int i = 0; i < N; ++i) {
    const int pc = run.setup.agents[i].regressor->parameter_count();
    for (int k = 0; k < pc; ++k) {
      est.push_back({"θ̂ agent " + std::to_string(i + 1) + (pc > 1 ? "," + std::to_string(k + 1) : ""), r.t,
                     Strided(r.agents[i].theta_hat, pc, k), false});
    }
  }
  for (auto& ps : per_agent([&](int i) { return r.agents[i].psi_hat; }, "ψ̂")) est.push_back(std::move(ps));
  plot("fig3_5_theta_psi.svg", est, "Fig. 3.5: estimates θ̂_i and ψ̂_i", "estimate");
  std::vector<PlotSeries> dp = per_agent([&](int i) { return r.agents[i].d_hat; }, "D̂");
  for (auto& ps : per_agent([&](int i) { return r.agents[i].p_hat; }, "p̂")) dp.push_back(std::move(ps));
  plot("fig3_6_D_p.svg", dp, "Fig. 3.6: estimates D̂_i and p̂_i", "estimate");
  std::vector<PlotSeries> u = per_agent([&](int i) { return r.agents[i].u; }, "u");
  for (auto& ps : per_agent([&](int i) { return r.agents[i].w; }, "w")) u.push_back(std::move(ps));
  plot("fig3_7_inputs.svg", u, "Fig. 3.7: actuator outputs u_i and held commands w_i", "input");
  std::vector<PlotSeries> ev;
  for (int i = 0; i < N; ++i) {
    PlotSeries ps{"events agent " + std::to_string(i + 1), r.agents[i].event_times,
                  std::vector<double>(r.agents[i].event_times.size(), i + 1.0), true};
    ev.push_back(std::move(ps));
  }
  plot("fig3_8_events.svg", ev, "Fig. 3.8: triggering instants of each agent", "agent");
  // Output spread on a log scale.
  std::vector<double> spread;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < N; ++i) {
      lo = std::min(lo, r.agents[i].x[k * n]);
      hi = std::max(hi, r.agents[i].x[k * n]);
    }
    spread.push_back(hi - lo);
  }
  PlotOptions lo;
  lo.title = "output disagreement max_ij |y_i − y_j|";
  lo.y_label = "rad";
  lo.log_y = true;
  out.Figure("output_disagreement", {{"max_ij |y_i − y_j|", r.t, spread, false}}, lo, lo.title);
}

std::string Ch3Text(const nlohmann::json& j) {
  std::ostringstream o;
  o << j["scenario"].get<std::string>() << ": " << j["status"].get<std::string>()
    << " at t = " << BriefValueText(j["t_reached_s"]) << " s of " << BriefValueText(j["horizon_s"])
    << " s; final_output_disagreement " << BriefValueText(j["final_output_disagreement"]) << " (from "
    << BriefValueText(j["initial_output_disagreement"]) << "); events " << j["events_per_agent"].dump() << " = "
    << BriefValueText(j["total_events"]) << " vs " << BriefValueText(j["periodic_updates"]) << " periodic updates at "
    << BriefValueText(j["periodic_period_s"]) << " s; min_inter_event_time "
    << BriefValueText(j["min_inter_event_time_s"])
    << " s; all signals finite: " << BriefValueText(j["all_signals_finite"])
    << "; hysteresis c_i > H_i holds: " << BriefValueText(j["hysteresis_assumption_holds"]);
  return o.str();
}

class Ch3Scenario final : public ContinuousScenario {
 public:
  void Configure(const ScenarioInputs& in) override {
    p_ = in.problem;
    run_.setup = Build(*p_);
    net_ = std::make_unique<online::AdaptiveBacksteppingClosedLoop>(p_->graph, run_.setup.agents);
  }
  Eigen::VectorXd InitialState() override { return net_->Start(); }
  models::ClosedLoopIntegrationOptions IntegrationOptions() const override {
    return online::NetworkIntegrationOptions(run_.setup.options, net_->N());
  }
  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) override {
    net_->Rhs(t, x, dx);
  }
  bool HasEvents() const override { return true; }
  double EventFunction(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override {
    return net_->EventFunction(t, x);
  }
  long ApplyEvents(double t, Eigen::Ref<Eigen::VectorXd> x) override { return net_->ApplyEvents(t, x); }
  std::optional<models::RunFailure> Sample(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override {
    return net_->Sample(t, x);
  }
  void AfterIntegration(const models::ClosedLoopIntegrationResult& r) override {
    run_.r = online::CollectNetworkResult(*net_, r, run_.setup.agents, run_.setup.options);
  }
  bool SignalsFinite() const override { return run_.r.all_finite; }
  nlohmann::json Metrics(const RunRecord&) const override { return Ch3Summary(*p_, run_); }
  void Write(Recorder& out, const RunRecord&) const override { Ch3WriteResults(out, *p_, run_); }

 private:
  const Problem* p_ = nullptr;
  Ch3Run run_;
  std::unique_ptr<online::AdaptiveBacksteppingClosedLoop> net_;
};

const bool kRegistered = RegisterScenario([] {
  ScenarioKind k;
  k.controller_kind = kKind;
  k.report_title = "event-triggered adaptive backstepping leaderless consensus";
  k.make = [] { return std::make_unique<Ch3Scenario>(); };
  k.text = Ch3Text;
  k.report_metrics = {"status",
                      "final_output_disagreement",
                      "initial_output_disagreement",
                      "total_events",
                      "periodic_updates",
                      "update_ratio",
                      "min_inter_event_time_s",
                      "all_signals_finite",
                      "hysteresis_assumption_holds"};
  k.report_key_numbers = {
      {"final output disagreement", "", "simulation.final_output_disagreement", true},
      {"initial output disagreement", "", "simulation.initial_output_disagreement", false},
      {"events per agent", "(3.29)", "simulation.events_per_agent", false},
      {"events / periodic updates", "(3.29)", "simulation.update_ratio", true},
      {"shortest inter-event time, s", "Section 3.4", "simulation.min_inter_event_time_s", true},
      {"c_i > H_i per agent", "(3.2)", "simulation.hysteresis_c_greater_than_H", false},
  };
  return k;
}());

}  // namespace
}  // namespace concord::problems
