# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 5, Section 5.4.
# Chapter 5, Section 5.4, case 2: four non-square (2 outputs, 3 inputs) MIMO
# strict-feedback agents with unknown control directions and time-varying
# asymmetric output constraints. Fig. 5.4 (graph) is missing.
# Format: docs/problem_format.md. "CHOICE" marks what the thesis leaves open.
name: thesis_ch5_case2
chapter: 5
description: >-
  Case 2 of Section 5.4: g = [2 + 0.2 sin t, 1, 0; 0, 2 + 0.2 sin t, 1],
  f = [0.2 x11^2 + 0.2 x12 + sin x21, tanh(x22/2) + cos x11],
  d = [1.2 cos t, sin t]; leader y_r = [1.5 sin t, 1.5 sin t]. Known factor
  g_p1 = [2 1 0; 0 2 1] (CHOICE), so g = g_p1 g_p2 with the unknown
  g_p2 = [1 + 0.1 sin t, 0, 0; 0, 1, 0; 0, 0.2 sin t, 1] (not the identity,
  invertible). Filter, Nussbaum and zeta(0) from case 1 (not given for case 2).

time:
  step_s: 0.001    # CHOICE: output samples every 1 ms (stiff: docs/thesis_notes.md)
  horizon_s: 30    # CHOICE: the thesis gives no horizon

model:
  kind: mimo_strict_feedback
  case: case2
  gain_sign: 1.0

# "randomly selected from (-1.6, 2)": CHOICE numpy default_rng(52): x_{i,1} =
# uniform(-1.5, 1.5, (4, 2)), then x_{i,2} = uniform(-1.6, 2, (4, 2)), rounded to
# 3 digits; x0 = [x11, x12, x21, x22]. The outputs are drawn from (-1.5, 1.5),
# not the printed (-1.6, 2): that range reaches k_b(0) = 2 itself, and a start
# within ~0.2 of a bound (the first draw of the printed range put x_{2,12} at
# 1.886) gives psi ~ 160, alpha_1(0) ~ 1e7 and a Nussbaum rate
# d zeta_2/dt ~ 1e15 at t = 0: the integration stops with a step-size
# underflow at t = 0 (measured, issue 9). |x_{i,1k}(0)| < 1.5 keeps every
# output at least 0.5 from its bounds, as case 1's range does (about 0.2).
agents:
  - x0: [0.347, 0.223, -0.722, 1.807]
  - x0: [0.059, -1.481, 1.626, 0.106]
  - x0: [0.151, 1.405, -1.178, -1.316]
  - x0: [-0.306, -1.452, 1.938, -1.368]

graph:              # CHOICE: the same graph as case 1
  directed: true
  edges: [[0, 1], [1, 2], [2, 3], [3, 1]]
  b: [1, 0, 0, 0]

leader:             # y_r = [1.5 sin t, 1.5 sin t]
  kind: sinusoid
  offset: [0.0, 0.0]
  amplitude: [1.5, 1.5]
  frequency_rad_s: [1.0, 1.0]
  phase_rad: [0.0, 0.0]

controller:
  kind: nussbaum_mimo
  # k_a(t) = [0.2 sin(0.2t) + 2, -0.2 sin(0.3t) + 2]
  k_a: {offset: [2.0, 2.0], amplitude: [0.2, -0.2], frequency_rad_s: [0.2, 0.3], phase_rad: [0.0, 0.0]}
  # k_b(t) = [0.2 sin(0.2t) + 2, 0.2 sin(0.2t) + 2]
  k_b: {offset: [2.0, 2.0], amplitude: [0.2, 0.2], frequency_rad_s: [0.2, 0.2], phase_rad: [0.0, 0.0]}
  k_a_bar: [-0.2, -0.2]
  k_b_bar: [-0.2, -0.2]
  zeta0: 9.738937226128359   # CHOICE: case 1's 3.1 pi
  nussbaum: zeta2_sin        # CHOICE: case 1's
  kappa: [10.0, 8.0]         # kappa_{i,1} = 10, kappa_{i,2} = 8
  lambda: [1.0, 1.0]
  mu: [0.1, 0.1]
  filter: {rho: [1.0, 1.0], k: [20.0, 30.0], beta: [1.0, 10.0]}   # CHOICE: case 1's
  rbf: {nodes: 121, lower: -6.0, upper: 6.0, width: 0.1, layout: diagonal}
  g_p1: [[2.0, 1.0, 0.0], [0.0, 2.0, 1.0]]   # CHOICE: the known full-row-rank factor
  # Simulation only (not the law): Rosenbrock 4, tolerance 1e-5 (the default), and
  # CHOICE x2_tolerance 1e-3 for the entries x_{i,2}: with 1e-5 everywhere the step
  # stays near 3e-5 s (~31 000 steps per simulated second, ~15 min of CPU for 30 s)
  # because the error estimate is dominated by x_{i,2}, which the step-2 loop slaves
  # to alpha_{i,1} at rates 4.5e4 ... 3e7 1/s; their local errors decay before they
  # reach the outputs. Measured against a 1e-6 run over the first second: outputs
  # within 8e-5 (1.2e-5 at t > 0.8 s), see problems/src/chapter5_scenario.cc.
  integrator: {method: rosenbrock4, tolerance: 1.0e-5, x2_tolerance: 1.0e-3}

# CHOICE: `concord reproduce` runs the first 10 s of case 2 (about 36 s of CPU in
# Release, ~56 000 steps); the full 30 s cost about 1.9 min (~193 000 steps), which
# `concord simulate` runs.
output: {reproduce_horizon_s: 10.0}

# Section 5.4's guarantee, judged by the report against this run (thesis_claim.h).
thesis_claims:
  - id: constraint_5_32
    section: "5.4"
    equation: "(5.32)"
    statement: "the outputs stay inside the time-varying asymmetric constraints with every signal bounded, whatever the control directions"
    value: 0.0
    relation: above
    concord: simulation.min_constraint_margin
    premises:
      - {path: simulation.status, word: completed, refuted_by: [non_finite, constraint_violated]}
    evidence: [simulation.failure, simulation.gain_signs, simulation.tracking_rms_last_20pct]
    min_horizon_s: 10
