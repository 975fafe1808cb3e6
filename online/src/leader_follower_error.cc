#include "concord/online/leader_follower_error.h"

#include <cassert>

namespace concord::online {

double LeaderFollowerError(double chi_i, std::span<const WeightedValue> neighbours, double b_i, double gamma_r) {
  double z = 0.0;
  for (const WeightedValue& n : neighbours) z += n.weight * (chi_i - n.value);  // (4.6)
  if (b_i != 0.0) z += b_i * (chi_i - gamma_r);
  return z;
}

void LeaderFollowerError(const Eigen::Ref<const Eigen::VectorXd>& chi_i, std::span<const NeighbourMessage> neighbours,
                         int offset, double b_i, const Eigen::Ref<const Eigen::VectorXd>& gamma_r,
                         Eigen::Ref<Eigen::VectorXd> z) {
  const Eigen::Index n = chi_i.size();
  z.setZero();
  for (const NeighbourMessage& m : neighbours) {
    for (Eigen::Index k = 0; k < n; ++k) z[k] += m.weight * (chi_i[k] - m.data[offset + k]);  // (5.6)
  }
  if (b_i != 0.0) {
    for (Eigen::Index k = 0; k < n; ++k) z[k] += b_i * (chi_i[k] - gamma_r[k]);
  }
}

void NetworkLeaderFollowerErrors(const models::Graph& graph, const Eigen::Ref<const Eigen::MatrixXd>& chi,
                                 const Eigen::Ref<const Eigen::MatrixXd>& gamma_r, Eigen::Ref<Eigen::MatrixXd> z) {
  const int num = graph.num_agents();
  assert(chi.cols() == num && gamma_r.cols() == num && z.cols() == num);
  assert(gamma_r.rows() == chi.rows() && z.rows() == chi.rows());
  const Eigen::MatrixXd& a = graph.adjacency();
  const Eigen::VectorXd& b = graph.pinning();
  for (int i = 0; i < num; ++i) {
    z.col(i).setZero();
    for (int j = 0; j < num; ++j) {
      if (a(i, j) != 0.0) z.col(i) += a(i, j) * (chi.col(i) - chi.col(j));
    }
    const double bi = b.size() == num ? b[i] : 0.0;
    if (bi != 0.0) z.col(i) += bi * (chi.col(i) - gamma_r.col(i));
  }
}

}  // namespace concord::online
