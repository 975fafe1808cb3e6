#pragma once
// The leader-follower consensus error over a directed graph with a leader
// (thesis (4.6), (5.6)):
//
//   z_i = Σ_j a_ij (χ_i − χ_j) + b_i (χ_i − γ_r,i)
//       = (d_i + b_i) χ_i − Σ_j a_ij χ_j − b_i γ_r,i,      d_i = Σ_j a_ij
//
// a_ij > 0 when agent i receives from j, b_i > 0 when agent i hears the
// leader (models::Graph's convention). γ_r,i is the leader's output mapped
// by agent i's own constraint transformation (γ_r of (4.6), η_r of (5.6)):
// it may differ between agents when their bounds differ, hence one per agent.
// Stacked over agents, z = (L + B) χ − B γ_r for scalar χ_i. The map is
// linear, so the same functions give ż from (χ̇, γ̇_r) (the first line of
// (4.8)). With a spanning tree rooted at the leader, L + B is nonsingular and
// z = 0 exactly when every χ_i = γ_r,i.
//
// No function here allocates or throws.

#include <Eigen/Core>
#include <span>

#include "concord/models/graph.h"
#include "concord/online/agent_controller.h"

namespace concord::online {

// One in-neighbour's weight a_ij and value χ_j (scalar case).
struct WeightedValue {
  double weight = 0.0;
  double value = 0.0;
};

// z_i (scalar χ), from agent i's local information only.
double LeaderFollowerError(double chi_i, std::span<const WeightedValue> neighbours, double b_i, double gamma_r);

// z_i for vector χ_i ∈ ℝⁿ (n = chi_i.size()): χ_j is read from each
// neighbour message at data[offset … offset + n − 1]. `z` has size n.
void LeaderFollowerError(const Eigen::Ref<const Eigen::VectorXd>& chi_i, std::span<const NeighbourMessage> neighbours,
                         int offset, double b_i, const Eigen::Ref<const Eigen::VectorXd>& gamma_r,
                         Eigen::Ref<Eigen::VectorXd> z);

// Every agent's error at once: `chi` and `gamma_r` are n × N (column i for
// agent i), `z` receives n × N. The pinning gains are graph.pinning() (zero
// when the graph has none). Sizes must agree (checked by assertion only:
// this is the simulator's and the tests' reference, not embedded code).
void NetworkLeaderFollowerErrors(const models::Graph& graph, const Eigen::Ref<const Eigen::MatrixXd>& chi,
                                 const Eigen::Ref<const Eigen::MatrixXd>& gamma_r, Eigen::Ref<Eigen::MatrixXd> z);

}  // namespace concord::online
