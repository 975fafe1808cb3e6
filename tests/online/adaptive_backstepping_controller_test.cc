// Tests of the adaptive backstepping controller (Chapter 3): the nested
// automatic-differentiation derivatives of the virtual controls against
// central finite differences and against the hand-derived n = 2 formulas,
// setup checks, and the allocation-free step.

#include "concord/online/adaptive_backstepping_controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "support/allocation_counter.h"

namespace concord::online {
namespace {

using backstepping::C;

template <class T>
using Bare = std::remove_cv_t<std::remove_pointer_t<T>>;

// Manipulator (3.49): φ_1 = 0, φ_2 = sin(x_1), θ = −m l g/(2M).
std::shared_ptr<const BacksteppingRegressor> Manipulator() {
  return MakeBacksteppingRegressor(2, 1, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::sin;
    phi[0] = q == 2 ? S(sin(x[0])) : C<S>(0.0);
  });
}

// A third-order agent with regressors on every level (p = 2).
std::shared_ptr<const BacksteppingRegressor> ThirdOrder() {
  return MakeBacksteppingRegressor(3, 2, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::cos;
    using std::sin;
    if (q == 1) {
      phi[0] = S(sin(x[0]));
      phi[1] = C<S>(0.0);
    } else if (q == 2) {
      phi[0] = C<S>(0.0);
      phi[1] = S(x[0] * x[1]);
    } else {
      phi[0] = S(cos(x[0]) * x[2]);
      phi[1] = S(x[1] * x[1]);
    }
  });
}

// A fourth-order agent (p = 1).
std::shared_ptr<const BacksteppingRegressor> FourthOrder() {
  return MakeBacksteppingRegressor(4, 1, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::cos;
    using std::sin;
    switch (q) {
      case 1:
        phi[0] = S(x[0] * x[0]);
        break;
      case 2:
        phi[0] = S(sin(x[1]));
        break;
      case 3:
        phi[0] = S(x[0] * x[2]);
        break;
      default:
        phi[0] = S(cos(x[3]));
        break;
    }
  });
}

// A controller with its inputs, and the map ξ ↔ (state, neighbours, c).
struct Fixture {
  AdaptiveBacksteppingController controller;
  int n = 0;
  std::vector<int> nb_index;
  std::vector<int> nb_p;
  int p_own = 0;
  Eigen::VectorXd x;                      // own state
  std::vector<Eigen::VectorXd> nb_state;  // neighbours' states
  std::vector<double> weight;
  Eigen::VectorXd c;
  std::vector<NeighbourMessage> messages;

  AgentInputs Inputs(double t = 0.7) {
    messages.clear();
    for (std::size_t s = 0; s < nb_index.size(); ++s) messages.push_back({nb_index[s], weight[s], nb_state[s].data()});
    AgentInputs in;
    in.time_s = t;
    in.state = x.data();
    in.neighbours = messages;
    return in;
  }
  // Reference to variable v of ξ (layout documented in the header).
  double& Variable(int v) {
    if (v < n) return x[v];
    if (v == n) return c[0];
    if (v < n + 1 + p_own) return c[1 + (v - n - 1)];
    int base = n + 1 + p_own;
    int slot = p_own;
    for (std::size_t s = 0; s < nb_index.size(); ++s) {
      if (v < base + n) return nb_state[s][v - base];
      if (v < base + n + nb_p[s]) return c[1 + slot + (v - base - n)];
      base += n + nb_p[s];
      slot += nb_p[s];
    }
    std::abort();
  }
};

void Build(Fixture& f, int n, std::shared_ptr<const BacksteppingRegressor> reg, int neighbours, unsigned seed,
           double weight_scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  AdaptiveBacksteppingOptions o;
  o.order = n;
  o.k.assign(n, 0.0);
  for (int q = 0; q < n; ++q) o.k[q] = 0.5 + 0.3 * q;
  o.gamma_theta = 1.3;
  o.gamma_neighbour = 0.7;
  std::vector<AdaptiveBacksteppingController::Neighbour> nbs;
  f.n = n;
  f.p_own = reg->parameter_count();
  for (int s = 0; s < neighbours; ++s) {
    nbs.push_back({s + 1, reg});
    f.nb_index.push_back(s + 1);
    f.nb_p.push_back(reg->parameter_count());
    f.nb_state.push_back(Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); }));
    f.weight.push_back(weight_scale * (0.5 + 0.5 * s));
  }
  ASSERT_EQ(f.controller.Setup(o, reg, nbs), Status::kSolved) << f.controller.setup_message();
  f.x = Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); });
  f.c = Eigen::VectorXd::NullaryExpr(f.controller.controller_state_size(), [&]() { return u(rng); });
}

// ∂α_p/∂ξ from automatic differentiation vs central differences of α_p.
void ExpectGradientMatchesFiniteDifferences(Fixture& f, int p, double tol) {
  const int K = f.controller.variable_count();
  Eigen::VectorXd g(K);
  ASSERT_EQ(f.controller.VirtualControlGradient(p, f.Inputs(), f.c, g), Status::kSolved);
  for (int v = 0; v < K; ++v) {
    double& var = f.Variable(v);
    const double saved = var;
    const double h = 1e-5 * std::max(1.0, std::abs(saved));
    var = saved + h;
    const double up = f.controller.VirtualControl(p, f.Inputs(), f.c);
    var = saved - h;
    const double down = f.controller.VirtualControl(p, f.Inputs(), f.c);
    var = saved;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(g[v], fd, tol * std::max(1.0, std::abs(fd))) << "p = " << p << ", variable " << v;
  }
}

TEST(AdaptiveBacksteppingController, SecondOrderMatchesHandDerivedFormulas) {
  // n = 2, complete digraph on 4 agents (3 in-neighbours), as in Section 3.5.
  Fixture f;
  Build(f, 2, Manipulator(), 3, 11);
  const double k1 = 0.5, k2 = 0.8;
  const double x1 = f.x[0], x2 = f.x[1], z = f.c[0], th = f.c[1];
  double sum_a = 0, zdot = 0, nb_vel = 0;
  for (int s = 0; s < 3; ++s) {
    sum_a += f.weight[s];
    zdot -= f.weight[s] * (x1 - f.nb_state[s][0]);
    nb_vel += f.weight[s] * f.nb_state[s][1];
  }
  const double e1 = x1 - z;
  const double alpha1 = -k1 * e1 + zdot;  // (3.9) with φ_1 = 0
  EXPECT_NEAR(f.controller.VirtualControl(1, f.Inputs(), f.c), alpha1, 1e-14);
  // ∂α_1: x_{i,1}: −k1 − Σa; z: k1; x_{j,1}: a_j; all else 0.
  Eigen::VectorXd g(f.controller.variable_count());
  ASSERT_EQ(f.controller.VirtualControlGradient(1, f.Inputs(), f.c, g), Status::kSolved);
  EXPECT_NEAR(g[0], -k1 - sum_a, 1e-14);
  EXPECT_NEAR(g[2], k1, 1e-14);
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(g[4 + 3 * s], f.weight[s], 1e-14);
  // (3.16) with the ż term: α_2 = −e1 − k2 e2 + ∂α1/∂x1 x2 + Σ a_j x_{j,2} + k1 ż − θ̂ sin x1.
  const double e2 = x2 - alpha1;
  const double alpha2 = -e1 - k2 * e2 + (-k1 - sum_a) * x2 + nb_vel + k1 * zdot - th * std::sin(x1);
  EXPECT_NEAR(f.controller.VirtualControl(2, f.Inputs(), f.c), alpha2, 1e-13);

  // Evaluate(): v (3.38) and the adaptation laws (3.39) by hand.
  Eigen::VectorXd cdot(f.controller.controller_state_size());
  AdaptiveBacksteppingEvaluation ev;
  const double t = 0.7;
  ASSERT_EQ(f.controller.Evaluate(f.Inputs(t), f.c, cdot, &ev), Status::kSolved);
  const int slots = 1 + 3;  // θ̂_i and three θ̂_ij
  const double psi = f.c[1 + slots], dh = f.c[2 + slots], ph = f.c[3 + slots];
  const double eta = 0.2 * std::exp(-0.01 * t);
  const double abar = dh * std::tanh(e2 / eta) - alpha2;
  const double v = -(1.5) * (abar * psi * std::tanh(e2 * abar * psi / eta) + ph * std::tanh(e2 * ph / eta));
  EXPECT_NEAR(ev.v, v, 1e-12);
  EXPECT_NEAR(ev.e[0], e1, 1e-15);
  EXPECT_NEAR(ev.e[1], e2, 1e-13);
  EXPECT_NEAR(cdot[0], zdot, 1e-15);
  EXPECT_NEAR(cdot[1], 1.3 * std::sin(x1) * e2, 1e-13);              // Γ τ_{i,2}, τ_{i,2} = sin(x1) e2
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(cdot[2 + s], 0.0, 1e-15);  // φ_{j,1} = 0 → τ_ij = 0
  EXPECT_NEAR(cdot[1 + slots], e2 * abar, 1e-12);
  EXPECT_NEAR(cdot[2 + slots], 0.1 * e2 * std::tanh(e2 / eta), 1e-13);
  EXPECT_NEAR(cdot[3 + slots], std::abs(e2), 1e-13);
}

TEST(AdaptiveBacksteppingController, ThesisFormulaWithoutAuxiliaryDerivative) {
  // include_auxiliary_derivative = false reproduces (3.16) as printed: α_2 lacks k1 ż.
  Fixture f;
  Build(f, 2, Manipulator(), 3, 5);
  AdaptiveBacksteppingOptions o = f.controller.options();
  const double with = f.controller.VirtualControl(2, f.Inputs(), f.c);
  o.include_auxiliary_derivative = false;
  std::vector<AdaptiveBacksteppingController::Neighbour> nbs;
  for (int s = 0; s < 3; ++s) nbs.push_back({s + 1, Manipulator()});
  ASSERT_EQ(f.controller.Setup(o, Manipulator(), nbs), Status::kSolved);
  double zdot = 0;
  for (int s = 0; s < 3; ++s) zdot -= f.weight[s] * (f.x[0] - f.nb_state[s][0]);
  EXPECT_NEAR(with - f.controller.VirtualControl(2, f.Inputs(), f.c), 0.5 * zdot, 1e-13);
}

TEST(AdaptiveBacksteppingController, SecondOrderGradientMatchesFiniteDifferences) {
  Fixture f;
  Build(f, 2, Manipulator(), 3, 3);
  ExpectGradientMatchesFiniteDifferences(f, 1, 1e-8);
}

TEST(AdaptiveBacksteppingController, ThirdOrderGradientsMatchFiniteDifferences) {
  // α_2's gradient needs second derivatives of α_1 (two nested levels).
  Fixture f;
  Build(f, 3, ThirdOrder(), 2, 7);
  ExpectGradientMatchesFiniteDifferences(f, 1, 1e-8);
  ExpectGradientMatchesFiniteDifferences(f, 2, 1e-7);
}

TEST(AdaptiveBacksteppingController, FourthOrderGradientsMatchFiniteDifferences) {
  // α_3's gradient needs third derivatives of α_1 (three nested levels).
  Fixture f;
  Build(f, 4, FourthOrder(), 1, 9);
  EXPECT_EQ(f.controller.variable_count(), 4 + 1 + 1 + 5);
  ExpectGradientMatchesFiniteDifferences(f, 1, 1e-8);
  ExpectGradientMatchesFiniteDifferences(f, 2, 1e-7);
  ExpectGradientMatchesFiniteDifferences(f, 3, 1e-6);
}

TEST(AdaptiveBacksteppingController, SetupRejectsWhatItCannotRun) {
  AdaptiveBacksteppingController c;
  AdaptiveBacksteppingOptions o;
  o.order = 5;
  o.k.assign(5, 1.0);
  EXPECT_EQ(c.Setup(o, Manipulator(), {}), Status::kInvalidInput);
  EXPECT_NE(c.setup_message().find("order must be in 1..4"), std::string::npos) << c.setup_message();

  o.order = 3;
  o.k.assign(3, 1.0);
  EXPECT_EQ(c.Setup(o, Manipulator(), {}), Status::kInvalidInput);  // regressor of order 2
  EXPECT_NE(c.setup_message().find("expects a regressor of order 3, got 2"), std::string::npos);

  // Order 4 capacity is 12 variables: 4 + 1 + 1 + 2·(4 + 1) = 16 is too many.
  o.order = 4;
  o.k.assign(4, 1.0);
  EXPECT_EQ(c.Setup(o, FourthOrder(), {{1, FourthOrder()}, {2, FourthOrder()}}), Status::kInvalidInput);
  EXPECT_NE(c.setup_message().find("needs 16 variables, more than the capacity 12"), std::string::npos)
      << c.setup_message();

  o.order = 2;
  o.k = {0.5, -1.0};
  EXPECT_EQ(c.Setup(o, Manipulator(), {}), Status::kInvalidInput);
  o.k = {0.5, 0.5};
  o.trigger.relative_threshold = 1.0;
  EXPECT_EQ(c.Setup(o, Manipulator(), {}), Status::kInvalidInput);
  EXPECT_NE(c.setup_message().find("relative_threshold"), std::string::npos);
}

TEST(AdaptiveBacksteppingController, StepIsAllocationFreeAndHoldsBetweenEvents) {
  for (int n : {2, 3}) {
    Fixture f;
    if (n == 2) {
      Build(f, 2, Manipulator(), 3, 21);
    } else {
      Build(f, 3, ThirdOrder(), 2, 21);
    }
    Eigen::VectorXd u(1);
    std::vector<AgentInputs> inputs;
    for (int k = 0; k < 50; ++k) inputs.push_back(f.Inputs(1e-3 * k));
    const long before = concord::testing::AllocationCount();
    Status worst = Status::kSolved;
    for (int k = 0; k < 50; ++k) {
      f.x[0] += 1e-3;  // the plant moves
      const Status s = f.controller.Step(inputs[k], u);
      if (s != Status::kSolved) worst = s;
    }
    const long after = concord::testing::AllocationCount();
    EXPECT_EQ(worst, Status::kSolved);
    EXPECT_EQ(after - before, 0) << "Step() allocated at order " << n;
    // The held input equals the candidate of the last event.
    const auto& trig = f.controller.trigger();
    EXPECT_GE(trig.events(), 1);
    EXPECT_EQ(u[0], trig.held());
  }
}

TEST(AdaptiveBacksteppingController, StepRejectsAMismatchedNeighbourList) {
  Fixture f;
  Build(f, 2, Manipulator(), 3, 2);
  AgentInputs in = f.Inputs();
  f.messages[1].index = 7;  // not the in-neighbour given at Setup()
  Eigen::VectorXd u(1);
  EXPECT_EQ(f.controller.Step(in, u), Status::kInvalidInput);
  EXPECT_EQ(u[0], 0.0);  // safe input before any event
}

// Step() is forward Euler of ċ between calls, from the state set by
// set_controller_state() as given (no stale derivative, not the initial state).
TEST(AdaptiveBacksteppingController, StepIsEulerBetweenCallsFromAStateSetByTheCaller) {
  Fixture f;
  Build(f, 2, Manipulator(), 3, 5);
  const int m = f.controller.controller_state_size();
  Eigen::VectorXd u(1), c_dot(m), c_dot1(m);
  AdaptiveBacksteppingEvaluation ev;
  f.controller.set_controller_state(f.c);  // before the first Step(): used instead of c(0)
  ASSERT_EQ(f.controller.Step(f.Inputs(0.1), u), Status::kSolved);
  EXPECT_EQ(f.controller.controller_state(), f.c);
  ASSERT_EQ(f.controller.Evaluate(f.Inputs(0.1), f.c, c_dot, &ev), Status::kSolved);
  EXPECT_EQ(f.controller.last_evaluation().v, ev.v);
  // The next step moves c by Δt·ċ(t_0).
  ASSERT_EQ(f.controller.Step(f.Inputs(0.15), u), Status::kSolved);
  const Eigen::VectorXd c1 = f.c + 0.05 * c_dot;
  EXPECT_LT((f.controller.controller_state() - c1).cwiseAbs().maxCoeff(), 1e-15);
  // A state set between steps is where the next step evaluates, with no Euler move.
  const Eigen::VectorXd c2 = f.c.reverse();
  f.controller.set_controller_state(c2);
  ASSERT_EQ(f.controller.Step(f.Inputs(0.3), u), Status::kSolved);
  EXPECT_EQ(f.controller.controller_state(), c2);
  ASSERT_EQ(f.controller.Evaluate(f.Inputs(0.3), c2, c_dot1, &ev), Status::kSolved);
  EXPECT_EQ(f.controller.last_evaluation().v, ev.v);
}

}  // namespace
}  // namespace concord::online
