// Designer of controller kind `lqr_zbf_qp` (Chapter 6, issue 4): the nominal
// LQR consensus gains of (6.3)–(6.8). A, B from the planar double integrator
// (6.1), Q, R from the `design` section ((6.25), (6.26)), the graph and its
// leader pinning from the problem. K = R⁻¹BᵀP from the CARE (6.4), (6.7);
// c = design.coupling_gain when given, else 1 / (2 min_i Re λ_i(L + B))
// (Zhang, Lewis and Das 2011); the certificate re-checks Lemma 6.1 (every
// A − cλ_iBK Hurwitz) and reports its margin.
//
// `concord design PROBLEM --json` prints the report (top-level "K", "c", "P",
// "lemma_6_1": {"hurwitz", "max_real_part"}, "certificate", …); with -o FILE
// the gains file (docs/gains_format.md) is written there, only when its
// certificate re-checks (gains::CheckCertificate: CARE residual, Lemma 6.1,
// c ≥ c_min).

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "concord/design/gains_writer.h"
#include "concord/design/lqr_consensus.h"
#include "concord/gains/gains_file.h"
#include "concord/models/double_integrator.h"
#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario_registry.h"
#include "internal/gains_output.h"

namespace concord::problems {
namespace {

nlohmann::json ComplexVectorJson(const Eigen::VectorXcd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back({{"re", v(i).real()}, {"im", v(i).imag()}});
  return out;
}

DesignOutcome DesignLqrZbfQp(const DesignRequest& request) {
  if (request.problem == nullptr) throw std::invalid_argument("lqr_zbf_qp designer: no problem given");
  const Problem& p = *request.problem;
  if (!request.export_sdpa_path.empty())
    throw InputError("--export-sdpa", "the lqr_zbf_qp design is a Riccati equation, not an SDP", "");
  if (p.state_dim != 4 || p.input_dim != 2)
    throw InputError("model.kind", "lqr_zbf_qp needs the planar double integrator", p.model_kind);
  const Eigen::MatrixXd A = models::PlanarDoubleIntegrator::A();
  const Eigen::MatrixXd B = models::PlanarDoubleIntegrator::B();
  const Eigen::MatrixXd Q = JsonToMatrix(p.design.at("Q"));
  const Eigen::MatrixXd R = JsonToMatrix(p.design.at("R"));
  if (!p.graph.has_leader())
    throw InputError("graph.b", "the LQR consensus design needs a leader (pinning b_i > 0)", "");
  const Eigen::VectorXcd lambda = p.graph.PinnedLaplacianEigenvalues();
  const double min_re = lambda.real().minCoeff();
  if (!(min_re > 0.0))
    throw InputError("graph",
                     "every eigenvalue of L + B needs a positive real part (the leader must reach every agent)",
                     std::to_string(min_re));
  design::LqrConsensusOptions options;
  if (p.design.contains("coupling_gain") && p.design["coupling_gain"].is_number())
    options.coupling_gain_factor = p.design["coupling_gain"].get<double>() * 2.0 * min_re;  // c / c_min
  design::LqrConsensusResult r;
  try {
    r = design::DesignLqrConsensus(A, B, Q, R, p.graph, options);
  } catch (const std::invalid_argument& e) {
    throw InputError("design", e.what(), "");
  }

  DesignOutcome out;
  out.exit_code = ExitCodeFor(r.status);
  nlohmann::json& rep = out.report;
  rep["problem"] = p.name;
  rep["controller_kind"] = "lqr_zbf_qp";
  rep["status"] = std::string(StatusWordDesign(r.status));
  rep["condition"] = "CARE (6.4) with K = R^-1 B^T P (6.7); Lemma 6.1: A - c lambda_i B K Hurwitz";
  rep["K"] = r.K.size() ? MatrixToJson(r.K) : nlohmann::json(nullptr);
  rep["P"] = r.P.size() ? MatrixToJson(r.P) : nlohmann::json(nullptr);
  rep["c"] = FiniteOrNull(r.c);
  rep["c_min"] = FiniteOrNull(r.c_min);
  rep["eigenvalues_L_plus_B"] = ComplexVectorJson(r.eigenvalues);
  nlohmann::json lemma;
  lemma["hurwitz"] = r.lemma_6_1_hurwitz;
  lemma["max_real_part"] = FiniteOrNull(r.lemma_6_1_max_real_part);
  nlohmann::json per = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.lemma_6_1_abscissa.size(); ++i) per.push_back(r.lemma_6_1_abscissa(i));
  lemma["spectral_abscissa_per_eigenvalue"] = per;
  rep["lemma_6_1"] = lemma;
  rep["riccati"] = {{"status", std::string(StatusWordRiccati(r.riccati.status))},
                    {"rel_residual", FiniteOrNull(r.riccati.rel_residual)},
                    {"accuracy_estimate", FiniteOrNull(r.riccati.accuracy_estimate)},
                    {"closed_loop_spectral_abscissa", FiniteOrNull(r.riccati.closed_loop_spectral_abscissa)},
                    {"solve_time_s", r.riccati.solve_time_s},
                    {"method", r.riccati.method}};
  if (p.design.contains("thesis_K") && !p.design["thesis_K"].is_null() && r.K.size()) {
    const Eigen::MatrixXd Kt = JsonToMatrix(p.design["thesis_K"]);
    if (Kt.rows() == r.K.rows() && Kt.cols() == r.K.cols())
      rep["thesis_K_max_abs_difference"] = (r.K - Kt).cwiseAbs().maxCoeff();
  }
  rep["message"] = r.message;

  char line[400];
  std::snprintf(line, sizeof line, "lqr_zbf_qp design of %s: %s\n", p.name.c_str(), r.Summary().c_str());
  out.text = line;

  if (r.status == Status::kSolved) {
    gains::LqrConsensusGains g;
    g.provenance = design::MakeProvenance(p.name, p.source);
    g.num_agents = p.num_agents();
    g.K = r.K;
    g.c = r.c;
    g.P = r.P;
    g.A = A;
    g.B = B;
    g.Q = Q;
    g.R = R;
    g.eigenvalues = r.eigenvalues;
    g.riccati_status = std::string(StatusWordRiccati(r.riccati.status));
    const gains::CertificateCheck check = gains::CheckCertificate(g);
    rep["certificate"] = {
        {"passed", check.passed}, {"worst_margin", FiniteOrNull(check.worst)}, {"message", check.message}};
    if (check.passed) {
      out.gains = nlohmann::json::parse(gains::FormatGains(g));
      if (!request.gains_path.empty()) {
        internal::WriteDesignedGains(request.gains_path, g, p.graph);
        out.text += "gains written to " + request.gains_path + "\n";
      }
    } else {
      out.exit_code = 1;
      out.text += "no gains file: the certificate does not hold (" + check.message + ")\n";
    }
  }
  return out;
}

const bool kRegistered = RegisterDesigner("lqr_zbf_qp", DesignLqrZbfQp);

}  // namespace
}  // namespace concord::problems
