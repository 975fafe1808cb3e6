# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 5, Section 5.4.
# Issue 9, "unknown directions for real": Section 5.4 case 1 (thesis_ch5_case1.yaml)
# with the sign of agent 0's control gain flipped, g_{0,1} = -diag(1 + x11^2, 1 + x12^2).
# The controller is not told: its section is identical to the nominal file's.
# Agent 0 is the one the leader pins, so every follower depends on it.
# Everything else is copied from thesis_ch5_case1.yaml (keep them in step).
#
# Chapter 5, Section 5.4, case 1: four square MIMO strict-feedback agents
# with unknown control directions (Nussbaum gain) and time-varying
# asymmetric output constraints (5.32). Fig. 5.4 (graph) is missing.
# Format: docs/problem_format.md. "CHOICE" marks what the thesis leaves open.
name: thesis_ch5_case1_flipped
chapter: 5
description: >-
  Case 1 of Section 5.4: g_{i,1} = diag(1 + x_{i,11}^2, 1 + x_{i,12}^2),
  f_{i,1} = [x11 x21 + x21^2, x21 x22], d = [0.2 cos 0.4t, 0.1 sin 0.3t];
  leader y_r = [0.3 + 0.2 sin 0.2t, 0.2 + 0.2 sin 0.4t]; Nussbaum z^2 sin z
  from zeta(0) = 3.1 pi.

time:
  step_s: 0.001    # CHOICE: output samples every 1 ms (the start is violent, docs/thesis_notes.md)
  horizon_s: 30    # CHOICE: the thesis gives no horizon (docs/thesis_notes.md: at least 30 s)

model:
  kind: mimo_strict_feedback
  case: case1
  gain_sign: 1.0   # agents 1-3 as printed; agent 0 overrides it below

# x_{i,1}, x_{i,2} "randomly selected from (-0.2, 0.6)": CHOICE numpy
# default_rng(5).uniform(-0.2, 0.6, (4, 4)) rounded to 3 digits; x0 = [x11, x12, x21, x22].
agents:
  - x0: [0.444, 0.446, 0.212, 0.029]
    gain_sign: -1.0   # the flipped control direction (issue 9)
  - x0: [-0.157, 0.107, 0.127, -0.164]
  - x0: [-0.161, 0.599, 0.322, -0.012]
  - x0: [0.148, 0.579, 0.518, 0.475]

graph:
  # CHOICE: Fig. 5.4 is missing. Leader pins agent 0; 0 -> 1 -> 2 -> 3 and
  # 3 -> 1 (a spanning tree rooted at the leader, with one cycle).
  directed: true
  edges: [[0, 1], [1, 2], [2, 3], [3, 1]]
  b: [1, 0, 0, 0]

leader:            # y_r = [0.3 + 0.2 sin(0.2 t), 0.2 + 0.2 sin(0.4 t)]
  kind: sinusoid
  offset: [0.3, 0.2]
  amplitude: [0.2, 0.2]
  frequency_rad_s: [0.2, 0.4]
  phase_rad: [0.0, 0.0]

controller:
  kind: nussbaum_mimo
  # k_a(t) = [0.2 sin(0.2t) + 0.7, -0.2 sin(0.3t) + 0.4]: x_{i,1k} > -k_a,k(t)
  k_a: {offset: [0.7, 0.4], amplitude: [0.2, -0.2], frequency_rad_s: [0.2, 0.3], phase_rad: [0.0, 0.0]}
  # k_b(t) = [0.2 cos(0.2t) + 1, 0.2 cos(0.2t) + 0.8]: x_{i,1k} < k_b,k(t) (cos = sin(. + pi/2))
  k_b: {offset: [1.0, 0.8], amplitude: [0.2, 0.2], frequency_rad_s: [0.2, 0.2],
        phase_rad: [1.5707963267948966, 1.5707963267948966]}
  k_a_bar: [-0.2, -0.2]
  k_b_bar: [-0.2, -0.2]
  zeta0: 9.738937226128359   # 3.1 pi
  nussbaum: zeta2_sin        # zeta^2 sin(zeta), the thesis' choice
  kappa: [6.0, 6.0]          # kappa_{i,1} = kappa_{i,2} = 6
  lambda: [1.0, 1.0]         # lambda_{i,1} = lambda_{i,2} = 1
  mu: [0.1, 0.1]             # mu_{i,1} = mu_{i,2} = 0.1
  filter: {rho: [1.0, 1.0], k: [20.0, 30.0], beta: [1.0, 10.0]}   # (5.19)
  rbf: {nodes: 61, lower: -3.0, upper: 3.0, width: 0.1, layout: diagonal}
  # Simulation only (not the law): Rosenbrock 4, tolerance 1e-5 (the defaults; see
  # problems/src/chapter5_scenario.cc for why an implicit method and this tolerance).
  integrator: {method: rosenbrock4, tolerance: 1.0e-5}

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
    min_horizon_s: 30
