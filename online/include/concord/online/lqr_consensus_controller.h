#pragma once
// The nominal LQR leader–follower consensus law of Chapter 6, (6.3) with the
// brackets the printed formula lacks (docs/thesis_notes.md) and a formation offset per
// agent:
//
//   û_i = −c K [ Σ_j a_ij ((x_i − δ̄_i) − (x_j − δ̄_j)) + b_i ((x_i − δ̄_i) − x_r) ]
//
// x_i = [p_iᵀ v_iᵀ]ᵀ ∈ ℝ⁴, δ̄_i = [δ_iᵀ 0]ᵀ (robot i tracks p_r + δ_i), K ∈ ℝ^{2×4}
// from the CARE (6.4), (6.7), c ≥ 1/(2 min_i Re λ_i(L + B)) (Zhang, Lewis and
// Das 2011). K and c come from the design side (gains file or in-process).

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "concord/models/graph.h"
#include "concord/models/status.h"

namespace concord::online {

class LqrConsensusController {
 public:
  // Checks and stores the gains, the graph (a_ij > 0: i receives from j),
  // the pinning gains b_i ≥ 0 (size N) and the offsets δ_i (size N; empty
  // for none). Returns kInvalidInput with `message()` on a bad size or value.
  [[nodiscard]] Status Setup(const Eigen::Ref<const Eigen::Matrix<double, 2, 4>>& K, double c,
                             const models::Graph& graph, const Eigen::Ref<const Eigen::VectorXd>& pinning,
                             std::span<const Eigen::Vector2d> offsets = {});

  // û for every agent from positions p, velocities v (size N each) and the
  // leader state x_r = (p_r, v_r). Never throws or allocates; kInvalidInput
  // (and û = 0) on a size mismatch or a non-finite number.
  [[nodiscard]] Status Compute(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                               const Eigen::Vector2d& p_r, const Eigen::Vector2d& v_r,
                               std::span<Eigen::Vector2d> u_nominal) const noexcept;

  int num_agents() const { return n_; }
  const std::string& message() const { return message_; }

 private:
  Eigen::Matrix<double, 2, 4> K_ = Eigen::Matrix<double, 2, 4>::Zero();
  double c_ = 0.0;
  int n_ = 0;
  // Adjacency in compressed rows: neighbours of i are col_[row_[i]..row_[i+1]).
  std::vector<int> row_, col_;
  std::vector<double> weight_;
  Eigen::VectorXd pinning_;
  std::vector<Eigen::Vector2d> offsets_;
  std::string message_;
};

}  // namespace concord::online
