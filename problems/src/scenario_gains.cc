#include "concord/problems/scenario_gains.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "concord/models/double_integrator.h"
#include "concord/problems/input_error.h"

namespace concord::problems {
namespace {

template <class Result>
const auto& Accepted(const Result& r, const std::string& source, bool from_file) {
  if (r.certified()) return r.gains;
  const std::string what = std::string("gains refused (") + gains::GainsStatusWord(r.status) + "): " + r.message;
  if (from_file) throw InputError::At(r.field.empty() ? source : r.field, "--gains " + source + ": " + what);
  throw std::runtime_error("the in-process design's " + what);
}

}  // namespace

gains::IsmcExpectation IsmcExpectationFor(const Problem& p) {
  gains::IsmcExpectation e;
  e.num_agents = p.num_agents();
  e.state_dim = p.state_dim;
  e.input_dim = p.input_dim;
  e.A = JsonToMatrix(p.model.at("A"));
  e.Ad = JsonToMatrix(p.model.at("Ad"));
  e.B = JsonToMatrix(p.model.at("B"));
  e.D = JsonToMatrix(p.model.at("D"));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p.graph.Laplacian(), Eigen::EigenvaluesOnly);
  for (Eigen::Index i = 1; i < es.eigenvalues().size(); ++i) e.laplacian_eigenvalues.push_back(es.eigenvalues()(i));
  return e;
}

gains::LqrConsensusExpectation LqrConsensusExpectationFor(const Problem& p) {
  gains::LqrConsensusExpectation e;
  e.num_agents = p.num_agents();
  e.state_dim = p.state_dim;
  e.input_dim = p.input_dim;
  e.A = models::PlanarDoubleIntegrator::A();
  e.B = models::PlanarDoubleIntegrator::B();
  if (p.graph.has_leader()) e.eigenvalues = p.graph.PinnedLaplacianEigenvalues();
  return e;
}

gains::IsmcGains LoadIsmcGains(const Problem& p, const std::string& path) {
  return Accepted(gains::ReadIsmcGainsFile(path, IsmcExpectationFor(p)), path, true);
}

gains::LqrConsensusGains LoadLqrConsensusGains(const Problem& p, const std::string& path) {
  return Accepted(gains::ReadLqrConsensusGainsFile(path, LqrConsensusExpectationFor(p)), path, true);
}

gains::IsmcGains ParseIsmcGainsText(const Problem& p, const std::string& text) {
  return Accepted(gains::ParseIsmcGains(text, IsmcExpectationFor(p)), "<text>", true);
}

gains::LqrConsensusGains ParseLqrConsensusGainsText(const Problem& p, const std::string& text) {
  return Accepted(gains::ParseLqrConsensusGains(text, LqrConsensusExpectationFor(p)), "<text>", true);
}

gains::IsmcGains IsmcGainsFromDesign(const Problem& p, const nlohmann::json& designed) {
  return Accepted(gains::ParseIsmcGains(designed.dump(), IsmcExpectationFor(p)), "design", false);
}

gains::LqrConsensusGains LqrConsensusGainsFromDesign(const Problem& p, const nlohmann::json& designed) {
  return Accepted(gains::ParseLqrConsensusGains(designed.dump(), LqrConsensusExpectationFor(p)), "design", false);
}

}  // namespace concord::problems
