#pragma once
// The brute-force reference for the per-agent QP (6.24) solver
// (online/dense_qp2d.h), shared by its test and its fuzz target: in two
// variables an optimum is u_nom, the projection onto one line, or the
// intersection of two lines; the box sides count as lines. The reference
// keeps the feasible candidate with the smallest objective. Plain Eigen, no
// GoogleTest, so the fuzz build compiles it too.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace concord::testing {

struct Qp2dInstance {
  Eigen::Vector2d u_nom;
  Eigen::Vector2d box;
  std::vector<Eigen::Vector2d> a;
  std::vector<double> b;
};

// The optimum over the half-planes shifted outwards by `shift` per unit
// normal (negative: tightened), feasibility to the relative tolerance `tol`;
// nothing when no candidate is feasible. O(m³).
std::optional<Eigen::Vector2d> EnumerateQp2d(const Qp2dInstance& q, double shift, double tol);

// The smallest uniform slack s with a point of the box satisfying
// â_kᵀu ≤ b̂_k + s: an LP in (u, s) whose optimum is a vertex (three active
// constraints among the shifted half-planes and the box sides). O(m⁴).
double EnumerateQp2dMinimalSlack(const Qp2dInstance& q);

}  // namespace concord::testing
