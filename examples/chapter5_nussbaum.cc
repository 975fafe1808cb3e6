// Chapter 5 embedded: four square MIMO strict-feedback agents of unknown control
// direction following a leader under time-varying asymmetric output
// constraints (Section 5.4 case 1, problems/data/thesis_ch5_case1.yaml), under
// the Nussbaum-gain controller (5.13)–(5.24). Its adaptive states (ζ, θ̂, the
// filters (5.19)) are integrated with the plants; the loop is stiff once the
// Nussbaum arguments have swept: Rosenbrock 4 (tolerance 1e-5, first step 1e-7 s,
// forward-difference Jacobian), outputs every 1 ms, horizon shortened to 0.5 s.
//
// Exits 1 unless the run completes with every output inside its bounds at every
// accepted step and sample (the Section 5.3 design guarantees it: the bound is
// 0) and the tracking error RMS over the last 0.1 s is below 2e-3. Reference, an
// independent run of the shipped scenario: `concord simulate
// problems/data/thesis_ch5_case1.yaml --set time.horizon_s=0.5` gives
// tracking_rms_last_20pct 8.22e-4 and min_constraint_margin 0.401.

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "concord/models/adaptive_integrator.h"
#include "concord/models/graph.h"
#include "concord/models/mimo_square_agent.h"
#include "concord/online/message_board.h"
#include "concord/online/nussbaum_mimo_controller.h"

using namespace concord;
using models::TimeFunction;

int main() {
  const int N = 4, samples = 500;
  const double dt = 1e-3, half_pi = 1.5707963267948966;  // sample period, s
  models::Graph graph = models::Graph::FromEdges(N, {{0, 1}, {1, 2}, {2, 3}, {3, 1}}, true);
  graph.SetPinning(Eigen::Vector4d(1.0, 0.0, 0.0, 0.0));  // the leader pins agent 0
  auto leader = [](double t) { return Eigen::Vector2d(0.3 + 0.2 * std::sin(0.2 * t), 0.2 + 0.2 * std::sin(0.4 * t)); };
  online::MessageBoard board(graph, 4);     // [x_{j,1}, χ_{j,1}]
  online::NussbaumMimoControllerOptions o;  // Section 5.4, case 1 (N(ζ) = ζ² sin ζ from 3.1π: the defaults)
  o.ka = {TimeFunction::Sine(0.2, 0.2, 0.7), TimeFunction::Sine(-0.2, 0.3, 0.4)};  // (5.32)
  o.kb = {TimeFunction::Sine(0.2, 0.2, 1.0, half_pi), TimeFunction::Sine(0.2, 0.2, 0.8, half_pi)};
  o.ka_bar = o.kb_bar = Eigen::Vector2d(-0.2, -0.2);
  o.kappa = Eigen::Vector2d(6.0, 6.0), o.lambda = Eigen::Vector2d(1.0, 1.0), o.mu = Eigen::Vector2d(0.1, 0.1);
  o.filter_rho = Eigen::Vector2d(1.0, 1.0), o.filter_k = Eigen::Vector2d(20.0, 30.0);
  o.filter_beta = Eigen::Vector2d(1.0, 10.0);
  o.rbf.nodes = 61, o.rbf.lo = -3.0, o.rbf.hi = 3.0;
  std::vector<online::NussbaumMimoController> ctl(N);
  for (std::string why; auto& c : ctl)
    if (c.Setup(o, &why) != Status::kSolved) return std::fprintf(stderr, "%s\n", why.c_str()), 1;
  const models::MimoSquareAgent agent;                 // gain_sign +1: the controller is not told
  const int block = 4 + ctl[0].adaptive_state_size();  // [x_{i,11}, x_{i,12}, x_{i,21}, x_{i,22}, adaptive]
  const double x0[4 * N] = {0.444,  0.446, 0.212, 0.029,  -0.157, 0.107, 0.127, -0.164,
                            -0.161, 0.599, 0.322, -0.012, 0.148,  0.579, 0.518, 0.475};
  Eigen::VectorXd s(block * N), u(2);
  for (int i = 0; i < N; ++i) {
    s.segment<4>(block * i) = Eigen::Map<const Eigen::Vector4d>(x0 + 4 * i);
    ctl[i].InitialAdaptiveState(s.segment(block * i + 4, block - 4));
  }
  models::OdeRhs f = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) {
    for (int i = 0; i < N; ++i) ctl[i].ComputeMessage(t, x.data() + block * i, board.message(i));
    const Eigen::Vector2d y_r = leader(t);
    for (int i = 0; i < N; ++i) {
      ctl[i].SetAdaptiveState(x.segment(block * i + 4, block - 4));
      // Time, own state, the neighbours' messages, b_i and the leader's y_r.
      const online::AgentInputs in{t, x.data() + block * i, board.neighbours(i), graph.pinning()[i], y_r.data()};
      if (ctl[i].Step(in, u) != Status::kSolved) u.setConstant(std::numeric_limits<double>::quiet_NaN());
      agent.Derivative(t, x.segment<4>(block * i), u, dx.segment<4>(block * i));  // NaN stops the integrator
      dx.segment(block * i + 4, block - 4) = ctl[i].AdaptiveStateDerivative();
    }
  };
  auto margin = [&](double t, const Eigen::VectorXd& x) {  // min_{i,k} min(x_{i,1k} + k_a,k, k_b,k − x_{i,1k})
    double m = std::numeric_limits<double>::infinity();
    for (int i = 0; i < N; ++i)
      for (int k = 0; k < 2; ++k)
        m = std::fmin(m, std::fmin(x[block * i + k] + o.ka[k](t), o.kb[k](t) - x[block * i + k]));
    return m;
  };
  models::AdaptiveIntegratorOptions io;
  io.method = models::AdaptiveMethod::kRosenbrock4, io.initial_step_s = 1e-7;
  io.absolute_tolerance = io.relative_tolerance = 1e-5;
  models::AdaptiveIntegrator integrator(f, io);
  integrator.Initialize(0.0, s);
  double min_margin = margin(0.0, s), sum_sq = 0.0, tail = 0.0;
  const auto each_step = [&](const models::AdaptiveIntegrator& it) {  // after every accepted step
    min_margin = std::fmin(min_margin, margin(it.t_now(), it.state()));
    return true;
  };
  for (int k = 1; k <= samples; ++k) {
    const double t = k * dt;
    if (integrator.Integrate(t, &s, each_step).status != Status::kSolved)
      return std::fprintf(stderr, "stopped at t = %g\n", integrator.t_now()), 1;
    min_margin = std::fmin(min_margin, margin(t, s));
    for (int i = 0; k >= 0.8 * samples && i < N; ++i, tail += 2)
      sum_sq += (s.segment<2>(block * i) - leader(t)).squaredNorm();
  }
  const double rms = std::sqrt(sum_sq / tail);
  std::printf("0.5 s: min constraint margin %.4f, tracking RMS over the last 0.1 s %.3g, %ld steps\n", min_margin, rms,
              integrator.steps());
  return min_margin > 0.0 && rms < 2e-3 ? 0 : 1;
}
