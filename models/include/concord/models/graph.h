#pragma once
// Communication graphs of a multi-agent system.
//
// Convention (the thesis' throughout): a_ij > 0 when agent i receives
// information from agent j, i.e. the edge j → i. The in-degree is
// d_i = Σ_j a_ij, the Laplacian L = D − A, and leader pinning is
// B = diag(b_1, …, b_N) with b_i > 0 when agent i hears the leader.
// Agents are numbered from 0.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace concord::models {

// One edge: information flows from `from` to `to` (a_{to,from} = weight).
struct Edge {
  int from = 0;
  int to = 0;
  double weight = 1.0;
};

class Graph {
 public:
  // An empty graph on `num_agents` agents.
  explicit Graph(int num_agents = 0, bool directed = false);

  // Builds a graph from an edge list. For an undirected graph each edge is
  // stored both ways. Throws std::invalid_argument for an index outside
  // [0, num_agents), a self-loop, a weight that is not finite and > 0, or a
  // repeated edge.
  static Graph FromEdges(int num_agents, const std::vector<Edge>& edges, bool directed);

  // From an adjacency matrix (N×N, non-negative, zero diagonal, finite). An
  // undirected graph must have a symmetric matrix. Throws std::invalid_argument.
  static Graph FromAdjacency(const Eigen::Ref<const Eigen::MatrixXd>& adjacency, bool directed);

  int num_agents() const { return static_cast<int>(adjacency_.rows()); }
  bool directed() const { return directed_; }
  const Eigen::MatrixXd& adjacency() const { return adjacency_; }

  // Leader pinning gains b_i ≥ 0 (size N). Throws std::invalid_argument.
  void SetPinning(const Eigen::Ref<const Eigen::VectorXd>& pinning);
  const Eigen::VectorXd& pinning() const { return pinning_; }
  bool has_leader() const { return pinning_.size() > 0 && pinning_.maxCoeff() > 0.0; }

  Eigen::VectorXd InDegree() const;            // d_i = Σ_j a_ij
  Eigen::MatrixXd Laplacian() const;           // L = D − A
  Eigen::MatrixXd PinningMatrix() const;       // B = diag(b_i); zero without a leader
  Eigen::MatrixXd PinnedLaplacian() const;     // L + B

  // Eigenvalues of L and of L + B, sorted by real part, then imaginary part.
  // Symmetric matrices use a self-adjoint solver (imaginary parts exactly 0).
  Eigen::VectorXcd LaplacianEigenvalues() const;
  Eigen::VectorXcd PinnedLaplacianEigenvalues() const;

  // The underlying undirected graph is connected (for an undirected graph:
  // connected; for a digraph: weakly connected). A graph of 0 or 1 agents is
  // connected.
  bool IsConnected() const;
  // Every agent reaches every other along directed edges.
  bool IsStronglyConnected() const;
  // Some agent reaches all others along directed edges (a directed spanning tree).
  bool HasSpanningTree() const;
  // The graph augmented with the leader (edges leader → i for b_i > 0) has a
  // spanning tree rooted at the leader. False without a leader.
  bool HasSpanningTreeFromLeader() const;

 private:
  // Agents reachable from `roots` along edges j → i.
  std::vector<bool> Reachable(const std::vector<int>& roots) const;

  bool directed_ = false;
  Eigen::MatrixXd adjacency_;
  Eigen::VectorXd pinning_;
};

// Sorts eigenvalues by real part, then imaginary part (the order every
// Concord output uses).
Eigen::VectorXcd SortedEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& matrix);

// ---- generators ---------------------------------------------------------
// Ring 0–1–…–(N−1)–0. Directed: i → i+1 (mod N).
Graph MakeRing(int num_agents, bool directed = false);
// Every pair, both ways (directed: both directed edges i → j and j → i).
Graph MakeComplete(int num_agents, bool directed = false);
// Path 0–1–…–(N−1). Directed: i → i+1.
Graph MakePath(int num_agents, bool directed = false);
// Star around `centre`. Directed: centre → i.
Graph MakeStar(int num_agents, int centre = 0, bool directed = false);
// Random geometric graph: N points uniform in the unit square (seeded),
// undirected edge when the distance ≤ radius. `positions`, when given,
// receives the N×2 points.
Graph MakeRandomGeometric(int num_agents, double radius, std::uint64_t seed,
                          Eigen::MatrixXd* positions = nullptr);

}  // namespace concord::models
