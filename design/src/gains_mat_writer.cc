#include "concord/design/gains_mat_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "concord/gains/gains_file.h"
#include "concord/mat/mat_file.h"

namespace concord::design {
namespace {

using mat::MatValue;

// A JSON null (an absent matrix) is [] in MAT.
MatValue MatrixOrEmpty(const Eigen::MatrixXd& m) { return m.size() ? MatValue::Matrix(m) : MatValue(); }

MatValue ProvenanceStruct(const gains::Provenance& p) {
  MatValue s = MatValue::Struct();
  s.Add("problem", MatValue::String(p.problem));
  s.Add("problem_source", MatValue::String(p.problem_source));
  s.Add("concord_version", MatValue::String(p.concord_version));
  s.Add("created_utc", MatValue::String(p.created_utc));
  return s;
}

// certificate.margins: `passed`, `worst` (NaN where the JSON says null), and
// the per-block margins as `block_names` (a cell row) and `blocks` (a
// column, NaN where non-finite): the JSON's object of blocks has names that
// are no MATLAB identifiers ("-Phi_a(lambda=4)").
MatValue MarginsStruct(const gains::CertificateCheck& c) {
  MatValue s = MatValue::Struct();
  s.Add("passed", MatValue::Logical(c.passed));
  s.Add("worst", MatValue::Scalar(std::isfinite(c.worst) ? c.worst : std::nan("")));
  std::vector<double> values;
  for (double v : c.margins) values.push_back(std::isfinite(v) ? v : std::nan(""));
  s.Add("block_names", MatValue::Strings(c.names));
  s.Add("blocks", MatValue::Column(values));
  return s;
}

// The header every gains file opens with.
void WriteHeader(mat::MatFileWriter& out, const char* kind, const gains::Provenance& p) {
  out.WriteString("schema", gains::kSchemaName);
  out.WriteString("schema_version", std::to_string(gains::kSchemaMajor) + "." + std::to_string(gains::kSchemaMinor));
  out.WriteString("controller_kind", kind);
  out.WriteStruct("provenance", ProvenanceStruct(p));
}

// L and its eigenvalues (sorted by real part, then imaginary part): real for
// an undirected graph, complex for a directed one.
void WriteGraph(mat::MatFileWriter& out, const models::Graph& graph) {
  out.WriteMatrix("L", graph.Laplacian());
  const Eigen::VectorXcd ev = graph.LaplacianEigenvalues();
  if (graph.directed()) {
    out.Write("L_eigenvalues", MatValue::Complex(ev));
  } else {
    out.WriteMatrix("L_eigenvalues", ev.real());
  }
}

void CheckAgents(const std::string& path, int num_agents, const models::Graph& graph) {
  if (graph.num_agents() != num_agents)
    throw std::invalid_argument("WriteGainsMatFile(" + path + "): a graph of " + std::to_string(graph.num_agents()) +
                                " agents for gains of " + std::to_string(num_agents));
}

}  // namespace

bool IsMatFilePath(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mat";
}

void WriteGainsMatFile(const std::string& path, const gains::IsmcGains& g, const models::Graph& graph) {
  CheckAgents(path, g.num_agents, graph);
  mat::MatFileWriter out(path);
  WriteHeader(out, gains::kIsmcKind, g.provenance);
  MatValue problem = MatValue::Struct();
  problem.Add("num_agents", MatValue::Scalar(g.num_agents));
  problem.Add("state_dim", MatValue::Scalar(g.n()));
  problem.Add("input_dim", MatValue::Scalar(g.m()));
  problem.Add("disturbance_dim", MatValue::Scalar(static_cast<double>(g.D.cols())));
  out.WriteStruct("problem", problem);
  // The gains ((2.10), (2.11), (2.28)).
  out.WriteMatrix("K", g.K);
  out.WriteMatrix("Psi", g.Psi);
  out.WriteMatrix("M", g.M);
  out.WriteScalar("epsilon", g.epsilon);
  out.WriteScalar("tau_max", g.tau_max);
  out.WriteScalar("gamma", g.gamma);
  WriteGraph(out, graph);
  // The certificate, as certificate in the JSON file.
  MatValue plant = MatValue::Struct();
  plant.Add("A", MatrixOrEmpty(g.A)).Add("Ad", MatrixOrEmpty(g.Ad)).Add("B", MatrixOrEmpty(g.B));
  plant.Add("D", MatrixOrEmpty(g.D));
  MatValue variables = MatValue::Struct();
  if (g.condition == gains::Theorem21Condition::kLmi219) {
    variables.Add("Pt", MatrixOrEmpty(g.lmi.Pt)).Add("Qt", MatrixOrEmpty(g.lmi.Qt)).Add("Rt", MatrixOrEmpty(g.lmi.Rt));
    variables.Add("Zt", MatrixOrEmpty(g.lmi.Zt)).Add("Psit", MatrixOrEmpty(g.lmi.Psit));
    variables.Add("F", MatrixOrEmpty(g.lmi.F)).Add("gamma2", MatValue::Scalar(g.lmi.gamma2));
  } else {
    variables.Add("P", MatrixOrEmpty(g.analysis.P)).Add("Q", MatrixOrEmpty(g.analysis.Q));
    variables.Add("R", MatrixOrEmpty(g.analysis.R)).Add("Z", MatrixOrEmpty(g.analysis.Z));
    variables.Add("Psi", MatrixOrEmpty(g.analysis.Psi)).Add("gamma2", MatValue::Scalar(g.analysis.gamma2));
  }
  MatValue cert = MatValue::Struct();
  cert.Add("condition", MatValue::String(gains::ConditionName(g.condition)));
  cert.Add("solver_status", MatValue::String(g.solver_status));
  cert.Add("plant", plant);
  cert.Add("laplacian_eigenvalues", MatValue::Column(g.lambdas));
  cert.Add("variables", variables);
  cert.Add("margins", MarginsStruct(gains::CheckCertificate(g)));
  out.WriteStruct("certificate", cert);
  out.Commit();
}

void WriteGainsMatFile(const std::string& path, const gains::LqrConsensusGains& g, const models::Graph& graph) {
  CheckAgents(path, g.num_agents, graph);
  mat::MatFileWriter out(path);
  WriteHeader(out, gains::kLqrConsensusKind, g.provenance);
  MatValue problem = MatValue::Struct();
  problem.Add("num_agents", MatValue::Scalar(g.num_agents));
  problem.Add("state_dim", MatValue::Scalar(g.n()));
  problem.Add("input_dim", MatValue::Scalar(g.m()));
  out.WriteStruct("problem", problem);
  // The gains of (6.3), (6.7), and the CARE (6.4) solution they come from.
  out.WriteMatrix("K", g.K);
  out.WriteScalar("c", g.c);
  out.WriteMatrix("P", g.P);
  WriteGraph(out, graph);
  Eigen::VectorXd b = graph.pinning();
  if (b.size() == 0) b = Eigen::VectorXd::Zero(graph.num_agents());
  out.WriteMatrix("b", b);
  // The certificate, as certificate in the JSON file.
  MatValue plant = MatValue::Struct();
  plant.Add("A", MatrixOrEmpty(g.A)).Add("B", MatrixOrEmpty(g.B));
  MatValue weights = MatValue::Struct();
  weights.Add("Q", MatrixOrEmpty(g.Q)).Add("R", MatrixOrEmpty(g.R));
  MatValue cert = MatValue::Struct();
  cert.Add("condition", MatValue::String("care_6_4_lemma_6_1"));
  cert.Add("riccati_status", MatValue::String(g.riccati_status));
  cert.Add("P", MatrixOrEmpty(g.P));
  cert.Add("plant", plant);
  cert.Add("weights", weights);
  cert.Add("eigenvalues_L_plus_B", MatValue::Complex(g.eigenvalues));
  cert.Add("margins", MarginsStruct(gains::CheckCertificate(g)));
  out.WriteStruct("certificate", cert);
  out.Commit();
}

}  // namespace concord::design
