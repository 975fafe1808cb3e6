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

#include "zbf_bench_scene.h"

using namespace concord;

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
      double mean_ms = 0.0, median_ms = 0.0;
      std::vector<Eigen::Vector2d> u_all;  // every step's inputs
    };
    Run runs[3] = {{"capacity share, 1 thread", online::ZbfShareRule::kCapacity, 1, 0.0, 0.0, {}},
                   {"(6.22) share, 1 thread", online::ZbfShareRule::kAlphaRatio, 1, 0.0, 0.0, {}},
                   {"capacity share", online::ZbfShareRule::kCapacity, threads, 0.0, 0.0, {}}};
    for (Run& run : runs) {
      bench::Scene s = bench::MakeScene(n, 7);
      online::ZbfQpOptions options = bench::SceneOptions(n);
      options.share_rule = run.rule;
      options.threads = run.threads;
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
    std::fflush(stdout);
  }
  return 0;
}
