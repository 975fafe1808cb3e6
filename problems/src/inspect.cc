#include "concord/problems/inspect.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace concord::problems {

nlohmann::json EigenvaluesToJson(const Eigen::Ref<const Eigen::VectorXcd>& eigenvalues) {
  double scale = 1.0;
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) scale = std::max(scale, std::abs(eigenvalues(i)));
  auto clean = [&](double x) { return std::abs(x) < 1e-12 * scale ? 0.0 : x; };
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
    out.push_back({clean(eigenvalues(i).real()), clean(eigenvalues(i).imag())});
  return out;
}

nlohmann::json InspectProblem(const Problem& p) {
  nlohmann::json j;
  j["name"] = p.name;
  j["source"] = p.source;
  j["chapter"] = p.chapter;
  j["agents"] = p.num_agents();
  j["state_dim"] = p.state_dim;
  j["input_dim"] = p.input_dim;
  j["model_kind"] = p.model_kind;
  j["controller_kind"] = p.controller_kind;
  j["graph_kind"] = p.graph_kind;
  j["directed"] = p.graph.directed();
  j["has_leader"] = p.graph.has_leader();
  j["leader_kind"] = p.leader ? nlohmann::json(p.leader->kind) : nlohmann::json(nullptr);
  j["steps"] = p.time.steps;
  j["step_s"] = p.time.step_s;
  j["horizon_s"] = p.time.horizon_s;
  int edges = 0;
  const Eigen::MatrixXd& a = p.graph.adjacency();
  for (Eigen::Index r = 0; r < a.rows(); ++r)
    for (Eigen::Index c = 0; c < a.cols(); ++c)
      if (a(r, c) > 0) ++edges;
  j["edges"] = p.graph.directed() ? edges : edges / 2;
  j["checks"] = {{"connected", p.graph.IsConnected()},
                 {"strongly_connected", p.graph.IsStronglyConnected()},
                 {"spanning_tree", p.graph.HasSpanningTree()},
                 {"spanning_tree_from_leader", p.graph.HasSpanningTreeFromLeader()}};
  j["laplacian_eigenvalues"] = EigenvaluesToJson(p.graph.LaplacianEigenvalues());
  if (p.graph.has_leader()) j["pinned_laplacian_eigenvalues"] = EigenvaluesToJson(p.graph.PinnedLaplacianEigenvalues());
  return j;
}

namespace {
std::string Eigs(const nlohmann::json& list) {
  std::ostringstream s;
  s << std::setprecision(6);
  for (size_t i = 0; i < list.size(); ++i) {
    const double re = list[i][0].get<double>(), im = list[i][1].get<double>();
    s << (i ? ", " : "") << re;
    if (im != 0.0) s << (im > 0 ? "+" : "-") << std::abs(im) << "i";
  }
  return s.str();
}
std::string YesNo(bool b) { return b ? "yes" : "no"; }
}  // namespace

std::string InspectText(const nlohmann::json& j) {
  std::ostringstream s;
  s << "problem    " << j["name"].get<std::string>() << " (chapter " << j["chapter"].get<int>() << ", "
    << j["source"].get<std::string>() << ")\n";
  s << "agents     " << j["agents"].get<int>() << " × " << j["model_kind"].get<std::string>() << ", state size "
    << j["state_dim"].get<int>() << ", input size " << j["input_dim"].get<int>() << "\n";
  s << "time       " << j["steps"].get<int>() << " steps of " << j["step_s"].get<double>() << " s (horizon "
    << j["horizon_s"].get<double>() << " s)\n";
  s << "controller " << j["controller_kind"].get<std::string>() << "\n";
  s << "graph      " << j["graph_kind"].get<std::string>() << ", "
    << (j["directed"].get<bool>() ? "directed" : "undirected") << ", " << j["edges"].get<int>()
    << " edges, leader: " << (j["has_leader"].get<bool>() ? "yes" : "no") << "\n";
  const auto& c = j["checks"];
  s << "checks     connected " << YesNo(c["connected"]) << ", strongly connected " << YesNo(c["strongly_connected"])
    << ", spanning tree " << YesNo(c["spanning_tree"]) << ", spanning tree from leader "
    << YesNo(c["spanning_tree_from_leader"]) << "\n";
  s << "eig(L)     " << Eigs(j["laplacian_eigenvalues"]) << "\n";
  if (j.contains("pinned_laplacian_eigenvalues")) s << "eig(L+B)   " << Eigs(j["pinned_laplacian_eigenvalues"]) << "\n";
  return s.str();
}

}  // namespace concord::problems
