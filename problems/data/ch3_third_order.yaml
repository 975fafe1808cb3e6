# Method: Y. Sun, Consensus Control of Multi-Agent Systems Under Constraints, PhD thesis, The University of Adelaide, 2022, Chapter 3.
# Chapter 3 method on third-order agents (n = 3), to show that the
# event-triggered adaptive backstepping controller is not limited to the
# manipulator's n = 2. Not a thesis example: every number here is a CHOICE.
# Agents (3.1) with φ_1 = (sin x_1, 0), φ_2 = 0, φ_3 = (0, sin x_2):
#   ẋ1 = x2 + θ1 sin x1,  ẋ2 = x3,  ẋ3 = b u(ω) + θ2 sin x2 + d_amplitude·sin t,
# the actuator behind backlash-like hysteresis (3.2) with c_i > H_i.
name: ch3_third_order
chapter: 3
description: >-
  Three third-order strict-feedback agents with unknown parameters, a bounded
  disturbance and backlash-like hysteresis, on the complete digraph;
  event-triggered adaptive backstepping leaderless consensus (order 3 of
  (3.24), (3.37), (3.38)).

time:
  step_s: 0.01       # output samples every 10 ms
  steps: 2000        # horizon 20 s

model:
  kind: strict_feedback_3rd_example
  d_amplitude: 0.1
  hysteresis_a: 2.0
  hysteresis_H: 0.5

agents:
  - {x0: [0.6, 0.0, 0.0], theta: [0.4, -0.6], b: 1.0, hysteresis_c: 1.0}
  - {x0: [-0.3, 0.2, 0.0], theta: [0.44, -0.66], b: 1.2, hysteresis_c: 1.1}
  - {x0: [0.1, -0.2, 0.1], theta: [0.48, -0.72], b: 1.4, hysteresis_c: 1.2}

graph:
  directed: true
  generator: complete

controller:
  kind: adaptive_backstepping_event_triggered
  k: [1.0, 1.0, 1.0]
  rho: 0.1
  gamma: 1.0
  zeta: 1.0
  Gamma: 1.0
  mu: 0.5
  alpha: 0.5
  epsilon: 0.3
  eta0: 0.2
  eta_decay: 0.01
  include_dalpha_dz: true
  periodic_period_s: 0.001
  event_time_tolerance_s: 1.0e-9
