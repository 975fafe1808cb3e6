#include "concord/online/sparse_qp_components.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace concord::online {
namespace {

using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

int Find(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

void Unite(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a), b = Find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// Rank of a failing status when components disagree (lower: reported first).
int FailureRank(Status s) {
  switch (s) {
    case Status::kInvalidInput:
      return 0;
    case Status::kPrimalInfeasible:
      return 1;
    case Status::kDualInfeasible:
      return 2;
    default:
      return 3;
  }
}

}  // namespace

SparseQpComponents FindSparseQpComponents(const SparseQpProblem& pr) {
  const int n = static_cast<int>(pr.P.rows());
  const int m = static_cast<int>(pr.A.rows());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int j = 0; j < pr.P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(pr.P, j); it; ++it)
      if (it.value() != 0.0) Unite(parent, static_cast<int>(it.row()), j);
  const RowMajorSparse A = pr.A;
  std::vector<int> first(m, -1);  // a variable of each row
  for (int r = 0; r < m; ++r)
    for (RowMajorSparse::InnerIterator it(A, r); it; ++it) {
      if (it.value() == 0.0) continue;
      const int c = static_cast<int>(it.col());
      if (first[r] < 0) {
        first[r] = c;
      } else {
        Unite(parent, first[r], c);
      }
    }
  SparseQpComponents out;
  out.variable_component.assign(n, -1);
  std::vector<int> label(n, -1);
  for (int v = 0; v < n; ++v) {
    const int root = Find(parent, v);  // the root is the component's smallest variable
    if (label[root] < 0) {
      label[root] = out.count++;
      out.variables.emplace_back();
      out.rows.emplace_back();
    }
    out.variable_component[v] = label[root];
    out.variables[label[root]].push_back(v);
  }
  out.row_component.assign(m, -1);
  for (int r = 0; r < m; ++r) {
    if (first[r] < 0) continue;
    const int c = out.variable_component[first[r]];
    out.row_component[r] = c;
    out.rows[c].push_back(r);
  }
  return out;
}

SparseQpProblem ExtractSparseQpComponent(const SparseQpProblem& pr, const SparseQpComponents& comp, int c) {
  const std::vector<int>& vars = comp.variables[c];
  const std::vector<int>& rows = comp.rows[c];
  const int nc = static_cast<int>(vars.size()), mc = static_cast<int>(rows.size());
  std::vector<int> local(pr.P.rows(), -1);
  for (int k = 0; k < nc; ++k) local[vars[k]] = k;
  SparseQpProblem out;
  std::vector<Eigen::Triplet<double>> tp, ta;
  for (const int j : vars)
    for (Eigen::SparseMatrix<double>::InnerIterator it(pr.P, j); it; ++it)
      if (local[it.row()] >= 0) tp.emplace_back(local[it.row()], local[j], it.value());
  out.P.resize(nc, nc);
  out.P.setFromTriplets(tp.begin(), tp.end());
  out.q.resize(nc);
  for (int k = 0; k < nc; ++k) out.q[k] = pr.q[vars[k]];
  out.r = c == 0 ? pr.r : 0.0;
  const RowMajorSparse A = pr.A;
  out.l.resize(mc);
  out.u.resize(mc);
  for (int k = 0; k < mc; ++k) {
    for (RowMajorSparse::InnerIterator it(A, rows[k]); it; ++it)
      if (it.value() != 0.0) ta.emplace_back(k, local[it.col()], it.value());
    out.l[k] = pr.l[rows[k]];
    out.u[k] = pr.u[rows[k]];
  }
  out.A.resize(mc, nc);
  out.A.setFromTriplets(ta.begin(), ta.end());
  return out;
}

SparseQpResult SolveByComponents(const SparseQpProblem& pr, const SparseQpComponents& comp,
                                 const std::function<SparseQpResult(const SparseQpProblem&)>& solve) {
  const int n = static_cast<int>(pr.P.rows());
  const int m = static_cast<int>(pr.A.rows());
  SparseQpResult res;
  res.status = Status::kSolved;
  res.x = Eigen::VectorXd::Zero(n);
  res.y = Eigen::VectorXd::Zero(m);
  res.objective = pr.r;
  for (int r = 0; r < m; ++r) {
    if (comp.row_component[r] >= 0) continue;
    const double viol = std::max(pr.l[r], -pr.u[r]);  // 0 must lie in [l, u]
    res.primal_residual = std::max(res.primal_residual, viol);
    if (viol > 0.0) {
      res.status = Status::kPrimalInfeasible;
      res.message = "row " + std::to_string(r) + " has no non-zero entry and 0 is outside [l, u]";
    }
  }
  for (int c = 0; c < comp.count; ++c) {
    const SparseQpResult rc = solve(ExtractSparseQpComponent(pr, comp, c));
    const std::vector<int>& vars = comp.variables[c];
    const std::vector<int>& rows = comp.rows[c];
    if (rc.x.size() == static_cast<Eigen::Index>(vars.size()))
      for (std::size_t k = 0; k < vars.size(); ++k) res.x[vars[k]] = rc.x[k];
    if (rc.y.size() == static_cast<Eigen::Index>(rows.size()))
      for (std::size_t k = 0; k < rows.size(); ++k) res.y[rows[k]] = rc.y[k];
    res.objective += rc.objective - (c == 0 ? pr.r : 0.0);
    res.iterations = std::max(res.iterations, rc.iterations);
    res.primal_residual = std::max(res.primal_residual, rc.primal_residual);
    res.dual_residual = std::max(res.dual_residual, rc.dual_residual);
    res.gap += rc.gap;
    res.setup_time_s += rc.setup_time_s;
    res.solve_time_s += rc.solve_time_s;
    res.factor_nonzeros += rc.factor_nonzeros;
    if (rc.status != Status::kSolved &&
        (res.status == Status::kSolved || FailureRank(rc.status) < FailureRank(res.status))) {
      res.status = rc.status;
      res.message = "component " + std::to_string(c) + " (" + std::to_string(vars.size()) + " variables, " +
                    std::to_string(rows.size()) + " rows): " + (rc.message.empty() ? rc.Summary() : rc.message);
    }
  }
  return res;
}

}  // namespace concord::online
