// Chapter 2 embedded: six reactors (2.31) on the ring of Fig. 2.1 (Section 2.4,
// problems/data/thesis_ch2.yaml) under event-triggered integral sliding-mode
// scaled consensus (2.10), (2.28), with the Theorem 2.1 gains of a file written
// by `concord design problems/data/thesis_ch2.yaml -o examples/data/chapter2_gains.json`
// and re-checked by the reader against this program's plant and graph.
//
//   example_chapter2_ismc [GAINS.json]   (default: examples/data/chapter2_gains.json)
//
// Exits 1 unless the gains are certified for this system and the scaled
// disagreement max_ij ‖x_i/α_i − x_j/α_j‖∞ shrinks tenfold in 100 steps (10 s).
// Reference, an independent run of the shipped scenario: `concord simulate
// problems/data/thesis_ch2.yaml --gains examples/data/chapter2_gains.json` gives
// final_scaled_disagreement 0.11598 from 3.984 (the disturbance keeps it above 0).

#include <cmath>
#include <cstdio>
#include <vector>

#include "concord/gains/gains_file.h"
#include "concord/models/chemical_reactor.h"
#include "concord/models/graph.h"
#include "concord/online/ismc_scaled_consensus_controller.h"
#include "concord/online/message_board.h"

using namespace concord;

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "examples/data/chapter2_gains.json";
  const int N = 6, max_delay = 1;  // d(k) = |sin k| rounded to {0, 1} steps
  const models::LinearDelayModel model = models::PrintedReactorModel231();
  const models::Graph ring = models::MakeRing(N);
  const Eigen::VectorXd alpha = (Eigen::VectorXd(N) << 0.5, 0.8, 0.4, 0.3, 0.6, 0.9).finished();
  const double x0[N][2] = {{-0.642, 0.280}, {-0.065, -0.259}, {-0.290, 0.581},
                           {0.810, -0.645}, {0.306, -0.403},  {0.934, 0.840}};

  // What this program knows of its system: sizes, plant, graph (the reader checks the file against it).
  gains::IsmcExpectation expect;
  expect.num_agents = N;
  expect.A = model.A, expect.Ad = model.A_d, expect.B = model.B, expect.D = model.D;  // (fixes n, m)
  const Eigen::VectorXcd lambda = ring.LaplacianEigenvalues();
  for (int k = 1; k < N; ++k) expect.laplacian_eigenvalues.push_back(lambda[k].real());
  const auto read = gains::ReadIsmcGainsFile(path, expect);
  const gains::IsmcGains& g = read.gains;
  if (!read.certified() || g.tau_max < max_delay) {
    std::fprintf(stderr, "%s: refused (%s): %s\n", path, gains::GainsStatusWord(read.status), read.message.c_str());
    return 1;
  }

  std::vector<models::LinearDelayAgent> plants(N, models::LinearDelayAgent(model, max_delay));
  std::vector<online::IsmcScaledConsensusController> ctl(N);
  for (int i = 0; i < N; ++i) {
    plants[i].Reset(Eigen::Vector2d(x0[i][0], x0[i][1]));
    // The certified gains, the trigger at the certified ε; Ω, φ, ω̄ are the scenario's CHOICEs.
    online::IsmcScaledConsensusOptions o;
    o.model = model;
    o.M = g.M, o.K = g.K, o.Psi = g.Psi, o.epsilon = g.epsilon;
    o.Omega = Eigen::MatrixXd::Constant(1, 1, 0.2);
    o.boundary_layer = o.disturbance_bound = 1.0;
    o.scales = alpha, o.agent_index = i, o.max_delay_steps = max_delay;
    if (ctl[i].Setup(o) != Status::kSolved) return std::fprintf(stderr, "%s\n", ctl[i].message().c_str()), 1;
  }
  auto disagreement = [&] {
    double worst = 0.0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j)
        worst = std::fmax(worst, (plants[i].state() / alpha[i] - plants[j].state() / alpha[j]).cwiseAbs().maxCoeff());
    return worst;
  };

  online::MessageBoard board(ring, 2);  // x̂_j, the states last transmitted
  std::vector<Eigen::VectorXd> u(N, Eigen::VectorXd(1));
  Eigen::VectorXd w(1);
  const double initial = disagreement();
  long events = 0;
  for (long k = 0; k < 100; ++k) {
    const double d = std::abs(std::sin(static_cast<double>(k)));  // delay d(k) and disturbance w(k)
    w[0] = d;
    bool ok = true;
    for (int i = 0; i < N; ++i) {  // event decisions (2.10) first, then the exchange
      ok = ok && ctl[i].SetDelay(d) == Status::kSolved && ctl[i].Observe(plants[i].state().data()) == Status::kSolved;
      board.Post(i, ctl[i]);
      events += ctl[i].transmitted_this_step();
    }
    for (int i = 0; i < N; ++i) {
      const online::AgentInputs in{
          .time_s = 0.1 * k, .state = plants[i].state().data(), .neighbours = board.neighbours(i)};
      ok = ok && ctl[i].Step(in, u[i]) == Status::kSolved;  // (2.28)
    }
    const int steps = models::RoundDelay(d, models::DelayRounding::kNearest, max_delay);
    for (int i = 0; i < N; ++i) ok = ok && plants[i].Step(u[i], w, steps) == Status::kSolved;
    if (!ok) return std::fprintf(stderr, "a controller or plant step failed at k = %ld\n", k), 1;
  }
  const double final_d = disagreement();
  std::printf(
      "certified (%s, eps %.4g, tau_M %g, gamma %.4g): scaled disagreement %.4f -> %.5f, %ld/%d transmissions\n",
      gains::ConditionName(g.condition), g.epsilon, g.tau_max, g.gamma, initial, final_d, events, 100 * N);
  return std::isfinite(final_d) && final_d < 0.1 * initial ? 0 : 1;
}
