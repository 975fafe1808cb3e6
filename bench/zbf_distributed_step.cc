// A whole distributed ZBF-QP control step (neighbour search + every agent's
// constraints + every per-agent QP) on the fixed scene of issue 6, 20 steps.
// Default N = 1000 and 10 000; pass sizes as arguments, `--threads T` for the
// threaded run (default 2). Each size runs, in the same process:
//  [a] the default capacity share rule on one thread (the goal: ≤ 5 ms at N = 10⁴);
//  [b] the thesis' (6.22) split (ZbfShareRule::kAlphaRatio) on one thread: the
//      ratio a/b is the cost of the capacity rule (on this scene no velocity
//      barrier binds, so the two give the same inputs);
//  [c] the capacity rule on T threads (ZbfQpOptions::threads; goal ≤ 3 ms at
//      N = 10⁴ on 2), whose inputs must equal [a]'s bit for bit.
// Times are wall clock per step (mean, median, p99); on a shared machine the
// median is the steadier figure.
#include <cstdlib>
#include <cstring>
#include <string>

#include "concord/online/dense_qp2d.h"
#include "concord/online/zbf_rows.h"
#include "zbf_bench_scene.h"

using namespace concord;

// Where the one-thread step's time goes (capacity rule): the same work as
// Step() in three timed phases over the same steps, with ZbfRows (zbf_rows.h)
// directly: Prepare() (the neighbour grid and the per-agent bound test), every
// agent's rows into one pool (neighbour search + pair terms + share), then
// every per-agent QP from the pool. (Step() interleaves rows and QP per agent,
// so the phases' sum is close to, not equal to, its time.)
void Breakdown(int n, int steps) {
  bench::Scene s = bench::MakeScene(n, 7);
  const online::ZbfQpOptions options = bench::SceneOptions(n);
  online::ZbfRows rows;
  std::string why;
  if (rows.Setup(n, options, &why) != Status::kSolved) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return;
  }
  // The rows of all agents in one compact pool (each agent's written to a
  // scratch of max_agent_rows() entries, then appended: a copy of ~20 rows).
  const std::size_t cap = static_cast<std::size_t>(rows.max_agent_rows());
  std::vector<double> sx(cap), sy(cap), sb(cap), ax, ay, b;
  ax.reserve(64 * static_cast<std::size_t>(n)), ay.reserve(ax.capacity()), b.reserve(ax.capacity());
  std::vector<std::size_t> offset(n + 1);
  std::vector<Eigen::Vector2d> u(n);
  double t_prepare = 0.0, t_rows = 0.0, t_qp = 0.0;
  double checksum = 0.0;
  for (int k = 0; k < steps; ++k) {
    bench::Nominal(s);
    ax.clear(), ay.clear(), b.clear();
    const double t0 = bench::Now();
    if (!rows.Prepare(s.p, s.v)) return;
    const double t1 = bench::Now();
    online::ZbfRowStats stats;
    for (int i = 0; i < n; ++i) {
      const int m = rows.AgentRows(i, s.p, s.v, sx, sy, sb, stats);
      offset[i] = ax.size();
      ax.insert(ax.end(), sx.begin(), sx.begin() + m);
      ay.insert(ay.end(), sy.begin(), sy.begin() + m);
      b.insert(b.end(), sb.begin(), sb.begin() + m);
    }
    offset[n] = ax.size();
    const double t2 = bench::Now();
    for (int i = 0; i < n; ++i) {
      const std::size_t o = offset[i], m = offset[i + 1] - o;
      const online::HalfPlanes hp({ax.data() + o, m}, {ay.data() + o, m}, {b.data() + o, m});
      Eigen::Vector2d lo, hi;
      rows.InputBounds(i, s.v, lo, hi);
      const online::DenseQp2dResult r =
          rows.box_only(i)
              ? online::SolveDenseQp2d(s.u_nom[i], hp, Eigen::Vector2d::Constant(options.alpha[i]), options.qp)
              : online::SolveDenseQp2d(s.u_nom[i], hp, lo, hi, options.qp);
      u[i] = r.u;
    }
    const double t3 = bench::Now();
    t_prepare += (t1 - t0) * 1e3 / steps, t_rows += (t2 - t1) * 1e3 / steps, t_qp += (t3 - t2) * 1e3 / steps;
    for (int i = 0; i < n; ++i) checksum += u[i].sum();
    bench::Advance(s, u);
  }
  const double total = t_prepare + t_rows + t_qp;
  std::printf(
      "  breakdown (capacity share, 1 thread, mean per step): Prepare (grid + bound test) %.3f ms (%.0f%%), rows %.3f "
      "ms "
      "(%.0f%%, %.3f us per agent), per-agent QPs %.3f ms (%.0f%%, %.3f us per agent); sum %.3f ms (checksum %.6f)\n",
      t_prepare, 100.0 * t_prepare / total, t_rows, 100.0 * t_rows / total, t_rows * 1e3 / n, t_qp,
      100.0 * t_qp / total, t_qp * 1e3 / n, total, checksum);
}

int main(int argc, char** argv) {
  const int steps = 20;
  int threads = 2;
  std::vector<int> sizes;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--threads") == 0 && k + 1 < argc) {
      threads = std::atoi(argv[++k]);
    } else {
      sizes.push_back(std::atoi(argv[k]));
    }
  }
  if (sizes.empty()) sizes = {1000, 10000};
  for (const int n : sizes) {
    struct Run {
      const char* name;
      online::ZbfShareRule rule;
      int threads;
      bool warm = true;  // ZbfQpOptions::warm_start_active_set
      double mean_ms = 0.0, median_ms = 0.0;
      std::vector<Eigen::Vector2d> u_all;  // every step's inputs
    };
    Run runs[4] = {{"capacity share", online::ZbfShareRule::kCapacity, 1, true, 0.0, 0.0, {}},
                   {"(6.22) share", online::ZbfShareRule::kAlphaRatio, 1, true, 0.0, 0.0, {}},
                   {"capacity share", online::ZbfShareRule::kCapacity, threads, true, 0.0, 0.0, {}},
                   {"capacity share, no warm start", online::ZbfShareRule::kCapacity, 1, false, 0.0, 0.0, {}}};
    for (Run& run : runs) {
      bench::Scene s = bench::MakeScene(n, 7);
      online::ZbfQpOptions options = bench::SceneOptions(n);
      options.share_rule = run.rule;
      options.threads = run.threads;
      options.warm_start_active_set = run.warm;
      online::ZbfQpController ctrl;
      if (ctrl.Setup(n, options) != Status::kSolved) {
        std::fprintf(stderr, "%s\n", ctrl.message().c_str());
        return 1;
      }
      std::vector<Eigen::Vector2d> u(n);
      std::vector<double> t_ms;
      int fallbacks = 0, max_nb = 0;
      double min_h = 1e300, pairs = 0;
      for (int k = 0; k < steps; ++k) {
        bench::Nominal(s);
        const double t0 = bench::Now();
        const Status st = ctrl.Step(s.p, s.v, s.u_nom, u);
        t_ms.push_back((bench::Now() - t0) * 1e3);
        if (st != Status::kSolved) fallbacks += ctrl.stats().fallbacks;
        max_nb = std::max(max_nb, ctrl.stats().max_neighbours);
        min_h = std::min(min_h, ctrl.stats().min_barrier);
        pairs += ctrl.stats().pair_constraints;
        run.u_all.insert(run.u_all.end(), u.begin(), u.end());
        bench::Advance(s, u);
      }
      for (double t : t_ms) run.mean_ms += t / steps;
      run.median_ms = bench::Percentile(t_ms, 0.5);
      std::printf(
          "distributed ZBF-QP step (%s, %d thread%s), fixed scene, N = %d, %d steps: mean %.3f ms, median %.3f ms, "
          "p99 %.3f ms, %.3f us per agent (mean); %.1f constraints per agent, max neighbours %d, fallbacks %d, "
          "min h %.4f\n",
          run.name, run.threads, run.threads == 1 ? "" : "s", n, steps, run.mean_ms, run.median_ms,
          bench::Percentile(t_ms, 0.99), run.mean_ms * 1e3 / n, pairs / steps / n, max_nb, fallbacks, min_h);
    }
    const bool same = runs[2].u_all == runs[0].u_all;
    std::printf(
        "  ratio capacity/(6.22) (mean step time, 1 thread): %.2f; %d threads against 1: %.2fx (mean), %.2fx "
        "(median); inputs on %d threads %s those on 1\n",
        runs[0].mean_ms / runs[1].mean_ms, threads, runs[0].mean_ms / runs[2].mean_ms,
        runs[0].median_ms / runs[2].median_ms, threads, same ? "equal to the bit" : "DIFFER from");
    double du = 0.0;
    for (std::size_t k = 0; k < runs[0].u_all.size(); ++k)
      du = std::max(du, (runs[0].u_all[k] - runs[3].u_all[k]).lpNorm<Eigen::Infinity>());
    std::printf(
        "  warm start of the active sets (1 thread): %.2fx against none (mean step time); largest input difference "
        "%.2e; goals: <= 5 ms on 1 thread (%s at N = %d: %.3f ms), <= 3 ms on %d threads (%s: %.3f ms)\n",
        runs[3].mean_ms / runs[0].mean_ms, du, runs[0].mean_ms <= 5.0 ? "met" : "NOT met", n, runs[0].mean_ms, threads,
        runs[2].mean_ms <= 3.0 ? "met" : "NOT met", runs[2].mean_ms);
    Breakdown(n, steps);
    std::fflush(stdout);
  }
  return 0;
}
