// Scenario runner of Chapter 2 (issue 5): `concord simulate PROBLEM --out DIR`
// for controller kind `ismc_event_triggered`, and its section of
// `concord reproduce`.
//
// Gain: with controller.gain = designed (default) the `selected` design of
// the Theorem 2.1 designer (chapter2_design.cc), from --gains FILE or
// designed in process: the certified design at the file's (ε, τ_M) if one
// exists, otherwise the certified one at epsilon_max. The trigger (2.10)
// runs at controller.epsilon when the file gives it, else at the design's
// ε. The run is "certified" when the gain is designed, the trigger's ε ≤ the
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
// Figs. 2.5–2.6) uses the same gain when controller.periodic_comparison.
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
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/linear_delay_agent.h"
#include "concord/online/ismc_scaled_consensus_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/scenario_gains.h"
#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

constexpr const char* kKind = "ismc_event_triggered";

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

struct Ch2Gain {
  Eigen::MatrixXd K, Psi, M;  // M empty: (BᵀB)⁻¹Bᵀ of the model (the printed-gain run)
  double design_epsilon = std::numeric_limits<double>::quiet_NaN();
  double design_tau_max = std::numeric_limits<double>::quiet_NaN();
  double gamma = std::numeric_limits<double>::quiet_NaN();
  std::string condition;  // "lmi_2_19", "analysis", "thesis_printed"
  std::string source;     // "design_in_process", the gains file path, "thesis"
  bool designed = false;
};

// The certified design of the gains contract (re-checked by the reader).
Ch2Gain FromGains(const gains::IsmcGains& g, const std::string& source) {
  Ch2Gain c;
  c.K = g.K;
  c.Psi = g.Psi;
  c.M = g.M;
  c.design_epsilon = g.epsilon;
  c.design_tau_max = g.tau_max;
  c.gamma = g.gamma;
  c.condition = gains::ConditionName(g.condition);
  c.source = source;
  c.designed = true;
  return c;
}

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

struct Ch2Run {
  std::vector<double> t;
  std::vector<Eigen::MatrixXd> x, z, u;  // per step: n×N, n×N, m×N
  std::vector<std::vector<double>> event_times;
  std::vector<long> events;
  std::vector<double> disagreement;  // max_ij ‖x_i/α_i − x_j/α_j‖_∞ per step
  bool finite = true;
  std::string failure;
};

double ScaledDisagreement(const Eigen::MatrixXd& X, const Eigen::VectorXd& alpha) {
  double worst = 0.0;
  for (int i = 0; i < X.cols(); ++i)
    for (int j = 0; j < X.cols(); ++j)
      worst = std::max(worst, (X.col(i) / alpha(i) - X.col(j) / alpha(j)).cwiseAbs().maxCoeff());
  return worst;
}

Ch2Run Run(const Problem& p, const Ch2Gain& gain, double epsilon, bool periodic) {
  const int N = p.num_agents(), n = p.state_dim, m = p.input_dim;
  models::LinearDelayModel model;
  model.A = JsonToMatrix(p.model.at("A"));
  model.A_d = JsonToMatrix(p.model.at("Ad"));
  model.B = JsonToMatrix(p.model.at("B"));
  model.D = JsonToMatrix(p.model.at("D"));
  const Eigen::VectorXd alpha = JsonToVector(p.controller.at("scales"));
  const int max_delay = p.model.at("delay_max_steps").get<int>();
  const std::string profile = p.model.value("delay_profile", std::string("abs_sin_k"));
  const models::DelayRounding rounding = Rounding(p.model.value("delay_rounding", std::string("round")));
  const std::vector<std::string> dist = p.model.at("disturbance").get<std::vector<std::string>>();
  const Eigen::MatrixXd BtB = model.B.transpose() * model.B;
  // The design's M (gains file); (BᵀB)⁻¹Bᵀ (design.M = pseudo_inverse) for the printed gain.
  const Eigen::MatrixXd M = gain.M.size() ? gain.M : Eigen::MatrixXd(BtB.ldlt().solve(model.B.transpose()));

  std::vector<models::LinearDelayAgent> agents;
  std::vector<online::IsmcScaledConsensusController> ctrl(N);
  for (int i = 0; i < N; ++i) {
    agents.emplace_back(model, max_delay);
    agents.back().Reset(p.agents[i].x0);
    online::IsmcScaledConsensusOptions o;
    o.model = model;
    o.M = M;
    o.K = gain.K;
    o.Omega = JsonToMatrix(p.controller.at("Omega"));
    o.Psi = gain.Psi;
    o.epsilon = epsilon;
    o.boundary_layer = p.controller.at("phi").get<double>();
    o.disturbance_bound = p.controller.at("disturbance_bound").get<double>();
    o.scales = alpha;
    o.agent_index = i;
    o.max_delay_steps = max_delay;
    o.delay_rounding = rounding;
    o.periodic = periodic;
    if (ctrl[i].Setup(o) != Status::kSolved) throw InputError("controller", ctrl[i].message(), "");
  }
  Eigen::MatrixXd messages = Eigen::MatrixXd::Zero(n, N);
  std::vector<std::vector<online::NeighbourMessage>> nb(N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if (p.graph.adjacency()(i, j) > 0.0) nb[i].push_back({j, p.graph.adjacency()(i, j), messages.col(j).data()});

  Ch2Run r;
  r.event_times.resize(N);
  Eigen::VectorXd u(m), msg(n), w(model.D.cols());
  Eigen::MatrixXd X(n, N), U(m, N);
  auto record = [&](long k) {
    for (int i = 0; i < N; ++i) X.col(i) = agents[i].state();
    Eigen::MatrixXd Zk(n, N);
    for (int i = 0; i < N; ++i) {
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
      for (int j = 0; j < N; ++j) s += (alpha(i) / alpha(j)) * X.col(j);
      Zk.col(i) = X.col(i) - s / N;  // (2.32)
    }
    r.t.push_back(k * p.time.step_s);
    r.x.push_back(X);
    r.z.push_back(Zk);
    r.disagreement.push_back(ScaledDisagreement(X, alpha));
    r.finite = r.finite && X.allFinite();
  };
  const int steps = p.time.steps;
  for (long k = 0; k < steps; ++k) {
    record(k);
    const double d_real = profile == "abs_sin_k" ? std::abs(std::sin(static_cast<double>(k))) : 0.0;
    const int d = models::RoundDelay(d_real, rounding, max_delay);
    const std::vector<double> wk = Disturbance(dist, k);
    for (size_t c = 0; c < wk.size(); ++c) w(c) = wk[c];
    bool ok = true;
    for (int i = 0; i < N; ++i) {
      ok = ok && ctrl[i].SetDelay(d_real) == Status::kSolved;
      ok = ok && ctrl[i].Observe(agents[i].state().data()) == Status::kSolved;
      if (ctrl[i].transmitted_this_step()) r.event_times[i].push_back(k * p.time.step_s);
    }
    for (int i = 0; i < N; ++i) {
      ctrl[i].WriteMessage(msg);
      messages.col(i) = msg;
    }
    for (int i = 0; i < N; ++i) {
      online::AgentInputs in;
      in.time_s = k * p.time.step_s;
      in.state = agents[i].state().data();
      in.neighbours = nb[i];
      ok = ok && ctrl[i].Step(in, u) == Status::kSolved;
      U.col(i) = u;
    }
    r.u.push_back(U);
    for (int i = 0; i < N; ++i) ok = ok && agents[i].Step(U.col(i), w, d) == Status::kSolved;
    if (!ok) {
      r.failure = "a controller or plant step failed at k = " + std::to_string(k);
      r.finite = false;
      break;
    }
  }
  if (r.failure.empty()) record(steps);
  for (int i = 0; i < N; ++i) r.events.push_back(ctrl[i].trigger().events());
  return r;
}

nlohmann::json RunSummary(const Problem& p, const Ch2Run& r) {
  long total = 0;
  for (long e : r.events) total += e;
  const int steps = p.time.steps;
  return {{"events_per_agent", r.events},
          {"total_events", total},
          {"transmission_ratio", static_cast<double>(total) / (p.num_agents() * static_cast<double>(steps))},
          {"final_scaled_disagreement", r.disagreement.empty() ? nlohmann::json(nullptr) : Num(r.disagreement.back())},
          {"initial_scaled_disagreement", r.disagreement.empty() ? nlohmann::json(nullptr) : Num(r.disagreement[0])},
          {"max_abs_state", Num([&] {
             double v = 0.0;
             for (const auto& X : r.x) v = std::max(v, X.cwiseAbs().maxCoeff());
             return v;
           }())},
          {"all_signals_finite", r.finite},
          {"completed", r.failure.empty()},
          {"failure", r.failure}};
}

void WriteRun(ResultsWriter& w, const Problem& p, const Ch2Run& r, const std::string& prefix, const std::string& mode) {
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
  w.WriteCsv(prefix + "x", xt);
  w.WriteCsv(prefix + "z", zt);
  w.WriteCsv(prefix + "u", ut);
  TimeSeriesTable et;
  et.columns = {"t_s", "agent"};
  for (int i = 0; i < N; ++i)
    for (double t : r.event_times[i]) et.AddRow({t, static_cast<double>(i + 1)});
  w.WriteCsv(prefix + "events", et);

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
  w.WriteFigure(prefix + (mode == "periodic" ? "fig2_5_state_errors" : "fig2_2_state_errors"), err, o,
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
    w.WriteFigure(prefix + name, zs, oz, (mode == "periodic" ? "Fig. 2.6" : "Fig. 2.3") + std::string(" analogue"));
  }
  if (mode != "periodic") {
    std::vector<PlotSeries> ev;
    for (int i = 0; i < N; ++i)
      ev.push_back({"agent " + std::to_string(i + 1), r.event_times[i],
                    std::vector<double>(r.event_times[i].size(), i + 1.0), true});
    PlotOptions oe;
    oe.title = "event instants k_l^i of each agent (2.10)";
    oe.y_label = "agent";
    w.WriteFigure(prefix + "fig2_4_events", ev, oe, "Fig. 2.4 analogue: release instants");
  }
  PlotOptions od;
  od.title = "scaled disagreement max_ij ‖x_i/α_i − x_j/α_j‖∞ (" + mode + ")";
  od.y_label = "disagreement";
  od.log_y = true;
  w.WriteFigure(prefix + "scaled_disagreement", {{"disagreement", r.t, r.disagreement, false}}, od, od.title);
}

struct Ch2Outcome {
  nlohmann::json summary;
  int exit_code = 1;
  std::vector<std::string> figures, csv;
};

Ch2Outcome RunScenario(const Problem& p, const std::string& gains_path, const std::filesystem::path& dir,
                       ProgressReporter* progress) {
  if (p.model.value("history_value", 1.0) != 1.0)
    throw InputError("model.history_value", "the Chapter 2 simulator supports only 1 (φ ≡ x_i(0))",
                     std::to_string(p.model.value("history_value", 1.0)));
  Ch2Outcome out;
  nlohmann::json& s = out.summary;
  s["scenario"] = p.name;
  const std::string which = p.controller.value("gain", std::string("designed"));
  Ch2Gain gain;
  nlohmann::json design_report = nullptr;
  if (which == "thesis") {
    if (!p.controller.contains("thesis_K") || !p.controller["thesis_K"].is_array())
      throw InputError("controller.thesis_K", "controller.gain = thesis needs the printed gain thesis_K", "absent");
    gain.K = JsonToMatrix(p.controller["thesis_K"]);
    gain.Psi = Eigen::MatrixXd::Identity(p.state_dim, p.state_dim);  // the thesis prints no Ψ
    gain.condition = "thesis_printed";
    gain.source = "thesis";
    gain.gamma = p.controller.value("thesis_gamma", std::nan(""));
    gain.design_epsilon = p.design.at("epsilon").get<double>();
    gain.design_tau_max = p.design.at("tau_max").get<double>();
  } else if (!gains_path.empty()) {
    gain = FromGains(LoadIsmcGains(p, gains_path), gains_path);
  } else {
    const Designer* designer = FindDesigner(kKind);
    if (designer == nullptr) throw std::runtime_error("no designer registered for ismc_event_triggered");
    if (progress != nullptr) progress->Begin("design " + p.name + " (Theorem 2.1)");
    DesignRequest req;
    req.problem = &p;
    const DesignOutcome d = (*designer)(req);
    if (progress != nullptr) progress->End();
    design_report = d.report;
    if (d.gains.is_null()) {
      s["status"] = "no_certified_design";
      s["message"] = "Theorem 2.1: no certified design at any probed epsilon; nothing simulated";
      s["design"] = design_report;
      out.exit_code = 1;
      ResultsWriter w(dir, "Chapter 2: " + p.name);
      w.WriteSummary(s);
      w.WriteIndex();
      return out;
    }
    gain = FromGains(IsmcGainsFromDesign(p, d.gains), "design_in_process");
  }
  const bool eps_given = p.controller.contains("epsilon") && p.controller["epsilon"].is_number();
  const double epsilon = eps_given ? p.controller["epsilon"].get<double>() : gain.design_epsilon;
  if (!(epsilon >= 0.0 && epsilon < 1.0))
    throw InputError("controller.epsilon", "the threshold of (2.10) must satisfy 0 ≤ ε < 1", std::to_string(epsilon));
  const int max_delay = p.model.at("delay_max_steps").get<int>();
  const bool certified = gain.designed && epsilon <= gain.design_epsilon && max_delay <= gain.design_tau_max;
  s["gain"] = {{"K", MatrixToJson(gain.K)},
               {"Psi", MatrixToJson(gain.Psi)},
               {"condition", gain.condition},
               {"source", gain.source},
               {"gamma", Num(gain.gamma)},
               {"design_epsilon", Num(gain.design_epsilon)},
               {"design_tau_max", Num(gain.design_tau_max)}};
  s["epsilon"] = epsilon;
  s["condition"] = gain.condition;
  s["certified"] = certified;
  s["certified_rule"] =
      "gains re-checked by the reader, trigger epsilon <= certified epsilon, delay_max_steps <= certified tau_max";
  if (gain.condition == "thesis_printed") s["note"] = "thesis' printed K with Psi = I (the thesis prints no Psi)";
  const double md = (JsonToMatrix(p.model.at("B")).transpose() * JsonToMatrix(p.model.at("B")))
                        .ldlt()
                        .solve(JsonToMatrix(p.model.at("B")).transpose() * JsonToMatrix(p.model.at("D")))
                        .norm();
  s["rho"] = p.controller.at("disturbance_bound").get<double>() * md;
  s["steps"] = p.time.steps;

  ResultsWriter w(dir, "Chapter 2: " + p.name);
  if (progress != nullptr) progress->Begin("simulate " + p.name + " (event-triggered)");
  const Ch2Run et = Run(p, gain, epsilon, false);
  if (progress != nullptr) progress->End();
  const nlohmann::json run_summary = RunSummary(p, et);
  s.update(run_summary);
  WriteRun(w, p, et, "", "event-triggered");
  bool ok = et.failure.empty();
  if (p.controller.value("periodic_comparison", true)) {
    const Ch2Run per = Run(p, gain, epsilon, true);
    s["periodic"] = RunSummary(p, per);
    WriteRun(w, p, per, "periodic_", "periodic");
    ok = ok && per.failure.empty();
  }
  s["status"] = ok ? "completed" : "failed";
  if (!design_report.is_null()) s["design"] = design_report;
  w.WriteSummary(s);
  w.WriteIndex();
  out.exit_code = ok ? 0 : 1;
  out.figures = w.figures();
  out.csv = w.csv_files();
  return out;
}

std::string TextSummary(const nlohmann::json& j) {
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
  } else {
    o << " — " << j.value("message", "");
  }
  return o.str();
}

const bool kRegistered = [] {
  RegisterSimulator(kKind, [](const SimulateRequest& r) {
    SimulateOutcome out;
    const Ch2Outcome o = RunScenario(*r.problem, r.gains_path, r.out_dir, r.progress);
    out.summary = o.summary;
    out.exit_code = o.exit_code;
    out.text = TextSummary(o.summary);
    return out;
  });
  RegisterReportSection(
      kKind, {"Chapter 2: event-triggered ISMC scaled consensus (Theorem 2.1)", [](const ReportContext& ctx) {
                ReportSection sec;
                const Problem& p = *ctx.problem;
                sec.title = "Chapter 2 (" + p.name + "): Theorem 2.1 design and event-triggered ISMC scaled consensus";
                const Ch2Outcome o = RunScenario(p, "", ctx.scenario_dir, ctx.progress);
                const nlohmann::json& j = o.summary;
                std::ostringstream h;
                h << std::setprecision(5);
                h << "<p>Thesis claim (Section 2.4): K = "
                  << HtmlEscape(p.controller.value("thesis_K", nlohmann::json()).dump())
                  << ", gamma = " << HtmlEscape(p.controller.value("thesis_gamma", nlohmann::json()).dump())
                  << " from (2.19) at epsilon = " << p.design.at("epsilon").get<double>()
                  << ", tau_M = " << p.design.at("tau_max").get<double>() << ".</p>\n";
                if (j.contains("design") && j["design"].is_object()) {
                  const nlohmann::json& d = j["design"];
                  h << "<p>Concord on that data: LMI (2.19) " << HtmlEscape(d["lmi_2_19"]["status"].get<std::string>())
                    << "; analysis condition with an NLopt gain search "
                    << HtmlEscape(d["analysis_search"]["status"].get<std::string>()) << " (gamma "
                    << HtmlEscape(d["analysis_search"]["gamma"].dump())
                    << "); epsilon_max = " << HtmlEscape(d["epsilon_max"]["epsilon"].dump()) << " ("
                    << HtmlEscape(d["epsilon_max"]["condition"].get<std::string>())
                    << ", (2.19) alone: " << HtmlEscape(d["epsilon_max"]["lmi_2_19"]["epsilon"].dump())
                    << "); tau_max_max at the file's epsilon = " << HtmlEscape(d["tau_max_max"]["tau_max"].dump())
                    << ".";
                  if (d.contains("thesis"))
                    h << " The printed K gives spectral radii of A − λBK "
                      << HtmlEscape(d["thesis"]["spectral_radius_A_minus_lambda_BK"].dump())
                      << " for λ = " << HtmlEscape(d["thesis"]["lambdas"].dump()) << ".";
                  h << "</p>\n";
                }
                h << "<p>Simulation: " << HtmlEscape(TextSummary(j)) << ".</p>\n";
                sec.html = h.str();
                for (const char* key : {"status", "condition", "certified", "epsilon", "transmission_ratio",
                                        "final_scaled_disagreement", "total_events"})
                  if (j.contains(key)) sec.metrics[key] = j[key];
                if (j.contains("periodic"))
                  sec.metrics["periodic.final_scaled_disagreement"] = j["periodic"]["final_scaled_disagreement"];
                if (j.contains("gain")) sec.metrics["gamma"] = j["gain"]["gamma"];
                sec.figures = o.figures;
                sec.links = o.csv;
                sec.links.push_back("summary.json");
                sec.exit_code = o.exit_code;
                return sec;
              }});
  return true;
}();

}  // namespace
}  // namespace concord::problems
