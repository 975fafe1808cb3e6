// Chapter 6 embedded: two robots (planar double integrators (6.1)) and two
// static obstacles (Section 6.4, problems/data/thesis_ch6.yaml), the nominal LQR
// consensus law (6.3) made safe by the per-agent ZBF-QP filter (6.24), with
// K and c from a file written by `concord design problems/data/thesis_ch6.yaml
// -o examples/data/chapter6_gains.json` and re-checked by the reader (CARE
// residual, Lemma 6.1, c ≥ c_min) against this program's plant and graph.
//
//   example_chapter6_zbf_qp [GAINS.json]   (default: examples/data/chapter6_gains.json)
//
// Exits 1 unless the gains are certified, every QP step succeeds without the
// minimal-slack fallback, and the clearance ‖p_i − p_j‖ − D_s (robots) and
// ‖p_i − c_o‖ − D_s − r_o (obstacles) never goes negative over the 30 s
// (checked at 4 points per control period under the hold). Reference: the
// theory, h ≥ 0 is forward invariant (6.15)–(6.22), so the bound is 0. For
// comparison, `concord simulate problems/data/thesis_ch6.yaml --gains
// examples/data/chapter6_gains.json` gives min_clearance 0.124 m and
// final_tracking_error 0.036 m; its runner also nudges stalled robots (a
// deadlock rule this loop does not have), so here the robots arrive later.

#include <cmath>
#include <cstdio>
#include <vector>

#include "concord/gains/gains_file.h"
#include "concord/models/double_integrator.h"
#include "concord/models/graph.h"
#include "concord/online/lqr_consensus_controller.h"
#include "concord/online/zbf_qp_controller.h"

using namespace concord;

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "examples/data/chapter6_gains.json";
  const int N = 2, steps = 3000;
  const double T = 0.01;  // control period, s (zero-order hold)
  models::Graph graph = models::Graph::FromEdges(N, {{0, 1}, {1, 0}}, true);
  graph.SetPinning(Eigen::Vector2d(1.0, 1.0));  // both robots hear the set-point
  const Eigen::Vector2d p_r(0.1, -1.0), v_r = Eigen::Vector2d::Zero();
  const std::vector<Eigen::Vector2d> offsets = {{0.25, 0.0}, {-0.25, 0.0}};  // goals p_r + δ_i

  gains::LqrConsensusExpectation expect;  // what this program knows: its plant and graph
  expect.num_agents = N;
  expect.A = models::PlanarDoubleIntegrator::A(), expect.B = models::PlanarDoubleIntegrator::B();
  expect.eigenvalues = graph.PinnedLaplacianEigenvalues();
  const auto read = gains::ReadLqrConsensusGainsFile(path, expect);
  if (!read.certified()) {
    std::fprintf(stderr, "%s: refused (%s): %s\n", path, gains::GainsStatusWord(read.status), read.message.c_str());
    return 1;
  }
  online::LqrConsensusController lqr;
  if (lqr.Setup(read.gains.K, read.gains.c, graph, graph.pinning(), offsets) != Status::kSolved)
    return std::fprintf(stderr, "%s\n", lqr.message().c_str()), 1;

  online::ZbfQpOptions o;  // Section 6.4: D_s = 0.1 m, γ = 0.1, α_i = 1 m/s², β_i = 0.5 m/s
  o.safety_distance_m = 0.1, o.gamma = 0.1, o.alpha = {1.0, 1.0}, o.beta = {0.5, 0.5};
  o.velocity_barrier_gain_per_s = 1.0 / T;  // keeps ‖v_i‖∞ ≤ β_i exactly under the hold
  o.obstacles = {{{0.47, 0.0}, 0.1}, {{-0.30, 0.3}, 0.1}};
  online::ZbfQpController zbf;
  if (zbf.Setup(N, o) != Status::kSolved) return std::fprintf(stderr, "%s\n", zbf.message().c_str()), 1;

  std::vector<Eigen::Vector2d> p = {{0.52, 0.95}, {-0.40, 1.64}}, v(N, Eigen::Vector2d::Zero()), u_nom(N), u(N);
  auto clearance = [&](const std::vector<Eigen::Vector2d>& q) {
    double c = (q[0] - q[1]).norm() - o.safety_distance_m;
    for (const auto& q_i : q)
      for (const auto& ob : o.obstacles) c = std::fmin(c, (q_i - ob.centre).norm() - o.safety_distance_m - ob.radius_m);
    return c;
  };
  double min_clearance = clearance(p);
  for (int k = 0; k < steps; ++k) {
    if (lqr.Compute(p, v, p_r, v_r, u_nom) != Status::kSolved || zbf.Step(p, v, u_nom, u) != Status::kSolved) {
      std::fprintf(stderr, "step %d: the nominal law or a QP failed (%d fallbacks)\n", k, zbf.stats().fallbacks);
      return 1;
    }
    for (int s = 1; s <= 4; ++s) {  // the motion under the hold, exactly: p + τv + τ²u/2
      std::vector<Eigen::Vector2d> q(N);
      const double tau = s * T / 4;
      for (int i = 0; i < N; ++i) q[i] = p[i] + tau * v[i] + 0.5 * tau * tau * u[i];
      min_clearance = std::fmin(min_clearance, clearance(q));
      if (s == 4) p = q;
    }
    for (int i = 0; i < N; ++i) v[i] += T * u[i];
  }
  double tracking = 0.0;
  for (int i = 0; i < N; ++i) tracking = std::fmax(tracking, (p[i] - p_r - offsets[i]).norm());
  std::printf("certified (c = %.3g): min clearance %.4f m over %g s, final tracking error %.4f m\n", read.gains.c,
              min_clearance, steps * T, tracking);
  return min_clearance >= 0.0 ? 0 : 1;
}
