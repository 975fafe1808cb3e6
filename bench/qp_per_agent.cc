// Per-agent QP (6.24) timing on the fixed scene of issue 6: N = 1000 agents,
// 20 control steps; every agent's QP of every step is re-solved and timed
// (see the timing comment in main), giving mean and p99 per QP, against the
// previous solvers in the same run (ratios and agreement). Then a sample of the same QPs
// is exported and solved by cvxopt's solvers.qp (/usr/bin/python3,
// bench/qp_cvxopt.py) in the same run: accuracy and time ratios.
#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "concord/online/dense_qp2d.h"
#include "dense_qp2d_seidel_reference.h"
#include "dense_qp2d_working_set_reference.h"
#include "zbf_bench_scene.h"

using namespace concord;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int steps = 20;
  bench::Scene s = bench::MakeScene(n, 42);
  online::ZbfQpController ctrl;
  if (ctrl.Setup(n, bench::SceneOptions(n)) != Status::kSolved) {
    std::fprintf(stderr, "%s\n", ctrl.message().c_str());
    return 1;
  }
  // All rows in contiguous pools, QP after QP (the controller solves each
  // agent's QP from one contiguous buffer it has just written, hot in cache):
  // structure of arrays (ax, ay, b: what ZbfRows writes and the controller
  // solves) and Vector2d normals (the peers' layout).
  struct Qp {
    Eigen::Vector2d u_nom;
    std::span<const Eigen::Vector2d> a;
    std::span<const double> ax, ay, b;
  };
  std::vector<Qp> qps;
  std::vector<Eigen::Vector2d> pool_a;
  std::vector<double> pool_ax, pool_ay, pool_b;
  std::vector<int> pool_ids;  // each row's neighbour (ZbfQpController::constraint_neighbours)
  std::vector<std::size_t> offset;
  std::vector<Eigen::Vector2d> u(n);
  int fallbacks = 0;
  for (int k = 0; k < steps; ++k) {
    bench::Nominal(s);
    if (ctrl.Step(s.p, s.v, s.u_nom, u) != Status::kSolved) fallbacks += ctrl.stats().fallbacks;
    for (int i = 0; i < n; ++i) {
      std::span<const Eigen::Vector2d> a;
      std::span<const double> b;
      ctrl.AgentConstraints(i, s.p, s.v, a, b);
      offset.push_back(pool_a.size());
      pool_a.insert(pool_a.end(), a.begin(), a.end());
      for (const Eigen::Vector2d& r : a) pool_ax.push_back(r.x()), pool_ay.push_back(r.y());
      pool_b.insert(pool_b.end(), b.begin(), b.end());
      const std::span<const int> ids = ctrl.constraint_neighbours();
      pool_ids.insert(pool_ids.end(), ids.begin(), ids.end());
      qps.push_back({s.u_nom[i], {}, {}, {}, {}});
    }
    bench::Advance(s, u);
  }
  offset.push_back(pool_a.size());
  for (std::size_t k = 0; k < qps.size(); ++k) {
    const std::size_t o = offset[k], m = offset[k + 1] - offset[k];
    qps[k].a = std::span<const Eigen::Vector2d>(pool_a.data() + o, m);
    qps[k].ax = std::span<const double>(pool_ax.data() + o, m);
    qps[k].ay = std::span<const double>(pool_ay.data() + o, m);
    qps[k].b = std::span<const double>(pool_b.data() + o, m);
  }
  const Eigen::Vector2d box(1.0, 1.0);
  const std::size_t nq = qps.size();
  const online::DenseQp2dOptions opt;
  // The solvers timed, all in the same run: [0] the current one as the
  // controller calls it (rows as arrays), [1] the same on Vector2d rows, [2]
  // the solver before issue 23 (bench/dense_qp2d_working_set_reference.h),
  // [3] the Seidel-order solver before that (bench/dense_qp2d_seidel_reference.h),
  // [4] [0] given its own final rows as the hint (DenseQp2dHint): the bound
  // of what the controller's warm start (ZbfQpOptions::warm_start_active_set,
  // the same agent's rows at the last step) can save; bench_zbf_distributed_step
  // times the real warm start inside the step.
  const char* names[] = {
      "exact 2-D solver (working set, branch-free passes, rows as arrays)",
      "the same, rows as Vector2d",
      "working set as before issue 23 (previous solver)",
      "Seidel, index order (the solver before that)",
      "[0] with its own final rows as the hint (the bound of what a hint can save)",
      "[0] warm-started as in the controller: the same agent's rows at the last step, found by neighbour"};
  constexpr int kSolvers = 6;
  std::vector<online::DenseQp2dHint> oracle(qps.size());
  for (std::size_t k = 0; k < qps.size(); ++k)
    oracle[k] = online::DenseQp2dHint::From(
        online::SolveDenseQp2d(qps[k].u_nom, online::HalfPlanes(qps[k].ax, qps[k].ay, qps[k].b),
                               Eigen::Vector2d(1.0, 1.0), online::DenseQp2dOptions{}));
  // [5]: per QP the neighbours of the rows the same agent's QP ended with at
  // the previous step (its optimum is [0]'s); the lookup of those neighbours
  // among this QP's rows is inside the timed call, as in the controller.
  std::vector<std::array<int, 2>> last_neighbours(qps.size(), {-1, -1});
  for (std::size_t k = static_cast<std::size_t>(n); k < qps.size(); ++k) {
    const online::DenseQp2dHint& h = oracle[k - n];
    for (int j = 0; j < h.count; ++j) last_neighbours[k][j] = pool_ids[offset[k - n] + h.row[j]];
  }
  auto warm_hint = [&](std::size_t k) {
    online::DenseQp2dHint h;
    const int* ids = pool_ids.data() + offset[k];
    const int m = static_cast<int>(offset[k + 1] - offset[k]);
    for (int j = 0; j < 2 && last_neighbours[k][j] >= 0; ++j) {
      const int* at = std::find(ids, ids + m, last_neighbours[k][j]);
      if (at == ids + m) break;
      h.row[h.count++] = static_cast<int>(at - ids);
    }
    return h;
  };
  auto solve = [&](int which, std::size_t k) {
    const Qp& q = qps[k];
    switch (which) {
      case 0:
        return online::SolveDenseQp2d(q.u_nom, online::HalfPlanes(q.ax, q.ay, q.b), box, opt);
      case 1:
        return online::SolveDenseQp2d(q.u_nom, q.a, q.b, box, opt);
      case 2:
        return bench::working_set_reference::SolveDenseQp2d(q.u_nom, q.a, q.b, box, opt);
      case 3:
        return bench::seidel_reference::SolveDenseQp2d(q.u_nom, q.a, q.b, box, opt);
      case 4:
        return online::SolveDenseQp2d(q.u_nom, online::HalfPlanes(q.ax, q.ay, q.b), box, oracle[k], opt);
      default:
        return online::SolveDenseQp2d(q.u_nom, online::HalfPlanes(q.ax, q.ay, q.b), box, warm_hint(k), opt);
    }
  };
  // Timing: `kSweeps` sweeps over all QPs in order (each QP once per sweep,
  // so caches and branch predictors see the sequence the controller
  // produces), cut into blocks of kBlock consecutive QPs; each block is timed
  // for every solver in turn. The machine is shared, so every block keeps its
  // smallest time over the sweeps (drops preemptions); the mean per QP is the
  // sum of the block minima over the number of QPs. For p50/p99 every single
  // solve is timed too (clock overhead, calibrated below, taken off), smallest
  // over the sweeps per QP. Last, the measure of the earlier version of this
  // bench: each QP solved kReps times in a row (branch predictors learn that
  // QP), the block timed, smallest over the sweeps.
  const int kSweeps = 9, kBlock = 50, kReps = 20;
  const std::size_t nblocks = (nq + kBlock - 1) / kBlock;
  std::vector<std::vector<double>> block_s(kSolvers, std::vector<double>(nblocks, 1e300));
  std::vector<std::vector<double>> t_us(kSolvers, std::vector<double>(nq, 1e300)), rep_us = t_us;
  double sink = 0.0, total_rows = 0.0;
  int max_rows = 0, active = 0, infeasible = 0;
  std::vector<double> overhead;
  for (int k = 0; k < 20001; ++k) {
    const double t0 = bench::Now();
    overhead.push_back(bench::Now() - t0);
  }
  const double clock_s = bench::Percentile(overhead, 0.5);
  std::vector<std::vector<online::DenseQp2dResult>> results(kSolvers, std::vector<online::DenseQp2dResult>(nq));
  for (int w = 0; w < kSolvers; ++w)
    for (std::size_t k = 0; k < nq; ++k) results[w][k] = solve(w, k);
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    for (std::size_t blk = 0; blk < nblocks; ++blk) {
      const std::size_t k0 = blk * kBlock, k1 = std::min(nq, k0 + kBlock);
      for (int w = 0; w < kSolvers; ++w) {
        const double t0 = bench::Now();
        for (std::size_t k = k0; k < k1; ++k) sink += solve(w, k).u.x();
        block_s[w][blk] = std::min(block_s[w][blk], bench::Now() - t0);
      }
    }
    for (int w = 0; w < kSolvers; ++w) {
      for (std::size_t k = 0; k < nq; ++k) {
        const double t0 = bench::Now();
        sink += solve(w, k).u.x();
        t_us[w][k] = std::min(t_us[w][k], (bench::Now() - t0 - clock_s) * 1e6);
      }
    }
    for (std::size_t k = 0; k < nq; ++k) {
      for (int w = 0; w < kSolvers; ++w) {
        const double t0 = bench::Now();
        for (int r = 0; r < kReps; ++r) sink += solve(w, k).u.x();
        rep_us[w][k] = std::min(rep_us[w][k], (bench::Now() - t0) / kReps * 1e6);
      }
    }
  }
  double mean[kSolvers], rep_mean[kSolvers];
  for (int w = 0; w < kSolvers; ++w) {
    double sum_s = 0.0;
    for (double t : block_s[w]) sum_s += t;
    mean[w] = sum_s / nq * 1e6;
    rep_mean[w] = 0.0;
    for (double t : rep_us[w]) rep_mean[w] += t / nq;
  }
  // Every solver must give the same point (exact methods; rounding apart).
  double max_du[kSolvers] = {}, max_df[kSolvers] = {}, max_kkt = 0.0;
  int status_mismatch[kSolvers] = {};
  for (std::size_t k = 0; k < nq; ++k) {
    const Qp& q = qps[k];
    const online::DenseQp2dResult& res = results[0][k];
    const double f = 0.5 * (res.u - q.u_nom).squaredNorm();
    for (int w = 1; w < kSolvers; ++w) {
      const online::DenseQp2dResult& ref = results[w][k];
      status_mismatch[w] += ref.status != res.status;
      max_du[w] = std::max(max_du[w], (ref.u - res.u).lpNorm<Eigen::Infinity>());
      const double f_ref = 0.5 * (ref.u - q.u_nom).squaredNorm();
      max_df[w] = std::max(max_df[w], std::abs(f - f_ref) / (1.0 + f_ref));
    }
    if (res.status == Status::kSolved) max_kkt = std::max(max_kkt, res.kkt_residual);
    total_rows += q.a.size();
    max_rows = std::max(max_rows, static_cast<int>(q.a.size()));
    active += res.num_active > 0;
    infeasible += res.status != Status::kSolved;
  }
  std::printf(
      "per-agent QP (6.24), fixed scene, N = %d, %d steps: %zu QPs, rows mean %.1f max %d, "
      "%d with active constraints, %d infeasible (fallback), controller fallbacks %d; max KKT residual %.2e\n",
      n, steps, nq, total_rows / nq, max_rows, active, infeasible, fallbacks, max_kkt);
  std::printf(
      "  (mean: %d sweeps, blocks of %d QPs in sequence, min per block; p50/p99: single solves, clock "
      "overhead %.3f us taken off; goal: mean <= 0.2 us in sequence)\n",
      kSweeps, kBlock, clock_s * 1e6);
  for (int w = 0; w < kSolvers; ++w) {
    std::printf(
        "  [%d] %s: mean %.3f us per QP in sequence; p50 %.3f us, p99 %.3f us; same QP %d times in a row "
        "%.3f us",
        w, names[w], mean[w], bench::Percentile(t_us[w], 0.5), bench::Percentile(t_us[w], 0.99), kReps, rep_mean[w]);
    if (w > 0)
      std::printf(
          "; ratio [%d]/[0] (mean) %.2fx; agreement with [0]: max |du|inf %.2e, max |df|/(1+f) %.2e, "
          "status mismatches %d",
          w, mean[w] / mean[0], max_du[w], max_df[w], status_mismatch[w]);
    std::printf("\n");
  }
  std::printf(
      "  goal mean <= 0.2 us in sequence: from scratch [0] %.3f us (%s); as the controller solves them, warm "
      "[5] %.3f us (%s)\n",
      mean[0], mean[0] <= 0.2 ? "met" : "NOT met", mean[5], mean[5] <= 0.2 ? "met" : "NOT met");
  const std::vector<online::DenseQp2dResult>& current = results[0];

  // cvxopt on a sample of the same QPs (every k-th, 200 in all).
  const std::string dir = (std::filesystem::temp_directory_path() / "concord_bench_qp_per_agent").string();
  std::filesystem::create_directories(dir);
  const int sample = 200;
  const std::size_t stride = std::max<std::size_t>(1, qps.size() / sample);
  std::vector<std::size_t> picked;
  std::string files;
  for (std::size_t k = 0; k < qps.size() && picked.size() < static_cast<std::size_t>(sample); k += stride) {
    const Qp& q = qps[k];
    online::SparseQpProblem p;
    p.P.resize(2, 2);
    p.P.setIdentity();
    p.q = -q.u_nom;
    p.r = 0.5 * q.u_nom.squaredNorm();
    const int m = static_cast<int>(q.a.size());
    std::vector<Eigen::Triplet<double>> t;
    p.l.resize(m + 2);
    p.u.resize(m + 2);
    for (int r = 0; r < m; ++r) {
      t.emplace_back(r, 0, q.a[r].x());
      t.emplace_back(r, 1, q.a[r].y());
      p.l[r] = -std::numeric_limits<double>::infinity();
      p.u[r] = q.b[r];
    }
    t.emplace_back(m, 0, 1.0);
    t.emplace_back(m + 1, 1, 1.0);
    p.l.tail(2).setConstant(-1.0);
    p.u.tail(2).setConstant(1.0);
    p.A.resize(m + 2, 2);
    p.A.setFromTriplets(t.begin(), t.end());
    const std::string f = dir + "/agent_" + std::to_string(k) + ".qp";
    bench::WriteMmqp(p, f, "agent_" + std::to_string(k));
    files += " " + f;
    picked.push_back(k);
  }
  const std::string script = std::filesystem::path(__FILE__).parent_path().string() + "/qp_cvxopt.py";
  for (const char* mode : {"", "--tight"}) {
    const std::string cmd = "/usr/bin/python3 " + script + " " + mode + files;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (pipe == nullptr) {
      std::printf("  cvxopt: could not run %s\n", cmd.c_str());
      continue;
    }
    char line[512];
    std::vector<double> cv_t;
    double max_rel = 0.0, ours_sum = 0.0;
    int k = 0, not_optimal = 0;
    while (fgets(line, sizeof line, pipe) != nullptr && k < static_cast<int>(picked.size())) {
      std::istringstream ss(line);
      std::string name, status;
      double obj, t, viol;
      int iters;
      ss >> name >> status >> obj >> t >> iters >> viol;
      const online::DenseQp2dResult& ours = current[picked[k]];
      const double f_ours = 0.5 * (ours.u - qps[picked[k]].u_nom).squaredNorm();
      if (status != "optimal") ++not_optimal;
      if (ours.status == Status::kSolved)
        max_rel = std::max(max_rel, std::abs(obj - f_ours) / std::max(1e-12, std::abs(f_ours) + 1e-9));
      cv_t.push_back(t * 1e6);
      ours_sum += t_us[0][picked[k]];
      ++k;
    }
    pclose(pipe);
    double cv_mean = 0.0;
    for (double t : cv_t) cv_mean += t;
    cv_mean /= std::max<std::size_t>(1, cv_t.size());
    std::printf(
        "  cvxopt solvers.qp %s on %d of the same QPs: mean %.1f us, p99 %.1f us per QP; "
        "ratio cvxopt/exact (mean) %.0fx; max |f_cvxopt − f_exact|/(|f_exact|+1e-9) %.2e; %d not 'optimal'\n",
        *mode ? "(abstol 1e-10, reltol 1e-9, feastol 1e-10)" : "(default tolerances)", k, cv_mean,
        bench::Percentile(cv_t, 0.99), cv_mean / (ours_sum / std::max(1, k)), max_rel, not_optimal);
  }
  std::printf("  (checksum %.6f)\n", sink);
  return 0;
}
