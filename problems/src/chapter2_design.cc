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
// "status" ∈ feasible | infeasible | inaccurate | numerical_failure (an
// analysis search that found no certified K says "infeasible" with a message:
// a search result, not a proof), "gamma" and "K" (null without a certificate).

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "concord/design/gains_writer.h"
#include "concord/design/theorem_2_1.h"
#include "concord/design/theorem_2_1_analysis.h"
#include "concord/design/theorem_2_1_search.h"
#include "concord/gains/gains_file.h"
#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario_registry.h"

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

DesignOutcome DesignIsmc(const DesignRequest& request) {
  if (request.problem == nullptr) throw std::invalid_argument("ismc_event_triggered designer: no problem given");
  const Problem& p = *request.problem;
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
  std::vector<double> nonzero;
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
  const int evaluations = p.design.value("search_evaluations", 60);

  design::Theorem21Options lmi_options;
  if (!request.export_sdpa_path.empty()) {
    try {
      design::ExportLmi219Sdpa(data, request.export_sdpa_path, lmi_options);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("cannot export the SDP: ") + e.what());
    }
  }

  DesignOutcome out;
  nlohmann::json& rep = out.report;
  rep["problem"] = p.name;
  rep["controller_kind"] = "ismc_event_triggered";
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
  if (!request.export_sdpa_path.empty()) rep["lmi_2_19"]["exported_sdpa"] = request.export_sdpa_path;

  // Gain search on the analysis condition at the file's (ε, τ_M).
  std::vector<Eigen::MatrixXd> starts;
  if (lmi.certified()) starts.push_back(lmi.K);
  Eigen::MatrixXd thesis_K;
  if (p.controller.contains("thesis_K") && p.controller["thesis_K"].is_array()) {
    thesis_K = JsonToMatrix(p.controller["thesis_K"]);
    if (thesis_K.rows() == data.m() && thesis_K.cols() == data.n()) starts.push_back(thesis_K);
  }
  starts.push_back(design::SpectralRadiusStartGain(data));
  design::GainSearchOptions search_options;
  search_options.lmi = lmi_options;
  search_options.max_evaluations = evaluations;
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

  // The selected design, as the typed gains of the contract (gains.h): the
  // certified point of the condition it came from, with its variables.
  gains::IsmcGains g;
  bool have_gains = false;
  // The gains of a certified solve `r` of either condition at the data `d`.
  const auto take = [&](const auto& r, const design::Theorem21Data& d) {
    using R = std::decay_t<decltype(r)>;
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
    g.solver_status = std::string(StatusWordSdp(r.sdp.status));
    have_gains = r.certified();
  };
  std::string reason = "certified at the file's epsilon and tau_max";
  if (lmi.certified() && (!search.certified() || lmi.gamma <= search.gamma)) {
    take(lmi, data);
  } else if (search.certified()) {
    take(search.best, data);
  } else if (eps_best.status == Status::kSolved) {
    // The certified design at epsilon_max, solved once more at that ε for its variables.
    design::Theorem21Data de = data;
    de.epsilon = eps_best.value;
    if (eps_best.condition == "lmi_2_19") {
      take(design::SolveLmi219(de, lmi_options), de);
    } else {
      take(design::SolveAnalysisLmi(de, eps_best.K, lmi_options), de);
    }
    reason = "no certificate at the file's epsilon: the certified design at epsilon_max";
  }
  nlohmann::json selected = nullptr;
  if (have_gains) {
    g.provenance = design::MakeProvenance(p.name, p.source);
    g.num_agents = p.num_agents();
    g.M = data.M;
    g.tau_max = data.tau_max;
    g.A = data.A;
    g.Ad = data.Ad;
    g.B = data.B;
    g.D = data.D;
    g.lambdas = data.lambdas;
    const gains::CertificateCheck check = gains::CheckCertificate(g);
    selected = {{"condition", gains::ConditionName(g.condition)},
                {"epsilon", g.epsilon},
                {"tau_max", g.tau_max},
                {"gamma", g.gamma},
                {"K", MatrixToJson(g.K)},
                {"Psi", MatrixToJson(g.Psi)},
                {"reason", reason},
                {"certificate",
                 {{"passed", check.passed}, {"worst_margin", FiniteOrNull(check.worst)}, {"message", check.message}}}};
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

  // A definite answer: (2.19) feasible or proven infeasible, and a selected design or none.
  out.exit_code = (lmi.status == Status::kSolved || lmi.status == Status::kPrimalInfeasible) ? 0 : 1;

  char line[512];
  std::snprintf(line, sizeof line, "ismc_event_triggered design of %s (eps = %g, tau_M = %g, lambdas %zu)\n",
                p.name.c_str(), data.epsilon, data.tau_max, data.lambdas.size());
  out.text = line;
  out.text += "  " + lmi.Summary() + "\n";
  std::snprintf(line, sizeof line, "  analysis search: %s, gamma = %g (%s)\n",
                rep["analysis_search"]["status"].get<std::string>().c_str(), search.gamma, search.message.c_str());
  out.text += line;
  std::snprintf(line, sizeof line, "  epsilon_max = %g (%s), tau_max_max = %g (%s)\n", eps_best.value,
                eps_best.condition.c_str(), tau_best.value, tau_best.condition.c_str());
  out.text += line;
  out.text += selected.is_null() ? "  selected: none (no certificate)\n" : "  selected: " + selected.dump() + "\n";

  if (have_gains) {
    out.gains = nlohmann::json::parse(gains::FormatGains(g));
    if (!request.gains_path.empty()) {
      design::WriteGainsFile(request.gains_path, g);
      out.text += "gains written to " + request.gains_path + "\n";
    }
  }
  return out;
}

const bool kRegistered = RegisterDesigner("ismc_event_triggered", DesignIsmc);

}  // namespace
}  // namespace concord::problems
