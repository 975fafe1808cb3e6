# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 2, Section 2.4.
# Chapter 2, Section 2.4: six two-stage chemical reactors (2.31) with a
# time-varying state delay and a disturbance, on the ring of Fig. 2.1,
# event-triggered integral sliding-mode scaled consensus (Theorem 2.1).
# Format: docs/problem_format.md. Choices the thesis leaves open are marked
# "CHOICE" (see docs/thesis_notes.md).
name: thesis_ch2
chapter: 2
description: >-
  Six reactors (2.31) on the undirected ring of Fig. 2.1 (Laplacian printed in
  Section 2.4, eigenvalues 0, 1, 1, 3, 3, 4), scales 0.5, 0.8, 0.4, 0.3, 0.6,
  0.9, event threshold 0.8, delay bound 1. A is the printed (2.31) (0.65 in
  the (1,2) entry; the first-order discretisation of (2.30) gives 0.7).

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
  # epsilon of the trigger (2.10) in simulation: absent = the certified design's
  # epsilon (design.epsilon when (2.19)/the analysis condition is certified there,
  # else epsilon_max). The thesis' 0.8: --set controller.epsilon=0.8 (uncertified).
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
  epsilon: 0.8        # threshold of Section 2.4
  tau_max: 1.0        # tau_M = 1 of Section 2.4
  M: pseudo_inverse   # CHOICE: M = (B^T B)^-1 B^T (docs/thesis_notes.md)
  eigenvalues: extreme   # lambda_1 = 1 and lambda_5 = 4 of the ring
  search_evaluations: 60  # CHOICE: NLopt evaluations per gain search (each 1-2 SDP solves)

# What Section 2.4 prints, judged by the report against this run
# (problems/include/concord/problems/thesis_claim.h; docs/thesis_notes.md, Ch. 2).
thesis_claims:
  - id: gamma_2_19
    section: "2.4"
    equation: "(2.19)"
    statement: "Theorem 2.1 through LMI (2.19) at epsilon = 0.8, tau_M = 1 gives gamma = 0.17"
    value: 0.17
    tolerance: 0.005          # printed to two decimals
    concord: design.lmi_2_19.gamma
    premises:
      - {path: design.lmi_2_19.status, word: feasible, refuted_by: [infeasible, ill_posed]}
    evidence: [design.data.epsilon, design.data.tau_max, design.data.lambdas, design.lmi_2_19.sdp.status,
               design.lmi_2_19.sdp.infeasibility_certificate, design.lmi_2_19.sdp.message,
               design.selected.condition, design.selected.epsilon, design.selected.tau_max, design.selected.gamma,
               design.selected.certificate.passed]
    note: >-
      A (2.19) without a strictly feasible point has no gamma at all. The SDP's phase I ends ill_posed: its optimum
      t (the least t with F(y) + t I >= 0) converges to 1.0000004e-8, the strict margin itself, so (2.19) without
      the margin is on the boundary of feasibility (lambda_min(F(y)) -> 0 only as |y| grows to 1e9), and no y
      meets the margin; a certificate of infeasibility would need |F_i . X| <= 1e-8 F_0 . X with F_0 . X = 1e-8,
      below the rounding of F_i . X (about 1e-15), so none passes the re-check (the message gives both sides'
      numbers; tests/design/data/chapter2_grid/README.md). Either word refutes the claim, whose gamma = 0.17
      presumes a strictly feasible (2.19). SDPA on the
      exported file says pdINF and CSDP stops partial (tests/design/data/chapter2_grid). CSDP on the independent formulation
      (tests/design/data/theorem_2_1_reference.py 0.8 1, non-strict blocks) stops at the edge of dual
      feasibility (exit 6) near gamma = 79, far from 0.17. What is certified instead is the design.selected
      entry: the largest epsilon at which a gain is certified, its gamma, and its re-checked certificate.
  - id: gain_2_19
    section: "2.4"
    equation: "(2.19)"
    statement: "the gain from (2.19) at epsilon = 0.8, tau_M = 1 is K = [-0.3525 0.1705]"
    matrix: [[-0.3525, 0.1705]]
    tolerance: 5.0e-5         # printed to four decimals
    concord: design.lmi_2_19.K
    premises:
      - {path: design.lmi_2_19.status, word: feasible, refuted_by: [infeasible, ill_posed]}
    evidence: [design.lmi_2_19.sdp.status, design.analysis_search.status, design.analysis_search.message]
  - id: printed_gain_stable
    section: "2.4"
    equation: "(2.19)"
    statement: "the printed K = [-0.3525 0.1705] is certified by Theorem 2.1, so A - lambda B K is Schur stable for every non-zero Laplacian eigenvalue lambda"
    value: 1.0
    relation: below
    concord: design.thesis.spectral_radius_A_minus_lambda_BK
    indexed_by: design.thesis.lambdas
    evidence: [design.thesis.lambdas, design.thesis.K]
    note: >-
      A certificate of Theorem 2.1 makes each Laplacian mode's closed loop A - lambda B K converge, so its
      spectral radius must be below 1 (u_i = K sum_j a_ij (alpha_ij x_j - x_i), docs/thesis_notes.md).
