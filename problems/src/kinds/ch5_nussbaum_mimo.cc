// Controller kind `nussbaum_mimo` (Chapter 5): MIMO leader-follower consensus
// with unknown control directions (Nussbaum gains) and time-varying
// asymmetric output constraints. Issue 9 extends this schema.

#include "concord/online/nussbaum_gain.h"
#include "concord/problems/input_error.h"
#include "concord/problems/problem.h"
#include "concord/problems/scenario_registry.h"
#include "kinds/rbf_schema.h"

namespace concord::problems {
namespace {

const bool kRegistered = [] {
  ControllerKind k;
  k.name = "nussbaum_mimo";
  k.chapter = 5;
  k.title = "Nussbaum-gain MIMO leader-follower consensus under time-varying asymmetric output constraints";
  k.model_kinds = {"mimo_strict_feedback"};
  k.graph_requirement = GraphRequirement::kSpanningTreeFromLeader;
  k.needs_leader = true;
  k.design_issue = 0;
  k.simulate_issue = 9;
  Schema& c = k.controller;
  c.Map("k_a", SinusoidSignalSchema("q", "lower bounds k_{a,i,1k}(t)"),
        "x_{i,1k} > −k_{a,k}(t) (5.32), q = number of outputs")
      .Required();
  c.Map("k_b", SinusoidSignalSchema("q", "upper bounds k_{b,i,1k}(t)"), "x_{i,1k} < k_{b,k}(t) (5.32)").Required();
  c.Vector("k_a_bar", "q", "k̄_{a,i,1k} of (5.3)").Required();
  c.Vector("k_b_bar", "q", "k̄_{b,i,1k} of (5.3)").Required();
  c.Number("zeta0", "initial Nussbaum argument ζ_i(0) (5.13)").Required();
  c.String("nussbaum",
           "N(ζ): zeta2_sin = ζ² sin ζ (the thesis'), zeta2_cos = ζ² cos ζ, exp_zeta2_cos = e^{ζ²} cos(πζ/2)")
      .Choices({"zeta2_sin", "zeta2_cos", "exp_zeta2_cos"})
      .Default("zeta2_sin");
  c.Vector("kappa", "any", "κ_{i,1}, …, κ_{i,p}").Positive().Required();
  c.Vector("lambda", "any", "λ_{i,1}, …, λ_{i,p}").Positive().Required();
  c.Vector("mu", "any", "μ_{i,1}, …, μ_{i,p}").Positive().Required();
  Schema filter("sliding-mode integral filter (5.19)");
  filter.Vector("rho", "any", "ρ_{i,k}").Positive().Required();
  filter.Vector("k", "any", "k_{i,k}").Positive().Required();
  filter.Vector("beta", "any", "β_{i,k}").Positive().Required();
  c.Map("filter", filter, "the filter (5.19) that replaces the virtual controls' derivatives").Required();
  c.Map("rbf", internal::RbfSchema(), "RBF network W_iᵀφ(Z_i)").Required();
  c.Matrix("g_p1", "q", "any",
           "case 2: the known full-row-rank factor g_{p1} of g = g_{p1} g_{p2} (Assumption 5.7), used by (5.28). "
           "thesis_ch5_case2.yaml: g_{p1} = [2 1 0; 0 2 1] and the unknown g_{p2}(t) = [1 + 0.1 sin t, 0, 0; 0, 1, 0; "
           "0, 0.2 sin t, 1], whose product is the printed g = [2 + 0.2 sin t, 1, 0; 0, 2 + 0.2 sin t, 1]")
      .DefaultDoc("absent (case 1)");
  Schema integ("how `concord simulate` integrates the continuous-time closed loop (not part of the law)");
  integ
      .String("method",
              "rosenbrock4: linearly implicit, L-stable, for the stiff loop the Nussbaum gain creates (the default); "
              "dormand_prince5: explicit (crawls once |N(ζ)| is large)")
      .Choices({"rosenbrock4", "dormand_prince5"})
      .Default("rosenbrock4");
  integ.Number("tolerance", "absolute and relative local error tolerance").Positive().Default(1e-5);
  integ
      .Number("x2_tolerance",
              "rosenbrock4 only: absolute and relative tolerance of the entries x_{i,2}, which the step-2 loop "
              "(gain |N(ζ_{i,2})| v_{i,2}) slaves to α_{i,1} at rates ≥ 4e4 s⁻¹ once ζ has swept, so that their "
              "local errors decay before they reach the outputs (problems/src/chapter5_scenario.cc). "
              "thesis_ch5_case2.yaml: 1e-3")
      .Positive()
      .DefaultDoc("`tolerance`");
  integ.Number("initial_step_s", "first trial step, s (the start is violent)").Positive().Default(1e-7);
  integ.Number("max_step_s", "largest step, s (0: no limit beyond the output samples' dense output)")
      .NonNegative()
      .Default(0.0);
  c.Map("integrator", integ, "closed-loop integrator of the simulation").DefaultDoc("{} with the defaults");
  // N(ζ) and ζ(0) are checked when the file is loaded: e^{ζ²} cos(πζ/2)
  // from the thesis' ζ(0) = 3.1π starts at |N| ≈ 1e41 (NussbaumGainOptions).
  k.check = [](const Problem& p) {
    if (p.controller.contains("integrator")) {
      const nlohmann::json& ij = p.controller["integrator"];
      if (ij.contains("x2_tolerance") && !ij["x2_tolerance"].is_null() &&
          ij.value("method", std::string("rosenbrock4")) != "rosenbrock4") {
        throw InputError("controller.integrator.x2_tolerance", "applies to method rosenbrock4 only",
                         ij["x2_tolerance"].dump());
      }
    }
    online::NussbaumGainOptions o;
    const std::string name = p.controller["nussbaum"].get<std::string>();
    if (!online::ParseNussbaumType(name, &o.type)) throw InputError("controller.nussbaum", "unknown N(ζ)", name);
    o.zeta0 = p.controller["zeta0"].get<double>();
    std::string why;
    if (o.Validate(&why) != Status::kSolved) {
      throw InputError("controller.nussbaum", "with controller.zeta0 = " + p.controller["zeta0"].dump() + ": " + why,
                       name);
    }
  };
  return RegisterControllerKind(std::move(k));
}();

}  // namespace
}  // namespace concord::problems
