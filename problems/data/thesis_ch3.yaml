# Source: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 3, Section 3.5.
# Chapter 3, Section 3.5: four robotic manipulators (3.49) behind
# backlash-like hysteresis (3.50), complete digraph (Fig. 3.3 is missing),
# event-triggered adaptive backstepping leaderless consensus (3.38).
# Format: docs/problem_format.md. "CHOICE" marks what the thesis leaves open
# (docs/thesis_notes.md).
name: thesis_ch3
chapter: 3
description: >-
  Four manipulators (3.49) with the parameters of Section 3.5, hysteresis
  a = [2, 2.2, 2.4, 2.5], c = [0.5, 0.6, 0.4, 0.7], H = [1, 1, 0.9, 0.8]
  (these violate the assumption c_i > H_i of (3.2); simulated as given),
  disturbance d_i(t) = cos(t) x_{i,2}, threshold epsilon_i = 0.5, on the
  complete digraph of four agents.

time:
  step_s: 0.01     # CHOICE: output samples every 10 ms (events are located between samples)
  horizon_s: 40    # CHOICE: the thesis gives no horizon; 40 s shows transient and steady state

model:
  kind: manipulator
  gravity: 9.8            # g = 9.8 m/s^2
  hysteresis_u0: 0.0      # CHOICE: u_i(0) = 0
  disturbance: cos_t_x2   # d_i(t) = cos(t) x_{i,2}

agents:
  - {x0: [-0.1, 0.3], inertia_M: 1.1, mass_m: 0.5, length_l: 0.85, hysteresis_a: 2.0, hysteresis_c: 0.5, hysteresis_H: 1.0}
  - {x0: [0.2, 0.5], inertia_M: 0.9, mass_m: 0.6, length_l: 0.80, hysteresis_a: 2.2, hysteresis_c: 0.6, hysteresis_H: 1.0}
  - {x0: [-0.4, -0.6], inertia_M: 0.8, mass_m: 0.4, length_l: 0.90, hysteresis_a: 2.4, hysteresis_c: 0.4, hysteresis_H: 0.9}
  - {x0: [0.5, 0.5], inertia_M: 1.0, mass_m: 0.6, length_l: 0.75, hysteresis_a: 2.5, hysteresis_c: 0.7, hysteresis_H: 0.8}

graph:
  # CHOICE: Fig. 3.3 is missing; "completely coupled" and "directed": the
  # complete digraph on four agents (strongly connected, Assumption 3.1).
  directed: true
  generator: complete

controller:
  kind: adaptive_backstepping_event_triggered
  k: [0.5, 0.5]          # k_1 = k_2 = 0.5
  rho: 0.1               # rho_i = 0.1
  gamma: 1.0             # gamma_i = zeta_i = Gamma_i = 1
  zeta: 1.0
  Gamma: 1.0
  mu: 1.0                # mu_i = alpha = 1
  alpha: 1.0
  epsilon: 0.5           # epsilon_i = 0.5 (= delta_i of (3.29) = sigma_i of (3.38))
  eta0: 0.2              # eta_i(t) = 0.2 exp(-0.01 t)
  eta_decay: 0.01
  include_dalpha_dz: true   # CHOICE: add the term the derivatives leave out (docs/thesis_notes.md)
  dwell_time_s: 0.0         # the thesis' rule: no dwell time
  periodic_period_s: 0.001  # CHOICE: periodic sampling at 1 ms for "periodic_updates"
  event_time_tolerance_s: 1.0e-9

# What Section 3.5 states, judged by the report against this run (thesis_claim.h).
thesis_claims:
  - id: hysteresis_assumption
    section: "3.5"
    equation: "(3.2)"
    statement: "the example's hysteresis parameters satisfy the assumption c_i > H_i of (3.2)"
    holds: true
    concord: simulation.hysteresis_assumption_holds
    evidence: [simulation.hysteresis_c_greater_than_H]
    note: "c = [0.5 0.6 0.4 0.7], H = [1 1 0.9 0.8] as printed (docs/thesis_notes.md, Ch. 3: c_i < H_i)."
  - id: fewer_updates
    section: "3.5"
    equation: "(3.29)"
    statement: "the triggering events of Figure 3.8 are considerably fewer controller updates than periodic sampling"
    value: 1.0
    relation: below
    concord: simulation.update_ratio
    evidence: [simulation.events_per_agent, simulation.total_events, simulation.min_inter_event_time_s]
    note: >-
      The thesis prints no count (Figure 3.8 only) and no sampling period. The ratio is the events over the
      updates of periodic sampling at 1 ms (controller.periodic_period_s, a choice), so below 1 means fewer
      updates; "considerably" is not a number, and the claim is judged on the side it states.
