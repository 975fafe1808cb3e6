# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 4, Section 4.4.
# Chapter 4, Section 4.4: four two-stage chemical reactors (4.44) with
# actuator faults after 5 s, RBFNN fault-tolerant leader-follower consensus
# under the asymmetric output constraint -2.2 < x_{i,1} < 2.
# Faults changed to satisfy the assumptions 0 < rho_i(t) and bounded h_i(t):
# CHOICE rho_1(t) = 0.4 sin t + 0.5 (in [0.1, 0.9]) and the bounded bias
# h_1(t) = 0.5 sin(0.5 t); CHOICE rho_3(t) = 0.3 sin t + 0.4 (the printed 0.3 sin t + 0.3
# touches 0, against 0 < rho_i).
# Format: docs/problem_format.md. "CHOICE" marks what the thesis leaves open.
name: thesis_ch4_compliant
chapter: 4
description: >-
  Four reactors (4.44), T = 5, C1 = 0.3, C2 = 0.2, v1 = v2 = R2 = g = 0.5,
  f1 = 0.6 sin x1, f2 = x1 + 0.1 x2; constraint -2.2 < x_{i,1} < 2; faults
  after 5 s that satisfy the assumptions (reactor 1: loss of effectiveness
  0.4 sin t + 0.5 with bias 0.5 sin(0.5 t); reactor 3: loss of effectiveness
  0.3 sin t + 0.4). Otherwise identical to thesis_ch4.yaml.

time:
  step_s: 0.01     # CHOICE: output samples every 10 ms (error-controlled integration in between)
  horizon_s: 30    # CHOICE: the thesis gives no horizon (docs/thesis_notes.md: at least 30 s)

model:
  kind: reactor_ch4
  T1: 5.0
  T2: 5.0
  C1: 0.3
  C2: 0.2
  v1: 0.5
  v2: 0.5
  R2: 0.5
  g: 0.5
  faults_enabled: true   # --set model.faults_enabled=false gives the fault-free run

# CHOICE: initial states are not given; inside the constraint set, near the leader's start.
agents:
  - x0: [0.3, 0.0]
    fault: {kind: loss_of_effectiveness_with_bias, start_s: 5.0,
            rho_offset: 0.5, rho_amplitude: 0.4, rho_frequency_rad_s: 1.0, h_amplitude: 0.5, h_frequency_rad_s: 0.5}
  - x0: [-0.2, 0.0]
  - x0: [0.5, 0.0]
    fault: {kind: loss_of_effectiveness, start_s: 5.0,
            rho_offset: 0.4, rho_amplitude: 0.3, rho_frequency_rad_s: 1.0}
  - x0: [-0.4, 0.0]

graph:
  # CHOICE: Fig. 4.3 is missing. A directed chain with a leader: the leader
  # pins agent 0; 0 -> 1, 0 -> 2, 1 -> 3, 2 -> 3 (a spanning tree rooted at
  # the leader, Assumption 4.1).
  directed: true
  edges: [[0, 1], [0, 2], [1, 3], [2, 3]]
  b: [1, 0, 0, 0]

leader:
  # CHOICE: y_r(t) = 0.5 sin(0.5 t), inside (-2.2, 2) (Assumption 4.2).
  kind: sinusoid
  offset: [0.0]
  amplitude: [0.5]
  frequency_rad_s: [0.5]
  phase_rad: [0.0]

controller:
  kind: rbfnn_fault_tolerant
  k_a: 2.2          # -k_a < x_{i,1}
  k_b: 2.0          # x_{i,1} < k_b
  k_a_bar: -0.2
  k_b_bar: -0.2
  c: [16.0, 11.0]   # c_{i,1} = 16, c_{i,2} = 11
  mu: 1.0           # mu_i = tau_i = 1
  tau: 1.0
  kappa: 0.01       # kappa_i = delta_i = epsilon_i = 0.01
  delta: 0.01
  epsilon: 0.01
  rbf: {nodes: 41, lower: -2.0, upper: 2.0, width: 0.1, layout: diagonal}   # diagonal centres: docs/thesis_notes.md

# Chapter 4's guarantee with faults that satisfy its assumptions (thesis_claim.h).
thesis_claims:
  - id: constraint_4_2
    section: "4.4"
    equation: "(4.2)"
    statement: "Chapter 4's main result: with faults inside the assumptions every signal stays bounded and every output inside -2.2 < x_i1 < 2"
    value: 0.0
    relation: above
    concord: simulation.min_constraint_margin
    premises:
      - {path: simulation.status, word: completed, refuted_by: [non_finite, constraint_violated]}
    evidence: [simulation.failure, simulation.min_constraint_margin_agent, simulation.min_constraint_margin_time_s]
    min_horizon_s: 30
    note: "Not the printed faults: rho_3 and h_1 are changed so that Table 4.1's assumptions hold (see the file's header)."
