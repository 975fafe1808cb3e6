// The per-agent QP (6.24) solver (online/dense_qp2d.h) against brute-force
// enumeration of active sets (tests/support/qp2d_enumeration.h). The input
// bytes are decoded onto a grid (u_nom in [−3, 3]², box sides in
// [0.05, 2.5], up to 16 half-planes with normals of length 0.05…3 at 1/256
// turns and offsets in [−0.7, 1.6] per unit normal), so degenerate instances
// (parallel, coincident, exactly touching rows) come up often. Properties,
// with the reference computed on the rows tightened and relaxed by 1e-9 so
// that rounding at a touching row is no finding:
//   solved  ⇒ the relaxed set is non-empty, the point is feasible, and its
//             objective lies between the relaxed and the tightened optimum;
//   infeasible ⇒ the tightened set is empty, and the fallback stays in the box;
//   never invalid input, never a non-finite point;
//   a hint (two more bytes: row indices, out of range allowed) changes
//   nothing but the path: the same status, and the same point to 1e-9.

#include <cmath>
#include <vector>

#include "concord/online/dense_qp2d.h"
#include "fuzz_target.h"
#include "support/qp2d_enumeration.h"

namespace {

struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  double Unit() {  // [0, 1] in 1/255 steps; 0 when the input is used up
    if (n == 0) return 0.0;
    --n;
    return *p++ / 255.0;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  concord::testing::Qp2dInstance q;
  q.u_nom = {6 * in.Unit() - 3, 6 * in.Unit() - 3};
  q.box = {0.05 + 2.45 * in.Unit(), 0.05 + 2.45 * in.Unit()};
  const int m = static_cast<int>(std::lround(16 * in.Unit()));
  for (int k = 0; k < m; ++k) {
    const double angle = 2 * M_PI * in.Unit(), length = 0.05 + 2.95 * in.Unit(), offset = 2.3 * in.Unit() - 0.7;
    q.a.emplace_back(length * std::cos(angle), length * std::sin(angle));
    q.b.push_back(length * offset);
  }
  const concord::online::DenseQp2dResult r = concord::online::SolveDenseQp2d(q.u_nom, q.a, q.b, q.box);
  FUZZ_CHECK(r.status != concord::Status::kInvalidInput, "valid data");
  FUZZ_CHECK(r.u.allFinite(), "a finite point");
  {
    std::vector<double> ax, ay;
    for (const Eigen::Vector2d& a : q.a) ax.push_back(a.x()), ay.push_back(a.y());
    concord::online::DenseQp2dHint hint;
    hint.count = 2;
    for (int h = 0; h < 2; ++h) hint.row[h] = static_cast<int>(std::lround((m + 2) * in.Unit())) - 1;
    const concord::online::DenseQp2dResult rh = concord::online::SolveDenseQp2d(
        q.u_nom, concord::online::HalfPlanes(ax, ay, q.b), q.box, hint, concord::online::DenseQp2dOptions{});
    FUZZ_CHECK(rh.status == r.status, "a hint keeps the status");
    if (r.status == concord::Status::kSolved)
      FUZZ_CHECK((rh.u - r.u).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + q.u_nom.norm()), "a hint keeps the point");
  }
  constexpr double kShift = 1e-9;
  const auto loose = concord::testing::EnumerateQp2d(q, kShift, 1e-12);
  const auto tight = concord::testing::EnumerateQp2d(q, -kShift, 1e-12);
  const double scale = 1.0 + q.u_nom.norm();
  auto f = [&](const Eigen::Vector2d& u) { return 0.5 * (u - q.u_nom).squaredNorm(); };
  if (r.status == concord::Status::kSolved) {
    FUZZ_CHECK(loose.has_value(), "solved, but even the relaxed rows have no common point");
    FUZZ_CHECK(r.max_violation <= 1e-9 * scale, "the solved point is feasible");
    FUZZ_CHECK(f(r.u) >= f(*loose) - 1e-9 * scale * scale, "no better than the relaxed optimum");
    if (tight) FUZZ_CHECK(f(r.u) <= f(*tight) + 1e-9 * scale * scale, "no worse than the tightened optimum");
  } else {
    FUZZ_CHECK(r.status == concord::Status::kPrimalInfeasible && r.fell_back, "infeasible is the fallback");
    FUZZ_CHECK(!tight.has_value(), "fell back, but the tightened rows have a common point");
    FUZZ_CHECK(std::abs(r.u.x()) <= q.box.x() * (1 + 1e-12) && std::abs(r.u.y()) <= q.box.y() * (1 + 1e-12),
               "the fallback keeps the box");
  }
  return 0;
}
