// Chapter 4 embedded: four reactors (4.44) following a leader under the output
// constraint −2.2 < x_{i,1} < 2, two of them with actuator faults (4.3) from
// 5 s (problems/data/thesis_ch4_compliant.yaml: faults within Table 4.1),
// under the RBFNN fault-tolerant controller (4.14)–(4.33). The controller's
// estimates θ̂_i, ϑ̂_i are continuous-time states integrated with the plants:
// Dormand–Prince 5(4) (tolerances 1e-8, largest step 10 ms), the controllers
// evaluated inside the right-hand side, outputs sampled every 10 ms.
//
//   example_chapter4_rbfnn
//
// Exits 1 unless the run completes with the constraint held (margin > 0 at
// every sample, which the Section 4.3 design guarantees: the bound is 0) and
// the tracking error RMS over the last 6 s is below 0.02. Reference, an
// independent run of the shipped scenario: `concord simulate
// problems/data/thesis_ch4_compliant.yaml` gives tracking_rms_last_20pct 0.0139
// and min_constraint_margin 1.4935 over the same 30 s.

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "concord/models/actuator_fault.h"
#include "concord/models/adaptive_integrator.h"
#include "concord/models/graph.h"
#include "concord/models/nonlinear_reactor.h"
#include "concord/online/message_board.h"
#include "concord/online/rbfnn_fault_tolerant_controller.h"

using namespace concord;

int main() {
  const int N = 4, samples = 3000;
  const double dt = 0.01;  // sample period, s (horizon 30 s)
  models::Graph graph = models::Graph::FromEdges(N, {{0, 1}, {0, 2}, {1, 3}, {2, 3}}, true);
  graph.SetPinning(Eigen::Vector4d(1.0, 0.0, 0.0, 0.0));  // the leader y_r(t) = 0.5 sin 0.5t pins agent 0
  online::MessageBoard board(graph, online::RbfnnFaultTolerantController::kMessageSize);
  models::ActuatorFaultSchedule faults(N);  // u^F = ρ(t) ω + h(t) from t = 5 s
  faults.Add(0, {.onset_s = 5.0,
                 .rho = models::TimeFunction::Sine(0.4, 1.0, 0.5),
                 .bias = models::TimeFunction::Sine(0.5, 0.5, 0.0)});
  faults.Add(2, {.onset_s = 5.0, .rho = models::TimeFunction::Sine(0.3, 1.0, 0.4)});
  const models::NonlinearReactor reactor;  // Section 4.4 parameters
  std::vector<online::RbfnnFaultTolerantController> ctl(N);
  for (auto& c : ctl)  // the defaults are Section 4.4's: c = (16, 11), μ = τ = 1, 41 RBF nodes, …
    if (c.Setup(online::RbfnnFaultTolerantControllerOptions{}) != Status::kSolved) return 1;

  // State [x_{i,1}, x_{i,2}, θ̂_i, ϑ̂_i] per agent.
  Eigen::VectorXd s(4 * N), omega(1), uf(1);
  const double x0[N] = {0.3, -0.2, 0.5, -0.4};
  for (int i = 0; i < N; ++i) s.segment<4>(4 * i) << x0[i], 0.0, ctl[i].theta_hat(), ctl[i].vartheta_hat();
  const char* failure = nullptr;
  models::OdeRhs f = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) {
    for (int i = 0; i < N; ++i) ctl[i].ComputeMessage(x.data() + 4 * i, board.message(i));  // [x_1, χ, ψ, x_2]
    const double y_r = 0.5 * std::sin(0.5 * t);
    for (int i = 0; i < N; ++i) {
      ctl[i].SetEstimates(x[4 * i + 2], x[4 * i + 3]);
      const online::AgentInputs in{.time_s = t,
                                   .state = x.data() + 4 * i,
                                   .neighbours = board.neighbours(i),
                                   .leader_weight = graph.pinning()[i],
                                   .leader = &y_r};
      if (ctl[i].Step(in, omega) != Status::kSolved) {  // e.g. an output at its bound
        failure = ctl[i].last_step().reason;
        dx.setConstant(std::numeric_limits<double>::quiet_NaN());  // stops the integrator
        return;
      }
      uf[0] = faults.Apply(i, t, omega[0]);
      reactor.Derivative(t, x.segment<2>(4 * i), uf, dx.segment<2>(4 * i));
      ctl[i].EstimateDerivatives(&dx[4 * i + 2], &dx[4 * i + 3]);
    }
  };
  models::AdaptiveIntegratorOptions io;
  io.absolute_tolerance = io.relative_tolerance = 1e-8;
  io.max_step_s = dt;
  models::AdaptiveIntegrator integrator(f, io);
  integrator.Initialize(0.0, s);

  double min_margin = std::numeric_limits<double>::infinity(), sum_sq = 0.0;
  long tail = 0;
  for (int k = 1; k <= samples; ++k) {
    const double t = k * dt;
    if (integrator.Integrate(t, &s).status != Status::kSolved)
      return std::fprintf(stderr, "stopped at t = %g: %s\n", integrator.t_now(), failure ? failure : "integrator"), 1;
    for (int i = 0; i < N; ++i) {
      min_margin = std::fmin(min_margin, ctl[i].transform().Margin(s[4 * i]));
      if (k >= 0.8 * samples) sum_sq += std::pow(s[4 * i] - 0.5 * std::sin(0.5 * t), 2), ++tail;
    }
  }
  const double rms = std::sqrt(sum_sq / tail);
  std::printf("30 s with faults: min constraint margin %.4f, tracking RMS over the last 6 s %.4f\n", min_margin, rms);
  return min_margin > 0.0 && rms < 0.02 ? 0 : 1;
}
