# The ctest version of ch6_safety_campaign.yaml: the same generator and
# rules, N log-uniform on [10, 50], seeds 1 … 50 (fixed before any run).
# tests/problems/sweep_campaign_test.cc runs it and checks every case safe.
name: ch6_safety_campaign_small
description: 50 random Chapter 6 scenes, N from 10 to 50, both QP modes (the ctest version of ch6_safety_campaign)
generator:
  kind: ch6_random
  min_agents: 10
  max_agents: 50
  log_uniform_agents: true
  area_per_agent_m2: 1.0
  min_separation_m: 0.4
  goal_range_m: 2.0
  max_obstacles: 3
  obstacle_radius_min_m: 0.2
  obstacle_radius_max_m: 1.0
  obstacle_clearance_m: 0.3
  speed_min: 0.3
  speed_max: 0.8
  horizon_s: 15
  qp: alternate
seeds: {first: 1, count: 50}
metrics: [num_agents, qp, min_barrier, min_barrier_obstacles, min_clearance, fallback_steps, repaired_agent_steps,
          qp_infeasible_steps, centralized_failures, arrived, final_tracking_error, max_speed_observed]
plots:
  - {x: num_agents, y: min_barrier, log_x: true}
  - {x: num_agents, y: min_clearance, log_x: true}
  - {x: num_agents, y: fallback_steps, log_x: true}
  - {x: num_agents, y: arrived, log_x: true}
worst: {metric: min_clearance, order: ascending, count: 20}
