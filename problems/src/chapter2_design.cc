// Designer of controller kind `ismc_event_triggered` (Chapter 2, issue 5):
// Theorem 2.1 on the problem's data.
//
//  * lmi_2_19: LMI (2.19) at design.epsilon, design.tau_max (theorem_2_1.h);
//    --export-sdpa FILE writes exactly this SDP.
//  * analysis_search: the exact analysis condition for a given K
//    (theorem_2_1_analysis.h) with an NLopt search over K minimising γ(K),
//    started from the (2.19) gain (when certified), the thesis' printed gain
//    (when given) and the spectral-radius start (theorem_2_1_search.h).
//  * epsilon_max: the largest ε with a certificate at design.tau_max, by
//    bisection: for (2.19), and for the analysis condition with the best K
//    the search found at ε = 0 (or at design.epsilon when that is certified).
//  * tau_max_max: the same for τ_M at design.epsilon.
//  * selected: the design the gains file carries — at (ε, τ_M) of the file
//    the certified one of lmi_2_19 / analysis_search with the smaller γ;
//    otherwise the certified design at epsilon_max (the condition with the
//    larger ε). None when nothing is certified.
//
// `concord design PROBLEM --json` prints {"lmi_2_19", "analysis_search",
// "epsilon_max", "tau_max_max", "selected", ...}; each condition has
// "status" ∈ feasible | infeasible | ill_posed | inaccurate | numerical_failure (an
// analysis search that found no certified K says "infeasible" with a message:
// a search result, not a proof), "gamma" and "K" (null without a certificate).

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "concord/design/gains_writer.h"
#include "concord/design/theorem_2_1.h"
#include "concord/design/theorem_2_1_analysis.h"
#include "concord/design/theorem_2_1_search.h"
#include "concord/design/theorem_2_1_tradeoff.h"
#include "concord/gains/gains_file.h"
#include "concord/io/output_folder.h"
#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/input_error.h"
#include "concord/problems/recorder.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_registry.h"
#include "concord/problems/scenario_runner.h"
#include "internal/gains_output.h"

namespace concord::problems {
namespace {

nlohmann::json Mat(const Eigen::MatrixXd& m) { return m.size() ? MatrixToJson(m) : nlohmann::json(nullptr); }

nlohmann::json CertificateJson(const design::LmiCertificate& c) {
  nlohmann::json blocks = nlohmann::json::object();
  for (size_t i = 0; i < c.names.size(); ++i) blocks[c.names[i]] = FiniteOrNull(c.min_eigenvalues[i]);
  return {{"passed", c.passed}, {"worst_min_eigenvalue", FiniteOrNull(c.worst)}, {"min_eigenvalue", blocks}};
}

nlohmann::json SdpJson(const design::SdpResult& s) {
  nlohmann::json j = {{"status", std::string(StatusWordSdp(s.status))},
                      {"iterations", s.iterations},
                      {"solve_time_s", s.solve_time_s},
                      {"primal_objective", FiniteOrNull(s.primal_objective)},
                      {"message", s.message}};
  if (s.dimacs_valid) j["dimacs"] = std::vector<double>(s.dimacs.err, s.dimacs.err + 6);
  if (s.status == Status::kPrimalInfeasible && !s.primal_infeasibility_certificate.empty()) {
    double trace = 0.0, min_eig = std::numeric_limits<double>::infinity();
    for (const auto& X : s.primal_infeasibility_certificate) {
      trace += X.trace();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(X, Eigen::EigenvaluesOnly);
      min_eig = std::min(min_eig, es.eigenvalues()(0));
    }
    j["infeasibility_certificate"] = {{"trace_X", trace}, {"min_eigenvalue_X", min_eig}};
  }
  return j;
}

std::string Word(Status s) { return std::string(StatusWordDesign(s)); }

nlohmann::json SearchJson(const design::ParameterSearchResult& r, const char* name) {
  return {{"status", r.status == Status::kSolved ? "feasible" : Word(r.status)},
          {"condition", r.condition},
          {name, FiniteOrNull(r.value)},
          {"first_uncertified", FiniteOrNull(r.upper)},
          {"gamma", FiniteOrNull(r.gamma)},
          {"K", Mat(r.K)},
          {"Psi", Mat(r.Psi)},
          {"probes", r.probes},
          {"message", r.message}};
}

// The better of two parameter searches: the larger certified value, then the smaller γ.
const design::ParameterSearchResult& Better(const design::ParameterSearchResult& a,
                                            const design::ParameterSearchResult& b) {
  const bool ok_a = a.status == Status::kSolved, ok_b = b.status == Status::kSolved;
  if (ok_a != ok_b) return ok_a ? a : b;
  if (!ok_a) return a;
  if (a.value != b.value) return a.value > b.value ? a : b;
  return a.gamma <= b.gamma ? a : b;
}

// The data of LMI (2.19) and its analysis condition from the problem.
design::Theorem21Data DataOf(const Problem& p, std::vector<double>* nonzero_eigenvalues) {
  design::Theorem21Data data;
  data.A = JsonToMatrix(p.model.at("A"));
  data.Ad = JsonToMatrix(p.model.at("Ad"));
  data.B = JsonToMatrix(p.model.at("B"));
  data.D = JsonToMatrix(p.model.at("D"));
  for (const AgentSpec& a : p.agents)
    for (const char* key : {"A", "Ad", "B", "D"})
      if (a.parameters.contains(key) && a.parameters[key] != p.model[key])
        throw InputError(std::string("agents[].") + key,
                         "Theorem 2.1 needs identical agents (one A, A_d, B, D for all)", "");
  try {
    data.M = design::PseudoInverseM(data.B);  // design.M = pseudo_inverse (the only choice)
  } catch (const std::invalid_argument& e) {
    throw InputError("model.B", e.what(), "");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p.graph.Laplacian(), Eigen::EigenvaluesOnly);
  std::vector<double>& nonzero = *nonzero_eigenvalues;
  for (Eigen::Index i = 1; i < es.eigenvalues().size(); ++i) nonzero.push_back(es.eigenvalues()(i));
  if (nonzero.empty() || !(nonzero.front() > 1e-9))
    throw InputError("graph", "Theorem 2.1 needs a connected graph (λ_1 > 0)", "");
  const std::string which = p.design.value("eigenvalues", std::string("extreme"));
  if (which == "extreme") {
    data.lambdas = {nonzero.front()};
    if (nonzero.back() - nonzero.front() > 1e-9) data.lambdas.push_back(nonzero.back());
  } else {
    std::vector<double> unique;
    for (double l : nonzero)
      if (unique.empty() || l - unique.back() > 1e-9) unique.push_back(l);
    data.lambdas = unique;
  }
  data.epsilon = p.design.at("epsilon").get<double>();
  data.tau_max = p.design.at("tau_max").get<double>();
  if (!(data.epsilon < 1.0))
    throw InputError("design.epsilon", "the threshold of (2.10) must satisfy 0 ≤ ε < 1", std::to_string(data.epsilon));
  if (!(data.tau_max > 0.0))
    throw InputError("design.tau_max", "τ_M must be > 0 (it enters (2.19) as τ_M⁻²)", std::to_string(data.tau_max));
  return data;
}

// The typed gains of a certified solve `r` of either condition at `d`.
template <class R>
gains::IsmcGains GainsOf(const Problem& p, const design::Theorem21Data& d, const R& r) {
  gains::IsmcGains g;
  if constexpr (std::is_same_v<R, design::Lmi219Result>) {
    g.condition = gains::Theorem21Condition::kLmi219;
    g.lmi = r.variables;
  } else {
    g.condition = gains::Theorem21Condition::kAnalysis;
    g.analysis = r.variables;
  }
  g.K = r.K;
  g.Psi = r.Psi;
  g.gamma = r.gamma;
  g.epsilon = d.epsilon;
  g.tau_max = d.tau_max;
  g.solver_status = std::string(StatusWordSdp(r.sdp.status));
  g.provenance = design::MakeProvenance(p.name, p.source);
  g.num_agents = p.num_agents();
  g.M = d.M;
  g.A = d.A;
  g.Ad = d.Ad;
  g.B = d.B;
  g.D = d.D;
  g.lambdas = d.lambdas;
  return g;
}

nlohmann::json CheckJson(const gains::CertificateCheck& c) {
  return {{"passed", c.passed}, {"worst_margin", FiniteOrNull(c.worst)}, {"message", c.message}};
}

// A point of the trade-off: its gain and certificate, re-checked as the
// gains contract does, and the closed loop simulated with it (the scenario's
// run at the point's own ε, without the periodic comparison).
nlohmann::json PointJson(const Problem& p, const design::Theorem21Data& data, const design::TradeoffPoint& t) {
  nlohmann::json j = {{"tau_max", t.tau_max},
                      {"epsilon", FiniteOrNull(t.epsilon)},
                      {"gamma", FiniteOrNull(t.gamma)},
                      {"K", Mat(t.K)},
                      {"status", t.certified() ? "feasible" : Word(t.certificate.status)}};
  if (!t.certified()) return j;
  design::Theorem21Data d = data;
  d.tau_max = t.tau_max;
  d.epsilon = t.epsilon;
  const gains::IsmcGains g = GainsOf(p, d, t.certificate);
  const gains::CertificateCheck check = gains::CheckCertificate(g);
  j["certificate"] = CheckJson(check);
  if (!check.passed) return j;
  Problem q = p;
  q.controller.erase("epsilon");
  q.controller["periodic_comparison"] = false;
  q.design["tau_max"] = t.tau_max;
  q.design["epsilon"] = t.epsilon;
  ScenarioRequest r;
  r.problem = &q;
  r.gains_text = gains::FormatGains(g);
  MemoryRecorder memory;
  r.recorder = &memory;
  const ScenarioOutcome o = RunScenario(*FindScenario(p.controller_kind), r);
  j["simulation"] = {{"status", o.summary.at("status")},
                     {"certified", o.summary.at("certified")},
                     {"transmission_ratio", o.summary.at("transmission_ratio")},
                     {"final_scaled_disagreement", o.summary.at("final_scaled_disagreement")}};
  return j;
}

void ExportPoint(const std::string& dir, const std::string& name, const design::Theorem21Data& data,
                 const design::TradeoffPoint& t, const design::Theorem21Options& options) {
  if (!t.certified()) return;
  design::Theorem21Data d = data;
  d.tau_max = t.tau_max;
  d.epsilon = t.epsilon;
  design::ExportAnalysisLmiSdpa(d, t.K, (std::filesystem::path(dir) / (name + ".dat-s")).string(), options);
}

// min_gamma: the smallest γ at the file's (ε, τ_M) — (2.19) and the gain
// search on the analysis condition — and, where nothing certifies there, the
// certified design at epsilon_max; with epsilon_max and tau_max_max reported.
void MinGammaDesign(const Problem& p, const design::Theorem21Data& data, const design::Lmi219Result& lmi,
                    const std::vector<Eigen::MatrixXd>& starts, const design::GainSearchOptions& search_options,
                    const design::Theorem21Options& lmi_options, nlohmann::json& rep,
                    std::optional<gains::IsmcGains>& g, std::string& reason, std::string& lines) {
  const design::GainSearchResult search = design::SearchTheorem21Gain(data, starts, search_options);
  rep["analysis_search"] = {{"status", search.certified() ? "feasible" : Word(search.status)},
                            {"gamma", FiniteOrNull(search.gamma)},
                            {"K", Mat(search.K)},
                            {"Psi", Mat(search.certified() ? search.best.Psi : Eigen::MatrixXd())},
                            {"K0", Mat(search.K0)},
                            {"evaluations", search.evaluations},
                            {"certificate", CertificateJson(search.best.certificate)},
                            {"message", search.message}};

  // A gain for the analysis-condition parameter searches: the file's search result, else a search at ε = 0.
  Eigen::MatrixXd K_eps;
  if (search.certified()) {
    K_eps = search.K;
  } else {
    design::Theorem21Data d0 = data;
    d0.epsilon = 0.0;
    const design::GainSearchResult s0 = design::SearchTheorem21Gain(d0, starts, search_options);
    rep["analysis_search"]["at_epsilon_0"] = {{"status", s0.certified() ? "feasible" : Word(s0.status)},
                                              {"gamma", FiniteOrNull(s0.gamma)},
                                              {"K", Mat(s0.K)},
                                              {"evaluations", s0.evaluations}};
    if (s0.certified()) K_eps = s0.K;
  }
  design::ParameterSearchOptions eps_options;
  eps_options.lmi = lmi_options;
  const design::ParameterSearchResult eps_lmi = design::MaxEpsilonLmi219(data, eps_options);
  design::ParameterSearchResult eps_an;
  eps_an.status = Status::kPrimalInfeasible;
  eps_an.condition = "analysis";
  eps_an.message = "no certified gain to analyse";
  if (K_eps.size()) eps_an = design::MaxEpsilonAnalysis(data, K_eps, eps_options);
  const design::ParameterSearchResult& eps_best = Better(eps_lmi, eps_an);
  rep["epsilon_max"] = SearchJson(eps_best, "epsilon");
  rep["epsilon_max"]["tau_max"] = data.tau_max;
  rep["epsilon_max"]["lmi_2_19"] = SearchJson(eps_lmi, "epsilon");
  rep["epsilon_max"]["analysis"] = SearchJson(eps_an, "epsilon");

  design::ParameterSearchOptions tau_options;
  tau_options.lmi = lmi_options;
  tau_options.lower = 0.05;
  tau_options.upper = 1.0;
  const design::ParameterSearchResult tau_lmi = design::MaxTauLmi219(data, tau_options);
  design::ParameterSearchResult tau_an;
  tau_an.status = Status::kPrimalInfeasible;
  tau_an.condition = "analysis";
  tau_an.message = "no certified gain at this epsilon to analyse";
  if (search.certified()) tau_an = design::MaxTauAnalysis(data, search.K, tau_options);
  const design::ParameterSearchResult& tau_best = Better(tau_lmi, tau_an);
  rep["tau_max_max"] = SearchJson(tau_best, "tau_max");
  rep["tau_max_max"]["epsilon"] = data.epsilon;
  rep["tau_max_max"]["lmi_2_19"] = SearchJson(tau_lmi, "tau_max");
  rep["tau_max_max"]["analysis"] = SearchJson(tau_an, "tau_max");

  reason = "certified at the file's epsilon and tau_max";
  if (lmi.certified() && (!search.certified() || lmi.gamma <= search.gamma)) {
    g = GainsOf(p, data, lmi);
  } else if (search.certified()) {
    g = GainsOf(p, data, search.best);
  } else if (eps_best.status == Status::kSolved) {
    // The certified design at epsilon_max, solved once more at that ε for its variables.
    design::Theorem21Data de = data;
    de.epsilon = eps_best.value;
    if (eps_best.condition == "lmi_2_19") {
      g = GainsOf(p, de, design::SolveLmi219(de, lmi_options));
    } else {
      g = GainsOf(p, de, design::SolveAnalysisLmi(de, eps_best.K, lmi_options));
    }
    reason = "no certificate at the file's epsilon: the certified design at epsilon_max";
  }
  char line[512];
  std::snprintf(line, sizeof line, "  analysis search: %s, gamma = %g (%s)\n",
                rep["analysis_search"]["status"].get<std::string>().c_str(), search.gamma, search.message.c_str());
  lines += line;
  std::snprintf(line, sizeof line, "  epsilon_max = %g (%s), tau_max_max = %g (%s)\n", eps_best.value,
                eps_best.condition.c_str(), tau_best.value, tau_best.condition.c_str());
  lines += line;
}

DesignOutcome DesignIsmc(const DesignRequest& request) {
  if (request.problem == nullptr) throw std::invalid_argument("ismc_event_triggered designer: no problem given");
  const Problem& p = *request.problem;
  std::vector<double> nonzero;
  const design::Theorem21Data data = DataOf(p, &nonzero);
  const int evaluations = p.design.at("search_evaluations").get<int>();
  const std::string objective = p.design.at("objective").get<std::string>();
  const bool tradeoff = objective != "min_gamma";

  design::Theorem21Options lmi_options;
  // min_gamma: --export-sdpa FILE is (2.19); the trade-off objectives write
  // every point into the folder FILE names, beside (2.19).
  std::string lmi_path = request.export_sdpa_path;
  if (tradeoff && !lmi_path.empty()) {
    io::CreateOutputFolder(lmi_path, "export folder");
    lmi_path = (std::filesystem::path(lmi_path) / "lmi_2_19.dat-s").string();
  }
  if (!lmi_path.empty()) {
    try {
      design::ExportLmi219Sdpa(data, lmi_path, lmi_options);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("cannot export the SDP: ") + e.what());
    }
  }

  DesignOutcome out;
  nlohmann::json& rep = out.report;
  rep["problem"] = p.name;
  rep["controller_kind"] = "ismc_event_triggered";
  rep["objective"] = objective;
  rep["data"] = {{"epsilon", data.epsilon},
                 {"tau_max", data.tau_max},
                 {"lambdas", data.lambdas},
                 {"M", MatrixToJson(data.M)},
                 {"Dtilde", MatrixToJson(data.Dtilde())}};

  // (2.19) at the file's (ε, τ_M).
  const design::Lmi219Result lmi = design::SolveLmi219(data, lmi_options);
  rep["lmi_2_19"] = {{"status", Word(lmi.status)},
                     {"gamma", FiniteOrNull(lmi.gamma)},
                     {"K", Mat(lmi.K)},
                     {"Psi", Mat(lmi.Psi)},
                     {"certificate", CertificateJson(lmi.certificate)},
                     {"sdp", SdpJson(lmi.sdp)},
                     {"message", lmi.message}};
  if (!lmi_path.empty()) rep["lmi_2_19"]["exported_sdpa"] = lmi_path;

  // Starts of the gain searches: the (2.19) gain, the thesis' printed gain,
  // the file's start_K, the spectral-radius gain.
  std::vector<Eigen::MatrixXd> starts;
  if (lmi.certified()) starts.push_back(lmi.K);
  Eigen::MatrixXd thesis_K;
  if (p.controller.contains("thesis_K") && p.controller["thesis_K"].is_array()) {
    thesis_K = JsonToMatrix(p.controller["thesis_K"]);
    if (thesis_K.rows() == data.m() && thesis_K.cols() == data.n()) starts.push_back(thesis_K);
  }
  if (p.design.contains("start_K")) starts.push_back(JsonToMatrix(p.design["start_K"]));
  starts.push_back(design::SpectralRadiusStartGain(data));
  design::GainSearchOptions search_options;
  search_options.lmi = lmi_options;
  search_options.max_evaluations = evaluations;

  // The selected design, as the typed gains of the contract (gains.h).
  std::optional<gains::IsmcGains> g;
  std::string reason;
  std::string lines;
  char line[512];
  if (!tradeoff) {
    MinGammaDesign(p, data, lmi, starts, search_options, lmi_options, rep, g, reason, lines);
  } else {
    design::MaxEpsilonOptions mo;
    mo.lmi = lmi_options;
    mo.evaluations_per_probe = p.design.at("max_epsilon_evaluations").get<int>();
    if (objective == "max_epsilon") {
      const design::MaxEpsilonResult r = design::SearchMaxEpsilonGain(data, starts, mo);
      rep["max_epsilon"] = PointJson(p, data, r.point);
      rep["max_epsilon"]["first_uncertified"] = FiniteOrNull(r.first_uncertified);
      rep["max_epsilon"]["probes"] = r.probes;
      rep["max_epsilon"]["sdp_solves"] = r.evaluations;
      rep["max_epsilon"]["message"] = r.message;
      if (r.point.certified()) {
        design::Theorem21Data d = data;
        d.epsilon = r.point.epsilon;
        g = GainsOf(p, d, r.point.certificate);
        reason = "the gain certifying the largest epsilon found at tau_max (objective max_epsilon)";
      }
      if (!request.export_sdpa_path.empty())
        ExportPoint(request.export_sdpa_path, "max_epsilon", data, r.point, lmi_options);
      std::snprintf(line, sizeof line, "  max_epsilon: epsilon = %g (gamma %g) after %d probes, %d SDP solves\n",
                    r.point.epsilon, r.point.gamma, r.probes, r.evaluations);
      lines += line;
    } else {
      design::TradeoffOptions to;
      to.max_epsilon = mo;
      to.tau_grid = p.design.at("front_tau_max").get<std::vector<double>>();
      to.epsilon_points = p.design.at("front_epsilon_points").get<int>();
      to.gamma_search = search_options;
      to.gamma_search.max_evaluations = p.design.at("front_evaluations").get<int>();
      std::string why;
      if (to.Validate(&why) != Status::kSolved) throw InputError("design.front_tau_max", why, "");
      const design::TradeoffFront f = design::ComputeTradeoffFront(data, starts, to);
      nlohmann::json over = nlohmann::json::array(), along = nlohmann::json::array();
      for (size_t i = 0; i < f.over_tau.size(); ++i) {
        over.push_back(PointJson(p, data, f.over_tau[i]));
        if (!request.export_sdpa_path.empty())
          ExportPoint(request.export_sdpa_path, "front_tau_" + std::to_string(i), data, f.over_tau[i], lmi_options);
      }
      for (size_t j = 0; j < f.along_epsilon.size(); ++j) {
        along.push_back(PointJson(p, data, f.along_epsilon[j]));
        if (!request.export_sdpa_path.empty())
          ExportPoint(request.export_sdpa_path, "front_epsilon_" + std::to_string(j), data, f.along_epsilon[j],
                      lmi_options);
      }
      const int knee = design::KneeIndex(f.along_epsilon);
      rep["front"] = {{"tau_grid", to.tau_grid},
                      {"over_tau", over},
                      {"along_epsilon", {{"tau_max", data.tau_max}, {"points", along}}},
                      {"knee", knee >= 0 ? nlohmann::json(knee) : nlohmann::json(nullptr)},
                      {"knee_rule",
                       "CHOICE: the point of gamma(epsilon) farthest above the chord of the normalised curve, "
                       "argmax epsilon/epsilon_max - (gamma - gamma_min)/(gamma_max - gamma_min)"},
                      {"sdp_solves", f.evaluations}};
      if (knee >= 0) {
        const design::TradeoffPoint& k = f.along_epsilon[knee];
        design::Theorem21Data d = data;
        d.epsilon = k.epsilon;
        g = GainsOf(p, d, k.certificate);
        reason = "the knee of gamma(epsilon) at tau_max (objective front)";
      }
      std::snprintf(line, sizeof line, "  front: %zu points over tau_M, %zu along epsilon, knee %d, %d SDP solves\n",
                    f.over_tau.size(), f.along_epsilon.size(), knee, f.evaluations);
      lines += line;
    }
  }
  nlohmann::json selected = nullptr;
  bool have_gains = false;
  if (g) {
    const gains::CertificateCheck check = gains::CheckCertificate(*g);
    selected = {{"condition", gains::ConditionName(g->condition)},
                {"epsilon", g->epsilon},
                {"tau_max", g->tau_max},
                {"gamma", g->gamma},
                {"K", MatrixToJson(g->K)},
                {"Psi", MatrixToJson(g->Psi)},
                {"reason", reason},
                {"certificate", CheckJson(check)}};
    have_gains = check.passed;
  }
  rep["selected"] = selected;
  if (thesis_K.size() != 0) {
    nlohmann::json radii = nlohmann::json::array();
    for (double l : nonzero) {
      Eigen::EigenSolver<Eigen::MatrixXd> ev(data.A - l * data.B * thesis_K, false);
      radii.push_back(ev.eigenvalues().cwiseAbs().maxCoeff());
    }
    rep["thesis"] = {{"K", MatrixToJson(thesis_K)},
                     {"gamma", FiniteOrNull(p.controller.value("thesis_gamma", std::nan("")))},
                     {"spectral_radius_A_minus_lambda_BK", radii},
                     {"lambdas", nonzero}};
  }

  // A definite answer: (2.19) feasible, proven infeasible or on the boundary
  // of feasibility (ill_posed), and a selected design or none.
  out.exit_code =
      (lmi.status == Status::kSolved || lmi.status == Status::kPrimalInfeasible || lmi.status == Status::kIllPosed) ? 0
                                                                                                                    : 1;

  std::snprintf(line, sizeof line, "ismc_event_triggered design of %s (%s, eps = %g, tau_M = %g, lambdas %zu)\n",
                p.name.c_str(), objective.c_str(), data.epsilon, data.tau_max, data.lambdas.size());
  out.text = line;
  out.text += "  " + lmi.Summary() + "\n" + lines;
  out.text += selected.is_null() ? "  selected: none (no certificate)\n" : "  selected: " + selected.dump() + "\n";

  if (have_gains) {
    out.gains = nlohmann::json::parse(gains::FormatGains(*g));
    if (!request.gains_path.empty()) {
      internal::WriteDesignedGains(request.gains_path, *g, p.graph);
      out.text += "gains written to " + request.gains_path + "\n";
    }
  }
  return out;
}

const bool kRegistered = RegisterDesigner("ismc_event_triggered", DesignIsmc);

}  // namespace
}  // namespace concord::problems
