// A whole distributed ZBF-QP control step (neighbour search + every agent's
// constraints + every per-agent QP) on the fixed scene of issue 6, one core,
// 20 steps. Default N = 10 000; pass N as the first argument.
#include <cstdlib>

#include "zbf_bench_scene.h"

using namespace concord;

int main(int argc, char** argv) {
  const int steps = 20;
  std::vector<int> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::atoi(argv[k]));
  if (sizes.empty()) sizes = {1000, 10000};
  for (const int n : sizes) {
    bench::Scene s = bench::MakeScene(n, 7);
    online::ZbfQpController ctrl;
    if (ctrl.Setup(n, bench::SceneOptions(n)) != Status::kSolved) {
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
    std::printf(
        "distributed ZBF-QP step, fixed scene, N = %d, %d steps: mean %.3f ms, p99 %.3f ms, "
        "%.3f us per agent; %.1f constraints per agent, max neighbours %d, fallbacks %d, min h %.4f\n",
        n, steps, mean, bench::Percentile(t_ms, 0.99), mean * 1e3 / n, pairs / steps / n, max_nb, fallbacks, min_h);
  }
  return 0;
}
