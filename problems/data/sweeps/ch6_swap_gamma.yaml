# A grid over the ZBF class-K gain γ of (6.18) for the Chapter 6 antipodal
# swap of 10 robots, over four seeds of the angular jitter: how much margin
# (min barrier, min clearance) and how much time to arrive each γ buys.
# Run: concord sweep problems/data/sweeps/ch6_swap_gamma.yaml --out sweep_swap
name: ch6_swap_gamma
description: Chapter 6 swap of 10 robots, gamma of (6.18) against the safety margin and the arrivals
generator:
  kind: ch6_swap
  agents: 10
  horizon_s: 40
seeds: {first: 1, count: 4}
grid:
  controller.gamma: [0.1, 0.3, 1.0, 3.0]
metrics: [min_barrier, min_clearance, arrived, final_tracking_error, fallback_steps, qp_infeasible_steps]
worst: {metric: min_clearance, order: ascending, count: 5}
