# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 6, Section 6.4.
# Chapter 6, Section 6.4: two mobile robots (planar double integrators (6.1))
# tracking a set-point with the LQR consensus law (6.3), made safe by the
# distributed ZBF (6.15) through the per-agent QP (6.24), with two static
# obstacles. Format: docs/problem_format.md. "CHOICE" marks what the thesis
# leaves open (docs/thesis_notes.md).
name: thesis_ch6
chapter: 6
description: >-
  Two robots from x_1 = [0.52, 0.95, 0, 0], x_2 = [-0.40, 1.64, 0, 0],
  beta = 0.5 m/s, alpha = 1 m/s^2, D_s = 0.1 m, gamma = 0.1, Q = diag(0.05,
  0.05, 1, 1), R = I (K of (6.27)). Set-point, formation offsets and the two
  obstacles (not given in the thesis) are placed so that each obstacle lies
  close to a robot's straight path to its goal.

time:
  step_s: 0.01     # CHOICE: control period 0.01 s (zero-order hold), docs/thesis_notes.md
  horizon_s: 30    # CHOICE: long enough to arrive and settle

model:
  kind: double_integrator
  max_acceleration: 1.0   # alpha_1 = alpha_2 = 1 m/s^2
  max_speed: 0.5          # beta_1 = beta_2 = 0.5 m/s

agents:
  - x0: [0.52, 0.95, 0.0, 0.0]
  - x0: [-0.40, 1.64, 0.0, 0.0]

graph:
  # CHOICE: the two robots exchange states both ways and both hear the
  # leader (a spanning tree rooted at the leader).
  directed: true
  edges: [[0, 1], [1, 0]]
  b: [1, 1]

leader:
  # CHOICE: the set-point x_r = [p_r, v_r] = [0.1, -1.0, 0, 0] (a leader at rest, (6.2)).
  kind: setpoint
  value: [0.1, -1.0, 0.0, 0.0]

controller:
  kind: lqr_zbf_qp
  safety_distance: 0.1   # D_s = 0.1 m
  gamma: 0.1             # gamma of (6.18)
  # CHOICE: formation offsets delta_i (the barrier keeps the robots D_s apart,
  # so they cannot all reach x_r, docs/thesis_notes.md): goals (0.35, -1.0) and (-0.15, -1.0).
  offsets: [[0.25, 0.0], [-0.25, 0.0]]
  # CHOICE: obstacle 1 about 0.03 m beside robot 1's straight path
  # (0.52, 0.95) -> (0.35, -1.0); obstacle 2 beside robot 2's path
  # (-0.40, 1.64) -> (-0.15, -1.0).
  obstacles:
    - {position: [0.47, 0.0], radius: 0.1}
    - {position: [-0.30, 0.3], radius: 0.1}
  qp: distributed
  allow_short_radius: false
  allow_unsafe_start: false
  goal_tolerance: 0.05   # CHOICE: arrived within 5 cm

design:
  Q: [[0.05, 0, 0, 0], [0, 0.05, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]   # (6.25)
  R: [[1, 0], [0, 1]]                                                 # (6.26)
  thesis_K: [[0.2236, 0, 1.2030, 0], [0, 0.2236, 0, 1.2030]]          # (6.27)

# What Section 6.4 prints and the chapter's safety guarantee, judged by the report against this run (thesis_claim.h).
thesis_claims:
  - id: lqr_gain_6_27
    section: "6.4"
    equation: "(6.27)"
    statement: "the LQR consensus gain of (6.25)-(6.27) is K = [0.2236 0 1.2030 0; 0 0.2236 0 1.2030]"
    matrix: [[0.2236, 0, 1.2030, 0], [0, 0.2236, 0, 1.2030]]
    tolerance: 5.0e-5         # printed to four decimals
    concord: simulation.K
    evidence: [simulation.c]
  - id: barrier_6_15
    section: "6.4"
    equation: "(6.15)"
    statement: "the ZBF-QP (6.24) keeps every robot pair and robot-obstacle pair in the safe set: h_ij >= 0 at all times"
    value: 0.0
    relation: at_least
    concord: simulation.min_barrier
    evidence: [simulation.min_barrier_obstacles, simulation.qp_infeasible_steps, simulation.fallback_steps]
    min_horizon_s: 30
  - id: clearance_6_4
    section: "6.4"
    equation: ""
    statement: "no two robots come closer than the safety distance D_s (nor a robot closer to an obstacle than D_s plus its radius)"
    value: 0.0
    relation: at_least
    concord: simulation.min_clearance
    min_horizon_s: 30
