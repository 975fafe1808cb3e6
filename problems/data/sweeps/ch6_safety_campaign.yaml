# The Monte-Carlo safety campaign of Chapter 6 (issue 18): 1000 seeded random
# scenes of the double integrators (6.1) under the LQR consensus law (6.3)
# and the ZBF-QP (6.24). Each scene draws from its seed (scene_generator.h,
# RandomScene; docs/sweep_format.md): N log-uniform on [10, 500], a square
# of 1 m² per robot, starts at least 0.4 m apart, each goal within 2 m of
# its start, 0–3 static obstacles of radius 0.2–1.0 m kept 0.3 m clear of
# starts and goals, and a speed limit β_i uniform on [0.3, 0.8] m/s per
# robot. The QP mode alternates with the seed: odd seeds distributed (one
# QP per robot), even seeds centralized (one sparse QP per step), so both
# modes see 500 scenes. The seeds 1 … 1000 were fixed here before any run.
#
# CHOICE: a horizon of 15 s — 87 % of the robots are within the goal
# tolerance (0.1 m) by then — and the cost: the cases' run times add up to
# 408 s on the 2-core machine that made the table (with other jobs beside
# it): 112 s distributed, 295 s centralized (the slowest, N = 478, 3.6 s).
# With the centralized QP on the interior point (before projection_qp.h) the
# centralized scenes took 8834 s.
#
# Made the committed table (problems/data/sweeps/results/ch6_safety_campaign/)
# on a 2-core machine with the first command below, in one process; any one
# of them makes the same table alone:
#   concord sweep problems/data/sweeps/ch6_safety_campaign.yaml --out campaign
#   mpirun -np 2 concord-mpi sweep problems/data/sweeps/ch6_safety_campaign.yaml --out campaign
name: ch6_safety_campaign
description: 1000 random Chapter 6 scenes, N from 10 to 500, both QP modes
generator:
  kind: ch6_random
  min_agents: 10
  max_agents: 500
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
seeds: {first: 1, count: 1000}
metrics: [num_agents, qp, min_barrier, min_barrier_obstacles, min_clearance, fallback_steps, repaired_agent_steps,
          qp_infeasible_steps, centralized_failures, arrived, final_tracking_error, max_speed_observed]
plots:
  - {x: num_agents, y: min_barrier, log_x: true}
  - {x: num_agents, y: min_clearance, log_x: true}
  - {x: num_agents, y: fallback_steps, log_x: true}
  - {x: num_agents, y: arrived, log_x: true}
worst: {metric: min_clearance, order: ascending, count: 20}
