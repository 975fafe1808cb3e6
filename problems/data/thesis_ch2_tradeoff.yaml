# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 2, Section 2.4.
# Chapter 2's trade-off on the Section 2.4 example: the same reactors, ring,
# delay and disturbance as thesis_ch2.yaml (which stays the thesis' example
# as printed), designed for fewer transmissions. The design computes the
# front (design.objective: front): over a grid of delay bounds tau_M, the
# largest event threshold epsilon a gain certifies (analysis condition of
# Theorem 2.1), and at tau_M = 1 the smallest gamma certified at each epsilon
# up to that largest one; the gains file carries the knee of gamma(epsilon).
# Format: docs/problem_format.md. Choices the thesis leaves open are marked
# "CHOICE" (see docs/thesis_notes.md).
name: thesis_ch2_tradeoff
chapter: 2
description: >-
  The Section 2.4 example (thesis_ch2.yaml) designed on the trade-off between
  transmissions and performance: the front of certified (tau_M, epsilon_max)
  and gamma(epsilon) at tau_M = 1, the event-triggered controller run with the
  knee's gain and threshold beside the periodic one.

time:
  step_s: 0.1        # T = 0.1 s of (2.31)
  steps: 100         # CHOICE: 100 steps (10 s); the thesis gives no horizon

model:
  kind: linear_delay_discrete
  A:  [[-0.91, 0.65], [0.0, -0.73]]     # printed (2.31)
  Ad: [[0.0, 0.0], [0.1, 0.06]]
  B:  [[0.0], [0.12]]
  D:  [[0.05], [0.09]]
  # CHOICE: D is 2x1 but two signals w_i1 = |sin k|, w_i2 = |cos k| are
  # given; one channel, w_i(k) = |sin k| (docs/thesis_notes.md pins this for (2.19)).
  disturbance: [abs_sin_k]
  # d(k) = |sin k| is real; CHOICE: d(k) = round(|sin k|) in {0, 1} steps,
  # delay_max_steps = floor(tau_M) = 1.
  delay_profile: abs_sin_k
  delay_rounding: round
  delay_max_steps: 1
  history_value: 1.0   # CHOICE: x_i(k) = x_i(0) for k < 0
  reactor_2_30: {theta1: 10, theta2: 4, k1: 19, k2: 17, R1: 0.5, R2: 0.3, V1: 0.1, V2: 0.5, F2: 0.6,
                 delta1: 0.5, delta2: 0.9, sample_period_s: 0.1}

# "randomly selected within [-1, 1]": CHOICE numpy default_rng(2026).uniform(-1, 1), rounded to 3 digits
agents:
  - x0: [-0.642, 0.280]
  - x0: [-0.065, -0.259]
  - x0: [-0.290, 0.581]
  - x0: [0.810, -0.645]
  - x0: [0.306, -0.403]
  - x0: [0.934, 0.840]

graph:                # Fig. 2.1: the ring 1-2-3-4-5-6-1 (agents numbered from 0 here)
  directed: false
  edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0]]

controller:
  kind: ismc_event_triggered
  scales: [0.5, 0.8, 0.4, 0.3, 0.6, 0.9]   # alpha_i of Section 2.4
  # epsilon of the trigger (2.10) in simulation: absent = the knee's certified epsilon.
  # CHOICE (Omega, phi, disturbance_bound are not in the thesis): inside the
  # boundary layer the surface obeys s(k+1) = (1 - Omega - rho/phi) s(k) + M D w(k)
  # (online/ismc_scaled_consensus_controller.h); rho = disturbance_bound * |M D|
  # = 1 * 0.75. Omega = 0.2 and phi = 1.0 give |1 - 0.2 - 0.75| = 0.05 < 1 (the
  # layer contracts); phi = 0.05 (the earlier value) needs phi > 0.417 and chatters.
  Omega: [[0.2]]            # CHOICE: reaching-law gain of (2.28)
  phi: 1.0                  # CHOICE: boundary layer of sat(.) in (2.28)
  disturbance_bound: 1.0    # CHOICE: omega_bar, |w_i(k)| = |sin k| <= 1 (Assumption 2.2)
  thesis_K: [[-0.3525, 0.1705]]   # printed in Section 2.4 (not reproduced, docs/thesis_notes.md)
  thesis_gamma: 0.17

design:
  # CHOICE: the front instead of the thesis' single (epsilon, tau_M) = (0.8, 1),
  # which no gain certifies (docs/thesis_notes.md, Ch. 2).
  objective: front
  front_tau_max: [0.25, 0.5, 0.75, 1.0]   # CHOICE: the tau_M grid of the front
  front_epsilon_points: 4                 # CHOICE: gamma(epsilon) at 4 thresholds up to epsilon_max(tau_M = 1)
  front_evaluations: 20                   # CHOICE: gain-search evaluations per gamma(epsilon) point
  max_epsilon_evaluations: 24             # CHOICE: SDP solves of the search over K per epsilon probe
  # The knee (the gains file's design) is the point of gamma(epsilon) farthest
  # above the chord of the normalised curve (CHOICE, design/theorem_2_1_tradeoff.h).
  epsilon: 0.8        # the thesis' threshold: (2.19) is solved there for the record (infeasible)
  tau_max: 1.0        # tau_M = 1 of Section 2.4: gamma(epsilon) and the knee are at this delay bound
  M: pseudo_inverse   # CHOICE: M = (B^T B)^-1 B^T (docs/thesis_notes.md)
  eigenvalues: extreme   # lambda_1 = 1 and lambda_5 = 4 of the ring
  search_evaluations: 60  # CHOICE: NLopt evaluations per gain search (each 1-2 SDP solves)
