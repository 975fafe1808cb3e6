#pragma once
// N independent per-agent 2-D QPs (the shape of (6.24): ½‖u − û‖², random
// half-planes that contain the origin, a box) stacked into one sparse QP with
// P = I, each agent's rows on its own two columns — and each agent's exact
// answer from the dense 2-D solver (dense_qp2d.h), the reference the sparse
// solvers must reproduce. Shared by sparse_qp_test.cc and projection_qp_test.cc.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "concord/online/sparse_qp.h"

namespace concord::testing {

struct StackedQp2d {
  online::SparseQpProblem qp;
  std::vector<Eigen::Vector2d> dense;  // per agent: SolveDenseQp2d's answer (kSolved for every agent)
  bool dense_solved = true;
};

// Nominal inputs uniform on [−2, 2]², box (1, 1.5), `rows_per_agent`
// half-planes with random directions, b uniform on [0, 1.2]; normals of unit
// length, or of random length in [0.5, 1.5] when `scaled_normals`.
StackedQp2d MakeStackedQp2d(std::uint64_t seed, int agents, int rows_per_agent, bool scaled_normals);

}  // namespace concord::testing
