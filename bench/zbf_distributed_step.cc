// A whole distributed ZBF-QP control step (neighbour search + every agent's
// constraints + every per-agent QP) on the fixed scene of issue 6, one core,
// 20 steps. Default N = 1000 and 10 000; pass sizes as arguments. Each size
// runs with the default capacity share rule and, as the peer in the same
// run, the thesis' (6.22) split (ZbfShareRule::kAlphaRatio): the ratio is the
// cost of the capacity rule (on this scene no velocity barrier binds, so the
// two give the same inputs).
#include <cstdlib>

#include "zbf_bench_scene.h"

using namespace concord;

int main(int argc, char** argv) {
  const int steps = 20;
  std::vector<int> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::atoi(argv[k]));
  if (sizes.empty()) sizes = {1000, 10000};
  for (const int n : sizes) {
    double mean_ms[2] = {0.0, 0.0};
    for (int rule = 0; rule < 2; ++rule) {
      bench::Scene s = bench::MakeScene(n, 7);
      online::ZbfQpOptions options = bench::SceneOptions(n);
      options.share_rule = rule == 0 ? online::ZbfShareRule::kCapacity : online::ZbfShareRule::kAlphaRatio;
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
        bench::Advance(s, u);
      }
      double mean = 0.0;
      for (double t : t_ms) mean += t;
      mean /= steps;
      mean_ms[rule] = mean;
      std::printf(
          "distributed ZBF-QP step (%s), fixed scene, N = %d, %d steps: mean %.3f ms, p99 %.3f ms, "
          "%.3f us per agent; %.1f constraints per agent, max neighbours %d, fallbacks %d, min h %.4f\n",
          rule == 0 ? "capacity share" : "(6.22) share", n, steps, mean, bench::Percentile(t_ms, 0.99), mean * 1e3 / n,
          pairs / steps / n, max_nb, fallbacks, min_h);
    }
    std::printf("  ratio capacity/(6.22) (mean step time): %.2f\n", mean_ms[0] / mean_ms[1]);
  }
  return 0;
}
