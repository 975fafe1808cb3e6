// Chapter 3 embedded: three third-order agents (3.1) with unknown parameters
// and a disturbance, each actuator behind backlash-like hysteresis (3.2)
// (problems/data/ch3_third_order.yaml), under event-triggered adaptive
// backstepping leaderless consensus (3.38), (3.39), (3.29) on the complete
// digraph. Sampled-data use: every 1 ms each controller is stepped with its
// neighbours' latest states (it keeps its adaptive state, forward Euler between
// samples, and holds its command w_i between events); w_i passes through the
// hysteresis to the plant, which RK4 advances over the period.
//
//   example_chapter3_backstepping
//
// Exits 1 unless every step succeeds and the output spread max_ij |y_i − y_j|
// falls from 0.9 to below 5e-3 (3.5 times the reference) in 20 s. Reference, an independent run
// of the shipped scenario (event instants located in continuous time):
// `concord simulate problems/data/ch3_third_order.yaml` gives
// final_output_disagreement 1.43e-3 at 20 s and 1042 events (vs 60003 updates
// of periodic 1 ms sampling).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <type_traits>
#include <vector>

#include "concord/models/backlash_hysteresis.h"
#include "concord/models/graph.h"
#include "concord/models/rk4_integrator.h"
#include "concord/online/adaptive_backstepping_network.h"
#include "concord/online/message_board.h"

using namespace concord;

int main() {
  const int N = 3, n = 3, samples = 20000;
  const double h = 1e-3;  // sample period, s
  // φ_1 = (sin x_1, 0), φ_2 = 0, φ_3 = (0, sin x_2), on doubles and on the
  // automatic-differentiation scalars the virtual controls need.
  const auto phi = online::MakeBacksteppingRegressor(n, 2, [](int q, const auto* x, auto* out) {
    using S = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
    using std::sin;
    out[0] = q == 1 ? S(sin(x[0])) : online::backstepping::C<S>(0.0);
    out[1] = q == 3 ? S(sin(x[1])) : online::backstepping::C<S>(0.0);
  });
  const double b[N] = {1.0, 1.2, 1.4}, c[N] = {1.0, 1.1, 1.2};
  const double x0[N][n] = {{0.6, 0.0, 0.0}, {-0.3, 0.2, 0.0}, {0.1, -0.2, 0.1}};
  const models::Graph graph = models::MakeComplete(N, true);
  online::MessageBoard board(graph, n);  // x_j as last transmitted

  std::vector<std::shared_ptr<const models::StrictFeedbackPlant>> plants;
  std::vector<models::BacklashHysteresis> actuators;
  std::vector<online::AdaptiveBacksteppingController> ctl(N);
  std::vector<Eigen::VectorXd> x(N), u(N, Eigen::VectorXd::Zero(1)), w(N, Eigen::VectorXd::Zero(1));
  for (int i = 0; i < N; ++i) {
    const auto d = [](double t, const Eigen::Ref<const Eigen::VectorXd>&) { return 0.1 * std::sin(t); };
    plants.push_back(online::MakeStrictFeedbackPlant(phi, Eigen::Vector2d(0.4, -0.6) * (1 + 0.1 * i), b[i], d));
    actuators.emplace_back(models::BacklashHysteresisParameters{.a = 2.0, .c = c[i], .H = 0.5});
    x[i] = Eigen::Map<const Eigen::VectorXd>(x0[i], n);
    online::AdaptiveBacksteppingOptions o;  // the scenario's gains and trigger (δ, μ, α of (3.29))
    o.order = n, o.k = {1.0, 1.0, 1.0};     // ρ = 0.1, Γ = γ = ζ = 1, η(0) = 0.2: the defaults, b_i > 0
    o.trigger = {.relative_threshold = 0.3, .absolute_threshold = 0.5, .decay_rate_per_s = 0.5};
    std::vector<online::AdaptiveBacksteppingController::Neighbour> nbs;
    for (const online::NeighbourMessage& m : board.neighbours(i)) nbs.push_back({m.index, phi});
    if (ctl[i].Setup(o, phi, nbs) != Status::kSolved)
      return std::fprintf(stderr, "%s\n", ctl[i].setup_message().c_str()), 1;
    board.message(i) = x[i];
  }

  models::Rk4Integrator rk4(n, {.step_s = h});
  for (int k = 0; k <= samples; ++k) {
    const double t = k * h;
    for (int i = 0; i < N; ++i) {
      const online::AgentInputs in{.time_s = t, .state = x[i].data(), .neighbours = board.neighbours(i)};
      const long events = ctl[i].trigger().events();
      if (ctl[i].Step(in, w[i]) != Status::kSolved) return std::fprintf(stderr, "agent %d failed at t = %g\n", i, t), 1;
      if (ctl[i].trigger().events() > events) u[i][0] = actuators[i].Advance(w[i][0]);  // an event: a jump (3.3)
    }
    for (int i = 0; i < N; ++i) board.Post(i, ctl[i]);
    for (int i = 0; i < N; ++i)
      if (rk4.Step(models::WithHeldInput(*plants[i], &u[i]), t, x[i], h) != Status::kSolved) return 1;
  }
  const auto [lo, hi] = std::minmax({x[0][0], x[1][0], x[2][0]});  // the outputs y_i = x_{i,1}
  const double spread = hi - lo;
  long events = 0;
  for (const auto& a : ctl) events += a.trigger().events();
  std::printf("output spread 0.9 -> %.3g after %g s, %ld events vs %d periodic updates\n", spread, samples * h, events,
              N * (samples + 1));
  return spread < 5e-3 ? 0 : 1;
}
