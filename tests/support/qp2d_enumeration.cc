#include "support/qp2d_enumeration.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace concord::testing {
namespace {

// All half-planes including the four box sides.
void AllRows(const Qp2dInstance& q, double shift, std::vector<Eigen::Vector2d>& n, std::vector<double>& c) {
  n = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  c = {q.box.x(), q.box.x(), q.box.y(), q.box.y()};
  for (std::size_t k = 0; k < q.a.size(); ++k) {
    n.push_back(q.a[k]);
    c.push_back(q.b[k] + shift * q.a[k].norm());
  }
}

bool Feasible(const std::vector<Eigen::Vector2d>& n, const std::vector<double>& c, const Eigen::Vector2d& x,
              double tol) {
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (n[k].dot(x) - c[k] > tol * (1.0 + std::abs(c[k]) + n[k].norm() * x.norm())) return false;
  }
  return true;
}

}  // namespace

std::optional<Eigen::Vector2d> EnumerateQp2d(const Qp2dInstance& q, double shift, double tol) {
  std::vector<Eigen::Vector2d> n;
  std::vector<double> c;
  AllRows(q, shift, n, c);
  std::optional<Eigen::Vector2d> best;
  double best_f = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector2d& x) {
    if (!x.allFinite() || !Feasible(n, c, x, tol)) return;
    const double f = 0.5 * (x - q.u_nom).squaredNorm();
    if (f < best_f) best_f = f, best = x;
  };
  consider(q.u_nom);
  for (std::size_t i = 0; i < n.size(); ++i) {
    consider(q.u_nom - ((n[i].dot(q.u_nom) - c[i]) / n[i].squaredNorm()) * n[i]);
    for (std::size_t j = i + 1; j < n.size(); ++j) {
      Eigen::Matrix2d M;
      M.row(0) = n[i].transpose();
      M.row(1) = n[j].transpose();
      if (std::abs(M.determinant()) < 1e-12 * n[i].norm() * n[j].norm()) continue;
      consider(M.partialPivLu().solve(Eigen::Vector2d(c[i], c[j])));
    }
  }
  return best;
}

double EnumerateQp2dMinimalSlack(const Qp2dInstance& q) {
  struct Row {
    Eigen::Vector3d g;
    double h;
  };
  std::vector<Row> rows = {
      {{1, 0, 0}, q.box.x()}, {{-1, 0, 0}, q.box.x()}, {{0, 1, 0}, q.box.y()}, {{0, -1, 0}, q.box.y()}};
  for (std::size_t k = 0; k < q.a.size(); ++k) {
    const double nk = q.a[k].norm();
    rows.push_back({{q.a[k].x() / nk, q.a[k].y() / nk, -1.0}, q.b[k] / nk});
  }
  double best = std::numeric_limits<double>::infinity();
  const std::size_t r = rows.size();
  for (std::size_t i = 0; i < r; ++i)
    for (std::size_t j = i + 1; j < r; ++j)
      for (std::size_t k = j + 1; k < r; ++k) {
        Eigen::Matrix3d M;
        M << rows[i].g.transpose(), rows[j].g.transpose(), rows[k].g.transpose();
        if (std::abs(M.determinant()) < 1e-12) continue;
        const Eigen::Vector3d z = M.partialPivLu().solve(Eigen::Vector3d(rows[i].h, rows[j].h, rows[k].h));
        bool ok = true;
        for (const Row& row : rows) ok = ok && row.g.dot(z) <= row.h + 1e-11;
        if (ok) best = std::min(best, z.z());
      }
  return best;
}

}  // namespace concord::testing
