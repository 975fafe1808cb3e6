// Controller kind `rbfnn_fault_tolerant` (Chapter 4): RBFNN fault-tolerant
// leader-follower consensus under asymmetric output constraints. Issue 8
// extends this schema.

#include "concord/problems/scenario_registry.h"
#include "kinds/rbf_schema.h"

namespace concord::problems {
namespace {

const bool kRegistered = [] {
  ControllerKind k;
  k.name = "rbfnn_fault_tolerant";
  k.chapter = 4;
  k.title = "RBFNN fault-tolerant leader-follower consensus under asymmetric output constraints";
  k.model_kinds = {"reactor_ch4"};
  k.graph_requirement = GraphRequirement::kSpanningTreeFromLeader;  // Assumption 4.1
  k.needs_leader = true;
  k.design_issue = 0;
  k.simulate_issue = 8;
  Schema& c = k.controller;
  c.Number("k_a", "lower bound: x_{i,1} > −k_a (4.2)").Positive().Required();
  c.Number("k_b", "upper bound: x_{i,1} < k_b (4.2)").Positive().Required();
  c.Number("k_a_bar", "k̄_a of the transformation (4.4)").Required();
  c.Number("k_b_bar", "k̄_b of the transformation (4.4)").Required();
  c.Vector("c", "any", "gains c_{i,1}, …, c_{i,n} of (4.14), (4.18), (4.22)").Positive().Required();
  c.Number("mu", "μ_i").Positive().Required();
  c.Number("tau", "τ_i").Positive().Required();
  c.Number("kappa", "κ_i").Positive().Required();
  c.Number("delta", "δ_i").Positive().Required();
  c.Number("epsilon", "ε_i").Positive().Required();
  c.Map("rbf", internal::RbfSchema(), "RBF network of Section 4.4").Required();
  // Not given by the thesis (issue 8; see rbfnn_fault_tolerant_controller.h).
  c.Number("theta_hat0", "initial estimate θ̂_i(0) of (4.13)").NonNegative().Default(0.0);
  c.Number("vartheta_hat0", "initial estimate ϑ̂_i(0) of (4.33) (estimates 1/λ_i > 0)").Default(1.0);
  c.String("last_step_coupling",
           "coupling term of (4.26) for n = 2: lyapunov = (d_i + b_i)ψ_{i,1} z_{i,1} (cancels the cross term of "
           "(4.15)); as_printed = z_{i,1}")
      .Choices({"lyapunov", "as_printed"})
      .Default("lyapunov");
  return RegisterControllerKind(std::move(k));
}();

}  // namespace
}  // namespace concord::problems
