#include "concord/online/lqr_consensus_controller.h"

#include <cmath>

namespace concord::online {

Status LqrConsensusController::Setup(const Eigen::Ref<const Eigen::Matrix<double, 2, 4>>& K, double c,
                                     const models::Graph& graph, const Eigen::Ref<const Eigen::VectorXd>& pinning,
                                     std::span<const Eigen::Vector2d> offsets) {
  n_ = 0;
  const int n = graph.num_agents();
  auto fail = [&](std::string why) {
    message_ = "LqrConsensusController::Setup: " + std::move(why);
    return Status::kInvalidInput;
  };
  if (!K.allFinite()) return fail("K has a non-finite entry");
  if (!(c > 0.0) || !std::isfinite(c)) return fail("coupling gain c must be finite and > 0, got " + std::to_string(c));
  if (pinning.size() != n)
    return fail("expects pinning of size " + std::to_string(n) + ", got " + std::to_string(pinning.size()));
  if (!pinning.allFinite() || (n > 0 && pinning.minCoeff() < 0.0)) return fail("pinning gains must be finite and ≥ 0");
  if (!offsets.empty() && static_cast<int>(offsets.size()) != n)
    return fail("expects " + std::to_string(n) + " offsets, got " + std::to_string(offsets.size()));
  K_ = K;
  c_ = c;
  pinning_ = pinning;
  offsets_.assign(n, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    if (!offsets[i].allFinite()) return fail("offset " + std::to_string(i) + " is not finite");
    offsets_[i] = offsets[i];
  }
  row_.assign(1, 0);
  col_.clear();
  weight_.clear();
  const Eigen::MatrixXd& adj = graph.adjacency();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (adj(i, j) > 0.0) {
        col_.push_back(j);
        weight_.push_back(adj(i, j));
      }
    }
    row_.push_back(static_cast<int>(col_.size()));
  }
  n_ = n;
  message_.clear();
  return Status::kSolved;
}

Status LqrConsensusController::Compute(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                       const Eigen::Vector2d& p_r, const Eigen::Vector2d& v_r,
                                       std::span<Eigen::Vector2d> u) const noexcept {
  const std::size_t n = static_cast<std::size_t>(n_);
  if (p.size() != n || v.size() != n || u.size() != n) {
    for (auto& ui : u) ui.setZero();
    return Status::kInvalidInput;
  }
  bool finite = p_r.allFinite() && v_r.allFinite();
  for (std::size_t i = 0; i < n && finite; ++i) finite = p[i].allFinite() && v[i].allFinite();
  if (!finite) {
    for (auto& ui : u) ui.setZero();
    return Status::kInvalidInput;
  }
  for (int i = 0; i < n_; ++i) {
    // e = Σ_j a_ij ((x_i − δ̄_i) − (x_j − δ̄_j)) + b_i ((x_i − δ̄_i) − x_r)
    Eigen::Vector2d ep = Eigen::Vector2d::Zero(), ev = Eigen::Vector2d::Zero();
    const Eigen::Vector2d pi = p[i] - offsets_[i];
    for (int k = row_[i]; k < row_[i + 1]; ++k) {
      const int j = col_[k];
      ep += weight_[k] * (pi - (p[j] - offsets_[j]));
      ev += weight_[k] * (v[i] - v[j]);
    }
    ep += pinning_[i] * (pi - p_r);
    ev += pinning_[i] * (v[i] - v_r);
    u[i] = -c_ * (K_.leftCols<2>() * ep + K_.rightCols<2>() * ev);  // (6.3)
  }
  return Status::kSolved;
}

}  // namespace concord::online
