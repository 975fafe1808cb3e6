#include "support/stacked_qp2d.h"

#include <cmath>
#include <limits>
#include <random>

#include "concord/online/dense_qp2d.h"

namespace concord::testing {

StackedQp2d MakeStackedQp2d(std::uint64_t seed, int agents, int rows_per_agent, bool scaled_normals) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  StackedQp2d out;
  online::SparseQpProblem& p = out.qp;
  p.P.resize(2 * agents, 2 * agents);
  p.P.setIdentity();
  p.q.resize(2 * agents);
  std::vector<Eigen::Triplet<double>> ta;
  std::vector<double> l, u;
  int row = 0;
  const Eigen::Vector2d box(1.0, 1.5);
  for (int i = 0; i < agents; ++i) {
    const double ux = 4 * u01(rng) - 2;
    const double uy = 4 * u01(rng) - 2;
    const Eigen::Vector2d un(ux, uy);
    std::vector<Eigen::Vector2d> a;
    std::vector<double> bb;
    for (int k = 0; k < rows_per_agent; ++k) {
      const double ang = 2 * M_PI * u01(rng);
      const double length = scaled_normals ? 0.5 + u01(rng) : 1.0;
      a.emplace_back(length * std::cos(ang), length * std::sin(ang));
      bb.push_back(1.2 * u01(rng));  // contains the origin: feasible
      ta.emplace_back(row, 2 * i, a.back().x());
      ta.emplace_back(row, 2 * i + 1, a.back().y());
      l.push_back(-std::numeric_limits<double>::infinity());
      u.push_back(bb.back());
      ++row;
    }
    for (int c = 0; c < 2; ++c) {
      ta.emplace_back(row++, 2 * i + c, 1.0);
      l.push_back(-box[c]);
      u.push_back(box[c]);
    }
    p.q.segment<2>(2 * i) = -un;
    const online::DenseQp2dResult r = online::SolveDenseQp2d(un, a, bb, box);
    out.dense_solved = out.dense_solved && r.status == Status::kSolved;
    out.dense.push_back(r.u);
  }
  p.A.resize(row, 2 * agents);
  p.A.setFromTriplets(ta.begin(), ta.end());
  p.l = Eigen::Map<Eigen::VectorXd>(l.data(), row);
  p.u = Eigen::Map<Eigen::VectorXd>(u.data(), row);
  return out;
}

}  // namespace concord::testing
