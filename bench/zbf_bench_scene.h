#pragma once
// The fixed benchmark scene of issue 6, shared by the ZBF/QP benchmarks:
// N agents on a square grid of spacing 0.3 m with ±0.05 m uniform jitter,
// random velocities |v|∞ ≤ 0.02 m/s, sensing radius 0.75 m, D_s = 0.1 m,
// α = 1 m/s², γ = 0.1, nominal input
//   u_nom,i = mean_{j∈N_i}(p_j − p_i) + 0.5 (g − p_i)/max(1, ‖g − p_i‖) − 2 v_i
// with g the centre of the grid; seeded (std::mt19937_64). Between steps the
// agents move as exact double integrators with the applied input held for
// kStepS (zero-order hold).

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "concord/online/neighbour_grid.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/zbf_qp_controller.h"

namespace concord::bench {

constexpr double kSpacing = 0.3, kJitter = 0.05, kVmax = 0.02, kRadius = 0.75, kStepS = 0.01;

struct Scene {
  std::vector<Eigen::Vector2d> p, v, u_nom;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  online::NeighbourGrid grid;
};

inline Scene MakeScene(int n, std::uint64_t seed) {
  Scene s;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jit(-kJitter, kJitter), vel(-kVmax, kVmax);
  for (int k = 0; k < n; ++k) {
    const int a = k / side, b = k % side;
    s.p.emplace_back(a * kSpacing + jit(rng), b * kSpacing + jit(rng));
    s.v.emplace_back(vel(rng), vel(rng));
  }
  Eigen::Vector2d lo = s.p[0], hi = s.p[0];
  for (const auto& p : s.p) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  s.goal = 0.5 * (lo + hi);
  s.u_nom.resize(n);
  s.grid.Setup(n, kRadius);
  return s;
}

inline void Nominal(Scene& s) {
  s.grid.Build(s.p);
  const int n = static_cast<int>(s.p.size());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int cnt = 0;
    s.grid.ForEachNeighbour(i, kRadius, [&](int j, double) {
      mean += s.p[j] - s.p[i];
      ++cnt;
    });
    if (cnt > 0) mean /= cnt;
    const Eigen::Vector2d g = s.goal - s.p[i];
    s.u_nom[i] = mean + 0.5 * g / std::max(1.0, g.norm()) - 2.0 * s.v[i];
  }
}

inline void Advance(Scene& s, const std::vector<Eigen::Vector2d>& u) {
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    s.p[i] += kStepS * s.v[i] + 0.5 * kStepS * kStepS * u[i];
    s.v[i] += kStepS * u[i];
  }
}

inline online::ZbfQpOptions SceneOptions(int n) {
  online::ZbfQpOptions o;
  o.safety_distance_m = 0.1;
  o.gamma = 0.1;
  o.alpha.assign(n, 1.0);
  o.beta.assign(n, 0.5);
  o.sensing_radius_m = kRadius;
  o.allow_short_radius = true;  // the scene fixes 0.75 m (below the corrected (6.23))
  o.velocity_barrier_gain_per_s = 1.0 / kStepS;
  return o;
}

inline double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[k];
}

// CPU time of the whole process (all threads), seconds: on a shared machine
// it is far less disturbed by other processes than the wall clock.
inline double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

inline double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Writes a QP in the "MMQP-text v1" format of tests/data/README.md.
inline void WriteMmqp(const online::SparseQpProblem& qp, const std::string& path, const std::string& name) {
  std::ofstream out(path);
  out.precision(17);
  out << "# MMQP-text v1  name: " << name << "\n";
  out << "n " << qp.P.rows() << "\nm " << qp.A.rows() << "\nr " << qp.r << "\n";
  int nnz = 0;
  for (int j = 0; j < qp.P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.P, j); it; ++it)
      if (it.row() <= j) ++nnz;
  out << "P " << nnz << "\n";
  for (int j = 0; j < qp.P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.P, j); it; ++it)
      if (it.row() <= j) out << it.row() << " " << j << " " << it.value() << "\n";
  out << "q " << qp.q.size() << "\n";
  for (Eigen::Index i = 0; i < qp.q.size(); ++i) out << qp.q[i] << "\n";
  out << "A " << qp.A.nonZeros() << "\n";
  for (int j = 0; j < qp.A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.A, j); it; ++it)
      out << it.row() << " " << j << " " << it.value() << "\n";
  auto bound = [&](double x) {
    return std::isinf(x) ? (x > 0 ? std::string("inf") : std::string("-inf")) : std::to_string(x);
  };
  out << "l " << qp.l.size() << "\n";
  for (Eigen::Index i = 0; i < qp.l.size(); ++i) {
    if (std::isinf(qp.l[i]))
      out << bound(qp.l[i]) << "\n";
    else
      out << qp.l[i] << "\n";
  }
  out << "u " << qp.u.size() << "\n";
  for (Eigen::Index i = 0; i < qp.u.size(); ++i) {
    if (std::isinf(qp.u[i]))
      out << bound(qp.u[i]) << "\n";
    else
      out << qp.u[i] << "\n";
  }
}

}  // namespace concord::bench
