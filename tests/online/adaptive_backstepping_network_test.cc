// The continuous-time closed loop of Chapter 3 (Section 3.5 data): four
// manipulators (3.49) behind backlash-like hysteresis (3.50) on the complete
// digraph, event-triggered adaptive backstepping (3.38)/(3.39)/(3.29).
// Checked: event instants located to the stated tolerance and agreeing with an
// independent fine fixed-step RK4 run with sampled trigger checks; consensus
// (the output spread shrinks) with far fewer updates than periodic sampling;
// a third-order network (general n) converging too.

#include "concord/online/adaptive_backstepping_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "concord/models/robotic_manipulator.h"

namespace concord::online {
namespace {

using backstepping::C;
template <class T>
using Bare = std::remove_cv_t<std::remove_pointer_t<T>>;

std::shared_ptr<const BacksteppingRegressor> ManipulatorRegressor() {
  return MakeBacksteppingRegressor(2, 1, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::sin;
    phi[0] = q == 2 ? S(sin(x[0])) : C<S>(0.0);
  });
}

std::vector<BacksteppingAgentSetup> ThesisAgents() {
  const double a[4] = {2, 2.2, 2.4, 2.5}, c[4] = {0.5, 0.6, 0.4, 0.7}, H[4] = {1, 1, 0.9, 0.8};
  const double x0[4][2] = {{-0.1, 0.3}, {0.2, 0.5}, {-0.4, -0.6}, {0.5, 0.5}};
  std::vector<BacksteppingAgentSetup> agents(4);
  for (int i = 0; i < 4; ++i) {
    auto& s = agents[i];
    s.plant = std::make_shared<models::RoboticManipulator>(models::ThesisManipulatorParameters(i));
    s.regressor = ManipulatorRegressor();
    s.hysteresis = {a[i], c[i], H[i]};
    s.x0 = Eigen::Vector2d(x0[i][0], x0[i][1]);
    AdaptiveBacksteppingOptions& o = s.controller;
    o.order = 2;
    o.k = {0.5, 0.5};
    o.rho = 0.1;
    o.gamma_psi = o.zeta = o.gamma_theta = o.gamma_neighbour = 1.0;
    o.trigger.relative_threshold = 0.5;
    o.trigger.absolute_threshold = 1.0;
    o.trigger.decay_rate_per_s = 1.0;
    o.eta_initial = 0.2;
    o.eta_decay_per_s = 0.01;
  }
  return agents;
}

TEST(AdaptiveBacksteppingNetwork, FirstEventsAgreeWithFineFixedStepSimulation) {
  const auto agents = ThesisAgents();
  const models::Graph graph = models::MakeComplete(4, true);
  AdaptiveBacksteppingNetworkOptions o;
  o.horizon_s = 0.5;
  o.event_time_tolerance_s = 1e-10;
  const auto r = SimulateAdaptiveBacksteppingNetwork(graph, agents, o);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  EXPECT_LE(r.max_event_bracket_s, 1e-10);
  EXPECT_EQ(r.unconverged_event_locations, 0);
  double first = 1e9;
  int first_agent = -1;
  ASSERT_GT(r.total_events, 4) << "no event after t0 within the horizon";
  for (int i = 0; i < 4; ++i) {
    if (r.agents[i].event_times.size() >= 2 && r.agents[i].event_times[1] < first) {
      first = r.agents[i].event_times[1];
      first_agent = i;
    }
  }

  // Independent: RK4 with h = 1e-5 s on the same closed loop, trigger checked at every step.
  std::vector<AdaptiveBacksteppingController> ctl(4);
  std::vector<models::BacklashHysteresis> hyst;
  for (int i = 0; i < 4; ++i) {
    std::vector<AdaptiveBacksteppingController::Neighbour> nbs;
    for (int j = 0; j < 4; ++j) {
      if (j != i) nbs.push_back({j, agents[j].regressor});
    }
    ASSERT_EQ(ctl[i].Setup(agents[i].controller, agents[i].regressor, nbs), Status::kSolved);
    hyst.emplace_back(agents[i].hysteresis);
    hyst.back().Reset(0.0, 0.0);
  }
  const int cs = ctl[0].controller_state_size();
  const int block = 2 + cs;
  Eigen::VectorXd X(4 * block);
  for (int i = 0; i < 4; ++i) {
    X.segment(i * block, 2) = agents[i].x0;
    ctl[i].InitialControllerState(agents[i].x0.data(), X.segment(i * block + 2, cs));
  }
  double w[4], u[4];
  auto eval = [&](double t, const Eigen::VectorXd& S, int i, Eigen::Ref<Eigen::VectorXd> cdot) {
    std::vector<NeighbourMessage> msgs;
    for (int j = 0; j < 4; ++j) {
      if (j != i) msgs.push_back({j, 1.0, S.data() + j * block});
    }
    AgentInputs in;
    in.time_s = t;
    in.state = S.data() + i * block;
    in.neighbours = msgs;
    AdaptiveBacksteppingEvaluation ev;
    EXPECT_EQ(ctl[i].Evaluate(in, S.segment(i * block + 2, cs), cdot, &ev), Status::kSolved);
    return ev.v;
  };
  Eigen::VectorXd scratch(cs);
  for (int i = 0; i < 4; ++i) {
    w[i] = eval(0.0, X, i, scratch);
    u[i] = hyst[i].Advance(w[i]);
  }
  auto f = [&](double t, const Eigen::VectorXd& S, Eigen::VectorXd& D) {
    for (int i = 0; i < 4; ++i) {
      eval(t, S, i, D.segment(i * block + 2, cs));
      const Eigen::VectorXd ui = Eigen::VectorXd::Constant(1, u[i]);
      agents[i].plant->Derivative(t, S.segment(i * block, 2), ui, D.segment(i * block, 2));
    }
  };
  const double h = 1e-5;
  Eigen::VectorXd k1(X.size()), k2(X.size()), k3(X.size()), k4(X.size());
  double t = 0, rk_first = -1;
  int rk_agent = -1;
  while (t < 0.5 && rk_first < 0) {
    f(t, X, k1);
    Eigen::VectorXd s = X + h / 2 * k1;
    f(t + h / 2, s, k2);
    s = X + h / 2 * k2;
    f(t + h / 2, s, k3);
    s = X + h * k3;
    f(t + h, s, k4);
    X += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
    for (int i = 0; i < 4 && rk_first < 0; ++i) {
      if (EventTriggerFunction(agents[i].controller.trigger, t, eval(t, X, i, scratch), w[i]) >= 0) {
        rk_first = t;
        rk_agent = i;
      }
    }
  }
  std::printf(
      "first event after t0: located %.12f s (agent %d), fixed-step RK4 h=1e-5 with sampled check %.6f s (agent %d)\n",
      first, first_agent, rk_first, rk_agent);
  ASSERT_GT(rk_first, 0.0);
  EXPECT_EQ(rk_agent, first_agent);
  // The sampled check fires at the first grid point at or after the crossing.
  EXPECT_LE(first, rk_first + 1e-9);
  EXPECT_GT(first, rk_first - h - 1e-9);
}

TEST(AdaptiveBacksteppingNetwork, ThesisScenarioApproachesConsensusWithFewUpdates) {
  // Horizon 40 s (the thesis states none; docs/thesis_notes.md: at least 30 s).
  auto agents = ThesisAgents();
  AdaptiveBacksteppingNetworkOptions o;
  o.horizon_s = 40.0;
  const auto r = SimulateAdaptiveBacksteppingNetwork(models::MakeComplete(4, true), agents, o);
  std::printf("thesis ch3, with dalpha/dz: %s\n", r.Summary().c_str());
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  EXPECT_TRUE(r.all_finite);
  EXPECT_EQ(r.controller_failures, 0);
  // Initial spread of the outputs is 0.9 rad (−0.4 … 0.5); docs/thesis_notes.md: the spread
  // stalls around 1e-4–1e-3 rad under gravity until η_i has decayed.
  EXPECT_LT(r.final_output_disagreement, 5e-3) << r.Summary();
  EXPECT_LT(r.max_output_disagreement_last_second, 5e-3) << r.Summary();
  EXPECT_LT(r.total_events, r.periodic_updates / 20) << r.Summary();
  EXPECT_GT(r.min_inter_event_s, 0.0);
  EXPECT_LE(r.max_event_bracket_s, o.event_time_tolerance_s);
  EXPECT_EQ(r.unconverged_event_locations, 0);
  // Event times are located, not on a grid: some lie off the 1 ms grid.
  int off_grid = 0;
  for (const auto& a : r.agents) {
    for (double te : a.event_times) {
      if (std::abs(te * 1e3 - std::round(te * 1e3)) > 1e-6) ++off_grid;
    }
  }
  EXPECT_GT(off_grid, 0);

  // As printed (without (∂α_{i,1}/∂z_i) ż_i): also converges (docs/thesis_notes.md).
  for (auto& a : agents) a.controller.include_auxiliary_derivative = false;
  const auto q = SimulateAdaptiveBacksteppingNetwork(models::MakeComplete(4, true), agents, o);
  std::printf("thesis ch3, as printed:     %s\n", q.Summary().c_str());
  ASSERT_EQ(q.status, Status::kSolved) << q.Summary();
  EXPECT_LT(q.final_output_disagreement, 5e-3) << q.Summary();
}

TEST(AdaptiveBacksteppingNetwork, SampledDataLoopThroughStepAndMessages) {
  // The embedded use: each agent's controller is stepped every 1 ms through
  // AgentController::Step() with its in-neighbours' latest messages
  // (WriteMessage()), its own state kept inside (forward Euler between
  // calls); the trigger is checked at the samples; plants by RK4 with the
  // actuator output held over the period.
  const auto agents = ThesisAgents();
  std::vector<AdaptiveBacksteppingController> ctl(4);
  std::vector<models::BacklashHysteresis> hyst;
  for (int i = 0; i < 4; ++i) {
    std::vector<AdaptiveBacksteppingController::Neighbour> nbs;
    for (int j = 0; j < 4; ++j) {
      if (j != i) nbs.push_back({j, agents[j].regressor});
    }
    ASSERT_EQ(ctl[i].Setup(agents[i].controller, agents[i].regressor, nbs), Status::kSolved);
    hyst.emplace_back(agents[i].hysteresis);
    hyst.back().Reset(0.0, 0.0);
  }
  std::vector<Eigen::VectorXd> x(4), msg(4, Eigen::VectorXd::Zero(2));
  for (int i = 0; i < 4; ++i) x[i] = agents[i].x0;
  for (int i = 0; i < 4; ++i) msg[i] = x[i];
  const double h = 1e-3;
  double u_act[4] = {0, 0, 0, 0}, w_prev[4] = {0, 0, 0, 0};
  Eigen::VectorXd u(1);
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * h;
    for (int i = 0; i < 4; ++i) {
      std::vector<NeighbourMessage> m;
      for (int j = 0; j < 4; ++j) {
        if (j != i) m.push_back({j, 1.0, msg[j].data()});
      }
      AgentInputs in;
      in.time_s = t;
      in.state = x[i].data();
      in.neighbours = m;
      ASSERT_EQ(ctl[i].Step(in, u), Status::kSolved) << "t = " << t;
      if (k == 0 || u[0] != w_prev[i]) u_act[i] = hyst[i].Advance(u[0]);  // jump (3.3) at an event
      w_prev[i] = u[0];
    }
    for (int i = 0; i < 4; ++i) ctl[i].WriteMessage(msg[i]);
    for (int i = 0; i < 4; ++i) {  // RK4 over [t, t + h] with u held
      const Eigen::VectorXd ui = Eigen::VectorXd::Constant(1, u_act[i]);
      auto f = [&](double s, const Eigen::VectorXd& xs) { return agents[i].plant->Derivative(s, xs, ui); };
      const Eigen::VectorXd k1 = f(t, x[i]), k2 = f(t + h / 2, x[i] + h / 2 * k1), k3 = f(t + h / 2, x[i] + h / 2 * k2),
                            k4 = f(t + h, x[i] + h * k3);
      x[i] += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  double lo = 1e9, hi = -1e9;
  long events = 0;
  for (int i = 0; i < 4; ++i) {
    lo = std::min(lo, x[i][0]);
    hi = std::max(hi, x[i][0]);
    events += ctl[i].trigger().events();
  }
  std::printf("sampled-data loop (1 ms, 20 s): output spread %.3g, %ld events vs 80004 samples\n", hi - lo, events);
  EXPECT_LT(hi - lo, 5e-3);
  EXPECT_LT(events, 80004 / 20);
}

// Third-order agents (3.1) with n = 3: φ_1 = (sin x_1, 0), φ_2 = 0,
// φ_3 = (0, sin x_2), θ_i = (0.4, −0.6)·(1 + 0.1 i), b_i = 1 + 0.2 i,
// d_i = 0.1 sin t; hysteresis with c > H; complete digraph on three agents.
std::shared_ptr<const BacksteppingRegressor> ThirdOrderRegressor() {
  return MakeBacksteppingRegressor(3, 2, [](int q, const auto* x, auto* phi) {
    using S = Bare<decltype(x)>;
    using std::sin;
    phi[0] = q == 1 ? S(sin(x[0])) : C<S>(0.0);
    phi[1] = q == 3 ? S(sin(x[1])) : C<S>(0.0);
  });
}

TEST(AdaptiveBacksteppingNetwork, PlantFromTheControllersRegressor) {
  // The plant model (models::StrictFeedbackPlant) evaluates the same φ the
  // controller is given: ẋ = (x_2 + 0.4 sin x_1, x_3, 1.2 u − 0.6 sin x_2 + d).
  const auto plant = MakeStrictFeedbackPlant(ThirdOrderRegressor(), Eigen::Vector2d(0.4, -0.6), 1.2,
                                             [](double, const Eigen::Ref<const Eigen::VectorXd>&) { return 0.05; });
  ASSERT_EQ(plant->order(), 3);
  const Eigen::VectorXd xdot =
      plant->Derivative(0.0, Eigen::Vector3d(0.3, -0.5, 0.7), Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_DOUBLE_EQ(xdot[0], -0.5 + 0.4 * std::sin(0.3));
  EXPECT_DOUBLE_EQ(xdot[1], 0.7);
  EXPECT_NEAR(xdot[2], 2.4 - 0.6 * std::sin(-0.5) + 0.05, 1e-15);
  EXPECT_THROW(MakeStrictFeedbackPlant(ThirdOrderRegressor(), Eigen::Vector3d::Zero(), 1.0), std::invalid_argument);
  EXPECT_THROW(MakeStrictFeedbackPlant(nullptr, Eigen::Vector2d::Zero(), 1.0), std::invalid_argument);
  EXPECT_THROW(PlantRegressor(nullptr), std::invalid_argument);
}

TEST(AdaptiveBacksteppingNetwork, ThirdOrderNetworkReachesConsensus) {
  std::vector<BacksteppingAgentSetup> agents(3);
  const double x0[3][3] = {{0.6, 0.0, 0.0}, {-0.3, 0.2, 0.0}, {0.1, -0.2, 0.1}};
  for (int i = 0; i < 3; ++i) {
    auto& s = agents[i];
    s.regressor = ThirdOrderRegressor();
    s.plant =
        MakeStrictFeedbackPlant(s.regressor, Eigen::Vector2d(0.4, -0.6) * (1 + 0.1 * i), 1.0 + 0.2 * i,
                                [](double t, const Eigen::Ref<const Eigen::VectorXd>&) { return 0.1 * std::sin(t); });
    s.hysteresis = {2.0, 1.0 + 0.1 * i, 0.5};
    s.x0 = Eigen::Vector3d(x0[i][0], x0[i][1], x0[i][2]);
    s.controller.order = 3;
    s.controller.k = {1.0, 1.0, 1.0};
    s.controller.trigger.relative_threshold = 0.3;
    s.controller.trigger.absolute_threshold = 0.5;
    s.controller.trigger.decay_rate_per_s = 0.5;
  }
  AdaptiveBacksteppingNetworkOptions o;
  o.horizon_s = 20.0;
  const auto r = SimulateAdaptiveBacksteppingNetwork(models::MakeComplete(3, true), agents, o);
  std::printf("third order: %s\n", r.Summary().c_str());
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  EXPECT_TRUE(r.all_finite);
  EXPECT_LT(r.final_output_disagreement, 0.05) << r.Summary();  // from 0.9
  EXPECT_LT(r.total_events, r.periodic_updates / 5);
  EXPECT_GT(r.min_inter_event_s, 0.0);
}

}  // namespace
}  // namespace concord::online
