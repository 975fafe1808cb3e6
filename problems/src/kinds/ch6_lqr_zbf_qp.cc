// Controller kind `lqr_zbf_qp` (Chapter 6): LQR consensus (6.3) made safe by
// the distributed zeroing barrier functions (6.15) and the per-agent QP
// (6.24). Issues 4 (design) and 6 (simulation) extend this schema.

#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

const bool kRegistered = [] {
  ControllerKind k;
  k.name = "lqr_zbf_qp";
  k.chapter = 6;
  k.title = "LQR consensus with ZBF-QP safety (distributed barrier constraints)";
  k.model_kinds = {"double_integrator"};
  k.graph_requirement = GraphRequirement::kSpanningTreeFromLeader;
  k.needs_leader = true;
  k.design_issue = 4;
  k.simulate_issue = 6;
  Schema& c = k.controller;
  c.Number("safety_distance", "D_s of (6.15), m").Positive().Required();
  c.Number("gamma", "γ of (6.18)").Positive().Required();
  c.List("offsets", VectorElement(2), "formation offset δ_i per robot: robot i tracks x_r + δ_i, m").Required().rows =
      Dim("N");
  Schema obstacle("a static circular obstacle (an agent with zero velocity that takes no share of (6.22))");
  obstacle.Vector("position", 2, "centre, m").Required();
  obstacle.Number("radius", "radius, m (added to the distance)").NonNegative().Default(0.0);
  c.ListOfMaps("obstacles", obstacle, "static obstacles").Default(nlohmann::json::array());
  c.String("qp",
           "per-agent QPs (6.24) or one centralized QP (6.19)–(6.21) (solved exactly by online::ProjectionQpSolver: "
           "the previous step's active set, CHOLMOD on its rows, the interior point when the set must be found "
           "afresh; summary.json counts those steps in `centralized_interior_point_steps`)")
      .Choices({"distributed", "centralized"})
      .Default("distributed");
  c.Number("sensing_radius", "neighbour radius D_N, m")
      .Positive()
      .DefaultDoc("the corrected (6.23), see docs/thesis_notes.md");
  c.Bool("allow_short_radius", "accept a sensing_radius below the corrected (6.23)").Default(false);
  c.String(
       "share_rule",
       "split of b_ij between the pair: capacity = c_i/(c_i+c_j), each agent's room to push the pair apart under "
       "its box and velocity barrier (equals (6.22) when no velocity barrier binds); alpha_ratio = (6.22) as printed")
      .Choices({"capacity", "alpha_ratio"})
      .Default("capacity");
  c.String("repair",
           "what an agent whose QP (6.24) has no feasible point gets: neighbourhood = one joint QP with its "
           "neighbours one hop away (the whole b_ij inside the group; up to three hops while it stays infeasible), "
           "then the minimal-slack fallback; none = the minimal-slack fallback at once")
      .Choices({"neighbourhood", "none"})
      .Default("neighbourhood");
  c.Bool("allow_unsafe_start", "accept a start inside the unsafe set").Default(false);
  c.Number("goal_tolerance", "a robot has arrived when ‖p_i − (p_r + δ_i)‖₂ ≤ this, m").Positive().Default(0.05);
  Schema& d = k.design;
  d.Matrix("Q", 4, 4, "LQR state weight (6.25), symmetric positive semidefinite").Symmetric().Required();
  d.Matrix("R", 2, 2, "LQR input weight (6.26), symmetric positive definite").Symmetric().Required();
  d.Number("coupling_gain", "c of (6.3)").Positive().DefaultDoc("1 / (2 min_i Re λ_i(L + B)) (Zhang, Lewis, Das 2011)");
  d.Matrix("thesis_K", 2, 4, "the gain printed in (6.27), for comparison").DefaultDoc("absent");
  return RegisterControllerKind(std::move(k));
}();

}  // namespace
}  // namespace concord::problems
