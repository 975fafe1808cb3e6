// Controller kind `adaptive_backstepping_event_triggered` (Chapter 3):
// event-triggered adaptive backstepping leaderless consensus with
// backlash-like hysteresis. Issue 7 extends this schema.

#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

const bool kRegistered = [] {
  ControllerKind k;
  k.name = "adaptive_backstepping_event_triggered";
  k.chapter = 3;
  k.title = "event-triggered adaptive backstepping leaderless consensus with backlash-like hysteresis";
  k.model_kinds = {"manipulator", "strict_feedback_3rd_example"};  // the latter: problems/src/chapter3_scenario.cc
  k.graph_requirement = GraphRequirement::kStronglyConnected;      // Assumption 3.1
  k.design_issue = 0;                                              // no offline design in Chapter 3
  k.simulate_issue = 7;
  Schema& c = k.controller;
  c.Vector("k", "any", "backstepping gains k_1, …, k_n of (3.9), (3.37) (one per order)").Positive().Required();
  c.Number("rho", "ρ_i of the tuning functions").Positive().Required();
  c.Number("gamma", "γ_i adaptation gain").Positive().Required();
  c.Number("zeta", "ζ_i adaptation gain").Positive().Required();
  c.Number("Gamma", "Γ_i adaptation gain").Positive().Required();
  c.Number("Gamma_neighbour", "Γ_ij, gain of the neighbour estimates θ̂_ij (3.21) (default: Gamma)").Positive();
  c.Number("mu", "μ_i of the trigger threshold μ_i e^{−α t} (3.29)").Positive().Required();
  c.Number("alpha", "α, decay rate (1/s) of the trigger threshold μ_i e^{−α t} (3.29)").Positive().Required();
  c.Number("epsilon", "trigger threshold ε_i (= δ_i of (3.29) = σ_i of (3.38))").Positive().Required();
  c.Number("eta0", "η_i(t) = eta0 · exp(−eta_decay · t)").Positive().Required();
  c.Number("eta_decay", "decay rate of η_i(t), 1/s").NonNegative().Required();
  c.Bool("include_dalpha_dz", "add (∂α_{i,1}/∂z_i) ż_i, which (3.15)–(3.37) leave out (see docs/thesis_notes.md)").Default(true);
  c.Number("dwell_time_s", "minimum time between events (0: none, the thesis' rule)").NonNegative().Default(0.0);
  c.Number("periodic_period_s", "sampling period of the periodic comparison (periodic_updates)")
      .Positive()
      .Default(0.001);
  c.Number("event_time_tolerance_s", "trigger instants are located to this tolerance").Positive().Default(1e-9);
  return RegisterControllerKind(std::move(k));
}();

}  // namespace
}  // namespace concord::problems
