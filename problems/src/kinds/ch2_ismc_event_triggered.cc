// Controller kind `ismc_event_triggered` (Chapter 2): event-triggered
// integral sliding-mode scaled consensus, design by Theorem 2.1 / LMI (2.19).
// Issue 5 extends this schema; its designer and simulator register separately.

#include "concord/problems/input_error.h"
#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

const bool kRegistered = [] {
  ControllerKind k;
  k.name = "ismc_event_triggered";
  k.chapter = 2;
  k.title = "event-triggered integral sliding-mode scaled consensus (Theorem 2.1)";
  k.model_kinds = {"linear_delay_discrete"};
  k.graph_requirement = GraphRequirement::kUndirectedConnected;  // Section 2.2: the graph is undirected
  k.design_issue = 5;
  k.simulate_issue = 5;
  Schema& c = k.controller;
  c.Vector("scales", "N", "scales α_i of Definition 2.1 (non-zero)").Required();
  c.Number("epsilon", "event threshold ε of trigger (2.10) used in simulation")
      .NonNegative()
      .DefaultDoc("design.epsilon, or epsilon_max when (2.19) has no certificate there");
  c.Matrix("Omega", "m", "m", "Ω of the reaching law (2.28), symmetric positive definite (not given in the thesis)")
      .Symmetric()
      .Required();
  c.Number("phi", "boundary-layer width φ of sat(·) in (2.28) (not given in the thesis)").Positive().Required();
  c.Number("disturbance_bound", "ω̄: ‖w_i(k)‖ ≤ ω̄, gives ρ_i = ω̄‖MD‖ in (2.28) (not given in the thesis)")
      .Positive()
      .Required();
  c.String("gain", "designed: the certified design; thesis: the printed K with Ψ = I (uncertified)")
      .Choices({"designed", "thesis"})
      .Default("designed");
  c.Matrix("thesis_K", "m", "n", "the gain printed in Section 2.4").DefaultDoc("absent");
  c.Number("thesis_gamma", "the H∞ index printed in Section 2.4").DefaultDoc("absent");
  c.Bool("periodic_comparison", "also run the periodic (transmit every step) controller of Figs. 2.5–2.6")
      .Default(true);
  Schema& d = k.design;
  d.Number("epsilon", "event threshold ε in LMI (2.19)").NonNegative().Required();
  d.Number("tau_max", "delay bound τ_M in LMI (2.19) (a real number)").NonNegative().Required();
  d.String("M", "M with M B = I: pseudo_inverse = (BᵀB)⁻¹Bᵀ").Choices({"pseudo_inverse"}).Default("pseudo_inverse");
  d.String("eigenvalues", "Laplacian eigenvalues (2.19) must hold for: extreme = smallest and largest non-zero")
      .Choices({"extreme", "all_nonzero"})
      .Default("extreme");
  d.Int("search_evaluations", "objective evaluations of each NLopt gain search (analysis condition)")
      .Positive()
      .Default(60);
  d.String("objective",
           "min_gamma: the smallest γ at (epsilon, tau_max), the thesis' design; max_epsilon: the gain certifying "
           "the largest ε at tau_max (fewest transmissions); front: ε_max over front_tau_max and γ(ε) at tau_max, "
           "the gains file carrying the knee of γ(ε)")
      .Choices({"min_gamma", "max_epsilon", "front"})
      .Default("min_gamma");
  d.Matrix("start_K", "m", "n", "one more start of the gain searches (e.g. a front's knee gain)").DefaultDoc("absent");
  d.Int("max_epsilon_evaluations", "SDP solves of the search over K at each ε probe of max_epsilon and front")
      .Positive()
      .Default(24);
  d.Vector("front_tau_max", "any", "front: the τ_M grid (increasing, > 0)")
      .Positive()
      .Default(nlohmann::json::array({0.25, 0.5, 0.75, 1.0}));
  d.Int("front_epsilon_points", "front: points of γ(ε) at tau_max, ε_j = ε_max·j/points").Positive().Default(4);
  d.Int("front_evaluations", "front: objective evaluations of the γ search at each ε_j").Positive().Default(20);
  k.check = [](const Problem& p) {
    const auto& scales = p.controller["scales"];
    for (size_t i = 0; i < scales.size(); ++i)
      if (scales[i].get<double>() == 0.0)
        throw InputError(p.source + ": controller.scales[" + std::to_string(i) +
                         "]: scales must be non-zero (Definition 2.1), got 0");
  };
  return RegisterControllerKind(std::move(k));
}();

}  // namespace
}  // namespace concord::problems
