#pragma once
// The connected components of a sparse QP (sparse_qp.h): variables are
// linked when a row of A or an off-diagonal entry of P couples them. The QP
// then separates into one independent QP per component (its variables, the
// rows that touch them, its part of P and q), and the whole problem's
// solution is the components' solutions side by side. A ZBF-QP scene of
// several groups that are out of each other's sensing radius is such a
// problem: the centralized QP (6.19)–(6.21) splits into one QP per group.
//
// Rows with no non-zero entry (a constant row, l ≤ 0 ≤ u or an empty
// polyhedron) belong to no component; SolveByComponents() checks them.
// The constant r of the objective goes to the first component.

#include <functional>
#include <vector>

#include "concord/online/sparse_qp.h"

namespace concord::online {

struct SparseQpComponents {
  int count = 0;
  std::vector<int> variable_component;  // per variable: its component
  std::vector<int> row_component;       // per row: its component, −1 for a row with no non-zero
  // Per component: its variables and rows, ascending.
  std::vector<std::vector<int>> variables, rows;
};

// Union–find over the patterns of A and P (sizes as CheckSparseQpProblem()
// requires; not re-checked here). Components are numbered by their smallest
// variable.
SparseQpComponents FindSparseQpComponents(const SparseQpProblem& problem);

// Component c as a QP of its own (variables and rows in ascending order).
SparseQpProblem ExtractSparseQpComponent(const SparseQpProblem& problem, const SparseQpComponents& components, int c);

// Solves each component with `solve` and assembles x, y, the objective and
// the residuals (max over the components) of the whole problem. The status
// is kSolved when every component is solved; otherwise the first
// component's failing status in the order kInvalidInput, kPrimalInfeasible,
// kDualInfeasible, then any other (the others' x and y are still filled).
// A constant row outside [l, u] makes the status kPrimalInfeasible.
SparseQpResult SolveByComponents(const SparseQpProblem& problem, const SparseQpComponents& components,
                                 const std::function<SparseQpResult(const SparseQpProblem&)>& solve);

}  // namespace concord::online
