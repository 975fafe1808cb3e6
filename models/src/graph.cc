#include "concord/models/graph.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace concord::models {
namespace {

void CheckCount(int num_agents) {
  if (num_agents < 0) {
    throw std::invalid_argument("Graph: num_agents must be >= 0, got " + std::to_string(num_agents));
  }
}

}  // namespace

Graph::Graph(int num_agents, bool directed) : directed_(directed) {
  CheckCount(num_agents);
  adjacency_ = Eigen::MatrixXd::Zero(num_agents, num_agents);
  pinning_ = Eigen::VectorXd::Zero(num_agents);
}

Graph Graph::FromEdges(int num_agents, const std::vector<Edge>& edges, bool directed) {
  Graph g(num_agents, directed);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    const std::string where = "Graph: edge " + std::to_string(k) + " (" + std::to_string(e.from) + " -> " +
                              std::to_string(e.to) + ")";
    if (e.from < 0 || e.from >= num_agents || e.to < 0 || e.to >= num_agents) {
      throw std::invalid_argument(where + ": agent index must be in [0, " + std::to_string(num_agents) + ")");
    }
    if (e.from == e.to) throw std::invalid_argument(where + ": self-loops are not allowed");
    if (!std::isfinite(e.weight) || e.weight <= 0.0) {
      throw std::invalid_argument(where + ": weight must be finite and > 0, got " + std::to_string(e.weight));
    }
    if (g.adjacency_(e.to, e.from) != 0.0) throw std::invalid_argument(where + ": repeated edge");
    g.adjacency_(e.to, e.from) = e.weight;
    if (!directed) g.adjacency_(e.from, e.to) = e.weight;
  }
  return g;
}

Graph Graph::FromAdjacency(const Eigen::Ref<const Eigen::MatrixXd>& adjacency, bool directed) {
  if (adjacency.rows() != adjacency.cols()) {
    throw std::invalid_argument("Graph: expects a square adjacency matrix, got " + std::to_string(adjacency.rows()) +
                                "x" + std::to_string(adjacency.cols()));
  }
  const Eigen::Index n = adjacency.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double a = adjacency(i, j);
      const std::string where = "Graph: adjacency(" + std::to_string(i) + "," + std::to_string(j) + ") = " +
                                std::to_string(a);
      if (!std::isfinite(a) || a < 0.0) throw std::invalid_argument(where + ": must be finite and >= 0");
      if (i == j && a != 0.0) throw std::invalid_argument(where + ": the diagonal must be 0 (no self-loops)");
      if (!directed && a != adjacency(j, i)) {
        throw std::invalid_argument(where + ": an undirected graph needs a symmetric adjacency matrix");
      }
    }
  }
  Graph g(static_cast<int>(n), directed);
  g.adjacency_ = adjacency;
  return g;
}

void Graph::SetPinning(const Eigen::Ref<const Eigen::VectorXd>& pinning) {
  if (pinning.size() != adjacency_.rows()) {
    throw std::invalid_argument("Graph: expects pinning of size " + std::to_string(adjacency_.rows()) + ", got " +
                                std::to_string(pinning.size()));
  }
  for (Eigen::Index i = 0; i < pinning.size(); ++i) {
    if (!std::isfinite(pinning[i]) || pinning[i] < 0.0) {
      throw std::invalid_argument("Graph: pinning[" + std::to_string(i) + "] = " + std::to_string(pinning[i]) +
                                  ": must be finite and >= 0");
    }
  }
  pinning_ = pinning;
}

Eigen::VectorXd Graph::InDegree() const { return adjacency_.rowwise().sum(); }

Eigen::MatrixXd Graph::Laplacian() const {
  Eigen::MatrixXd L = -adjacency_;
  L.diagonal() += InDegree();
  return L;
}

Eigen::MatrixXd Graph::PinningMatrix() const { return pinning_.asDiagonal(); }

Eigen::MatrixXd Graph::PinnedLaplacian() const { return Laplacian() + PinningMatrix(); }

Eigen::VectorXcd SortedEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& matrix) {
  const Eigen::Index n = matrix.rows();
  Eigen::VectorXcd values(n);
  if (n == 0) return values;
  if (matrix.isApprox(matrix.transpose(), 0.0)) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(matrix, Eigen::EigenvaluesOnly);
    values = solver.eigenvalues().cast<std::complex<double>>();
  } else {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(matrix, false);
    values = solver.eigenvalues();
  }
  std::sort(values.data(), values.data() + n, [](const std::complex<double>& a, const std::complex<double>& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return values;
}

Eigen::VectorXcd Graph::LaplacianEigenvalues() const { return SortedEigenvalues(Laplacian()); }

Eigen::VectorXcd Graph::PinnedLaplacianEigenvalues() const { return SortedEigenvalues(PinnedLaplacian()); }

std::vector<bool> Graph::Reachable(const std::vector<int>& roots) const {
  const int n = num_agents();
  std::vector<bool> seen(n, false);
  std::vector<int> stack;
  for (int r : roots) {
    if (!seen[r]) {
      seen[r] = true;
      stack.push_back(r);
    }
  }
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    for (int i = 0; i < n; ++i) {
      if (adjacency_(i, j) > 0.0 && !seen[i]) {  // edge j → i
        seen[i] = true;
        stack.push_back(i);
      }
    }
  }
  return seen;
}

bool Graph::IsConnected() const {
  if (num_agents() <= 1) return true;
  Graph undirected = *this;
  undirected.adjacency_ = adjacency_ + adjacency_.transpose();
  const auto seen = undirected.Reachable({0});
  return std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
}

bool Graph::IsStronglyConnected() const {
  if (num_agents() <= 1) return true;
  const auto forward = Reachable({0});
  if (!std::all_of(forward.begin(), forward.end(), [](bool b) { return b; })) return false;
  Graph reversed = *this;
  reversed.adjacency_ = adjacency_.transpose();
  const auto backward = reversed.Reachable({0});
  return std::all_of(backward.begin(), backward.end(), [](bool b) { return b; });
}

bool Graph::HasSpanningTree() const {
  const int n = num_agents();
  if (n <= 1) return true;
  for (int r = 0; r < n; ++r) {
    const auto seen = Reachable({r});
    if (std::all_of(seen.begin(), seen.end(), [](bool b) { return b; })) return true;
  }
  return false;
}

bool Graph::HasSpanningTreeFromLeader() const {
  if (!has_leader()) return false;
  std::vector<int> roots;
  for (int i = 0; i < num_agents(); ++i) {
    if (pinning_[i] > 0.0) roots.push_back(i);
  }
  const auto seen = Reachable(roots);
  return std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
}

Graph MakeRing(int num_agents, bool directed) {
  CheckCount(num_agents);
  std::vector<Edge> edges;
  if (num_agents >= 2) {
    const int last = (num_agents == 2 && !directed) ? 1 : num_agents;
    for (int i = 0; i < last; ++i) edges.push_back({i, (i + 1) % num_agents, 1.0});
  }
  return Graph::FromEdges(num_agents, edges, directed);
}

Graph MakeComplete(int num_agents, bool directed) {
  CheckCount(num_agents);
  std::vector<Edge> edges;
  for (int i = 0; i < num_agents; ++i) {
    for (int j = 0; j < num_agents; ++j) {
      if (i == j || (!directed && j < i)) continue;
      edges.push_back({i, j, 1.0});
    }
  }
  return Graph::FromEdges(num_agents, edges, directed);
}

Graph MakePath(int num_agents, bool directed) {
  CheckCount(num_agents);
  std::vector<Edge> edges;
  for (int i = 0; i + 1 < num_agents; ++i) edges.push_back({i, i + 1, 1.0});
  return Graph::FromEdges(num_agents, edges, directed);
}

Graph MakeStar(int num_agents, int centre, bool directed) {
  CheckCount(num_agents);
  if (num_agents > 0 && (centre < 0 || centre >= num_agents)) {
    throw std::invalid_argument("MakeStar: centre must be in [0, " + std::to_string(num_agents) + "), got " +
                                std::to_string(centre));
  }
  std::vector<Edge> edges;
  for (int i = 0; i < num_agents; ++i) {
    if (i != centre) edges.push_back({centre, i, 1.0});
  }
  return Graph::FromEdges(num_agents, edges, directed);
}

Graph MakeRandomGeometric(int num_agents, double radius, std::uint64_t seed, Eigen::MatrixXd* positions) {
  CheckCount(num_agents);
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw std::invalid_argument("MakeRandomGeometric: radius must be finite and > 0, got " + std::to_string(radius));
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd p(num_agents, 2);
  for (int i = 0; i < num_agents; ++i) {
    p(i, 0) = unit(rng);
    p(i, 1) = unit(rng);
  }
  std::vector<Edge> edges;
  for (int i = 0; i < num_agents; ++i) {
    for (int j = i + 1; j < num_agents; ++j) {
      if ((p.row(i) - p.row(j)).norm() <= radius) edges.push_back({i, j, 1.0});
    }
  }
  if (positions != nullptr) *positions = p;
  return Graph::FromEdges(num_agents, edges, false);
}

}  // namespace concord::models
