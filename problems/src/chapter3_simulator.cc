// Scenario runner of Chapter 3 (issue 7): `concord simulate PROBLEM --out DIR`
// for controller kind `adaptive_backstepping_event_triggered`, and its section
// of `concord reproduce`.
//
// Agents: `manipulator` (3.49) with hysteresis (3.50) — φ_{i,1} = 0,
// φ_{i,2} = sin x_{i,1}, θ_i = −m_i l_i g/(2M_i), b_i = 1/M_i as the
// controller's parametrisation; the plant is models::RoboticManipulator — or
// `strict_feedback_3rd_example` (registered here), the third-order example
// of this runner: ẋ_1 = x_2 + θ_1 sin x_1, ẋ_2 = x_3, ẋ_3 = b u + θ_2 sin x_2
// + d_amplitude·sin t (φ_1 = (sin x_1, 0), φ_2 = 0, φ_3 = (0, sin x_2)).
//
// The closed loop: online::SimulateAdaptiveBacksteppingNetwork (continuous
// time, Dormand–Prince 5(4) with dense output, trigger instants located
// between steps to `event_time_tolerance_s`; see adaptive_backstepping_network.h).
// Samples every `time.step_s`; horizon `time.horizon_s`.
//
// Metrics (summary.json): final_output_disagreement = max_ij |y_i − y_j| at
// the horizon, events_per_agent, total_events, periodic_updates (N·(⌊T/Ts⌋+1)
// at `periodic_period_s`), update_ratio, min_inter_event_time_s,
// all_signals_finite, finite (all signals finite and the horizon reached),
// plus the thesis' hysteresis assumption c_i > H_i per agent.

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/backlash_hysteresis.h"
#include "concord/models/robotic_manipulator.h"
#include "concord/online/adaptive_backstepping_network.h"
#include "concord/problems/input_error.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/scenario_registry.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {
namespace {

using online::backstepping::C;
template <class T>
using Bare = std::remove_cv_t<std::remove_pointer_t<T>>;

constexpr const char* kKind = "adaptive_backstepping_event_triggered";
constexpr const char* kThirdOrder = "strict_feedback_3rd_example";

double Num(const nlohmann::json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

nlohmann::json JsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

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

online::AdaptiveBacksteppingOptions ControllerOptions(const Problem& p) {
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
  o.gamma_neighbour = Num(c, "Gamma_neighbour", o.gamma_theta);
  o.trigger.absolute_threshold = c["mu"].get<double>();
  o.trigger.decay_rate_per_s = c["alpha"].get<double>();
  o.trigger.relative_threshold = c["epsilon"].get<double>();
  o.trigger.min_dwell_s = Num(c, "dwell_time_s", 0.0);
  o.eta_initial = c["eta0"].get<double>();
  o.eta_decay_per_s = c["eta_decay"].get<double>();
  o.include_auxiliary_derivative = c.contains("include_dalpha_dz") ? c["include_dalpha_dz"].get<bool>() : true;
  if (!(o.trigger.relative_threshold < 1.0)) {
    throw InputError("controller.epsilon", "must be < 1 (0 < δ_i < 1 in (3.29))", c["epsilon"].dump());
  }
  std::string why;
  if (o.Validate(&why) != Status::kSolved) throw InputError(why);
  return o;
}

struct Ch3Setup {
  std::vector<online::BacksteppingAgentSetup> agents;
  online::AdaptiveBacksteppingNetworkOptions options;
  std::vector<bool> c_greater_than_H;
};

Ch3Setup Build(const Problem& p) {
  Ch3Setup s;
  const online::AdaptiveBacksteppingOptions base = ControllerOptions(p);
  for (int i = 0; i < p.num_agents(); ++i) {
    const nlohmann::json& a = p.agents[i].parameters;
    online::BacksteppingAgentSetup ag;
    ag.controller = base;
    ag.x0 = p.agents[i].x0;
    ag.hysteresis.a = a["hysteresis_a"].get<double>();
    ag.hysteresis.c = a["hysteresis_c"].get<double>();
    ag.hysteresis.H = a["hysteresis_H"].get<double>();
    ag.u0 = Num(a, "hysteresis_u0", 0.0);
    if (ag.hysteresis.Validate() != Status::kSolved) {
      throw InputError("agents[" + std::to_string(i) + "].hysteresis", "needs a >= 0 and c > 0", a.dump());
    }
    s.c_greater_than_H.push_back(ag.hysteresis.SatisfiesThesisAssumption());
    if (p.model_kind == "manipulator") {
      models::RoboticManipulatorParameters mp;
      mp.inertia = a["inertia_M"].get<double>();
      mp.mass = a["mass_m"].get<double>();
      mp.length = a["length_l"].get<double>();
      mp.gravity = Num(a, "gravity", 9.8);
      mp.disturbance_gain = a.contains("disturbance") && a["disturbance"] == "zero" ? 0.0 : 1.0;
      ag.plant = std::make_shared<models::RoboticManipulator>(mp);
      ag.regressor = ManipulatorRegressor();
      ag.controller.b_sign = 1.0;  // b_i = 1/M_i > 0
    } else if (p.model_kind == kThirdOrder) {
      const Eigen::VectorXd theta = JsonToVector(a["theta"]);
      const double b = a["b"].get<double>();
      const double amp = Num(a, "d_amplitude", 0.0);
      ag.regressor = ThirdOrderRegressor();
      ag.plant = online::MakeStrictFeedbackPlant(
          ag.regressor, theta, b,
          [amp](double t, const Eigen::Ref<const Eigen::VectorXd>&) { return amp * std::sin(t); });
      ag.controller.b_sign = b > 0 ? 1.0 : -1.0;
    } else {
      throw InputError("model.kind", "controller " + std::string(kKind) + " runs manipulator or " + kThirdOrder,
                       p.model_kind);
    }
    s.agents.push_back(std::move(ag));
  }
  const nlohmann::json& c = p.controller;
  s.options.horizon_s = p.time.horizon_s;
  s.options.record_period_s = p.time.step_s;
  s.options.periodic_sample_period_s = Num(c, "periodic_period_s", 1e-3);
  s.options.event_time_tolerance_s = Num(c, "event_time_tolerance_s", 1e-9);
  s.options.max_step_s = std::min(0.01, p.time.step_s);
  return s;
}

struct Ch3Run {
  online::AdaptiveBacksteppingNetworkResult r;
  Ch3Setup setup;
};

nlohmann::json Summary(const Problem& p, const Ch3Run& run) {
  const auto& r = run.r;
  nlohmann::json j;
  j["scenario"] = p.name;
  j["controller"] = kKind;
  j["model"] = p.model_kind;
  j["order_n"] = p.state_dim;
  j["agents"] = p.num_agents();
  j["status"] = r.status == Status::kSolved ? "completed" : std::string(StatusName(r.status));
  j["completed"] = r.status == Status::kSolved;
  j["horizon_s"] = p.time.horizon_s;
  j["t_reached_s"] = r.t_reached;
  j["final_output_disagreement"] = JsonNumber(r.final_output_disagreement);
  j["max_output_disagreement_last_second"] = JsonNumber(r.max_output_disagreement_last_second);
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
  j["min_inter_event_time_s"] = JsonNumber(r.min_inter_event_s);
  nlohmann::json per = nlohmann::json::array();
  for (const auto& a : r.agents) per.push_back(JsonNumber(a.min_inter_event_s));
  j["min_inter_event_time_per_agent_s"] = per;
  j["event_time_tolerance_s"] = run.setup.options.event_time_tolerance_s;
  j["max_event_bracket_s"] = r.max_event_bracket_s;
  j["unconverged_event_locations"] = r.unconverged_event_locations;
  j["all_signals_finite"] = r.all_finite;
  // The same key as the other chapters' runners: the horizon was reached and
  // every signal stayed finite.
  j["finite"] = r.all_finite && r.status == Status::kSolved;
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
  j["wall_time_s"] = r.wall_time_s;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

void WriteTable(const std::filesystem::path& path, const std::vector<std::string>& header,
                const std::vector<std::vector<double>>& cols) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << std::setprecision(12);
  for (std::size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  const std::size_t rows = cols.empty() ? 0 : cols.front().size();
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c][k];
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::vector<double> Strided(const std::vector<double>& v, int stride, int offset) {
  std::vector<double> out;
  for (std::size_t k = offset; k < v.size(); k += stride) out.push_back(v[k]);
  return out;
}

std::vector<std::string> WriteResults(const std::filesystem::path& dir, const Problem& p, const Ch3Run& run,
                                      const std::string& tag) {
  const auto& r = run.r;
  const int N = p.num_agents(), n = p.state_dim;
  std::vector<std::string> files;
  // states.csv, inputs.csv, estimates.csv, events.csv
  {
    std::vector<std::string> h = {"t"};
    std::vector<std::vector<double>> c = {r.t};
    for (int i = 0; i < N; ++i) {
      for (int m = 0; m < n; ++m) {
        h.push_back("x_" + std::to_string(i + 1) + "_" + std::to_string(m + 1));
        c.push_back(Strided(r.agents[i].x, n, m));
      }
    }
    WriteTable(dir / "states.csv", h, c);
    files.push_back("states.csv");
  }
  {
    std::vector<std::string> h = {"t"};
    std::vector<std::vector<double>> c = {r.t};
    for (int i = 0; i < N; ++i) {
      const std::string s = std::to_string(i + 1);
      h.insert(h.end(), {"u_" + s, "w_" + s, "v_" + s});
      c.push_back(r.agents[i].u);
      c.push_back(r.agents[i].w);
      c.push_back(r.agents[i].v);
    }
    WriteTable(dir / "inputs.csv", h, c);
    files.push_back("inputs.csv");
  }
  {
    std::vector<std::string> h = {"t"};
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
    WriteTable(dir / "estimates.csv", h, c);
    files.push_back("estimates.csv");
  }
  {
    std::ofstream out(dir / "events.csv");
    out << std::setprecision(15) << "agent,t\n";
    for (int i = 0; i < N; ++i) {
      for (double t : r.agents[i].event_times) out << i + 1 << "," << t << "\n";
    }
    if (!out) throw std::runtime_error("cannot write " + (dir / "events.csv").string());
    files.push_back("events.csv");
  }
  auto plot = [&](const std::string& name, const std::vector<PlotSeries>& series, const std::string& title,
                  const std::string& ylabel) {
    PlotOptions o;
    o.title = title + tag;
    o.y_label = ylabel;
    WriteSvgPlot((dir / name).string(), series, o);
    files.push_back(name);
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
  lo.title = "output disagreement max_ij |y_i − y_j|" + tag;
  lo.y_label = "rad";
  lo.log_y = true;
  WriteSvgPlot((dir / "output_disagreement.svg").string(), {{"max_ij |y_i − y_j|", r.t, spread, false}}, lo);
  files.push_back("output_disagreement.svg");
  return files;
}

nlohmann::json RunAndWrite(const Problem& p, const std::filesystem::path& dir, const std::string& tag,
                           ProgressReporter* progress, std::vector<std::string>* files) {
  Ch3Run run;
  run.setup = Build(p);
  if (progress != nullptr) progress->Begin("simulate " + p.name);
  run.r = online::SimulateAdaptiveBacksteppingNetwork(p.graph, run.setup.agents, run.setup.options);
  if (progress != nullptr) progress->End();
  std::filesystem::create_directories(dir);
  std::vector<std::string> written = WriteResults(dir, p, run, tag);
  nlohmann::json summary = Summary(p, run);
  summary["files"] = written;
  summary["files"].push_back("summary.json");
  std::ofstream out(dir / "summary.json");
  out << summary.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
  if (files != nullptr) {
    for (const auto& f : summary["files"]) files->push_back(f.get<std::string>());
  }
  return summary;
}

std::string Fmt(const nlohmann::json& v) { return BriefValueText(v); }

std::string TextSummary(const nlohmann::json& j) {
  std::ostringstream o;
  o << j["scenario"].get<std::string>() << ": " << j["status"].get<std::string>() << " at t = " << Fmt(j["t_reached_s"])
    << " s of " << Fmt(j["horizon_s"]) << " s; final_output_disagreement " << Fmt(j["final_output_disagreement"])
    << " (from " << Fmt(j["initial_output_disagreement"]) << "); events " << j["events_per_agent"].dump() << " = "
    << Fmt(j["total_events"]) << " vs " << Fmt(j["periodic_updates"]) << " periodic updates at "
    << Fmt(j["periodic_period_s"]) << " s; min_inter_event_time " << Fmt(j["min_inter_event_time_s"])
    << " s; all signals finite: " << Fmt(j["all_signals_finite"])
    << "; hysteresis c_i > H_i holds: " << Fmt(j["hysteresis_assumption_holds"]);
  return o.str();
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '<') {
      out += "&lt;";
    } else if (ch == '>') {
      out += "&gt;";
    } else if (ch == '&') {
      out += "&amp;";
    } else {
      out += ch;
    }
  }
  return out;
}

const bool kRegistered = [] {
  ModelKind m;
  m.name = kThirdOrder;
  m.equation = "(3.1) with n = 3";
  m.doc =
      "ẋ1 = x2 + θ1 sin x1, ẋ2 = x3, ẋ3 = b u(ω) + θ2 sin x2 + d_amplitude·sin t; u from the hysteresis (3.2) "
      "(the third-order example of the Chapter 3 runner)";
  Schema& s = m.parameters;
  s.Vector("theta", 2, "θ_i = (θ_1, θ_2), unknown to the controller").Required();
  s.Number("b", "control gain b_i (≠ 0, sign known)").Required();
  s.Number("d_amplitude", "d_i(t) = d_amplitude·sin t").Default(0.0);
  s.Number("hysteresis_a", "a_i of (3.2)").Positive().Required();
  s.Number("hysteresis_c", "c_i of (3.2)").Positive().Required();
  s.Number("hysteresis_H", "H_i of (3.2)").Required();
  s.Number("hysteresis_u0", "hysteresis output u_i(0)").Default(0.0);
  m.state_dim = 3;
  m.input_dim = 1;
  RegisterModelKind(std::move(m));

  RegisterSimulator(kKind, [](const SimulateRequest& r) {
    SimulateOutcome out;
    if (!r.gains_path.empty()) {
      throw InputError("--gains", std::string("controller kind ") + kKind + " has no offline design (no gains file)",
                       r.gains_path);
    }
    out.summary = RunAndWrite(*r.problem, r.out_dir, "", r.progress, nullptr);
    out.exit_code = out.summary["completed"].get<bool>() ? 0 : 1;
    out.text = TextSummary(out.summary);
    return out;
  });
  RegisterReportSection(
      kKind,
      {"Chapter 3: event-triggered adaptive backstepping consensus with hysteresis", [](const ReportContext& ctx) {
         ReportSection sec;
         sec.title =
             "Chapter 3 (" + ctx.problem->name + "): event-triggered adaptive backstepping leaderless consensus";
         std::vector<std::string> files;
         const nlohmann::json j = RunAndWrite(*ctx.problem, ctx.scenario_dir, "", ctx.progress, &files);
         for (const char* key :
              {"status", "final_output_disagreement", "initial_output_disagreement", "total_events", "periodic_updates",
               "update_ratio", "min_inter_event_time_s", "all_signals_finite", "hysteresis_assumption_holds"}) {
           sec.metrics[key] = j[key];
         }
         sec.html = "<p>" + EscapeHtml(TextSummary(j)) + "</p>\n";
         for (const std::string& f : files) {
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
