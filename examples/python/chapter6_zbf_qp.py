"""Chapter 6 from Python: the CARE (6.4) and LQR consensus gains, the nominal law
(6.3) and the ZBF-QP filter (6.24) stepped in a numpy loop of double integrators
(6.1), and the Robotarium's barrier certificate on single integrators.

    python3 examples/python/chapter6_zbf_qp.py [--short]

Exits 1 unless the robots stay D_s apart and clear of the obstacles, and close in on their
goals (within 2 × goal_tolerance after the full horizon; 30 % closer with --short).
"""

import os
import sys

import numpy as np
import yaml

import concord

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PROBLEM = os.path.join(ROOT, "problems", "data", "thesis_ch6.yaml")
with open(PROBLEM) as f:
    spec = yaml.safe_load(f)

# The CARE (6.4) directly, then the design the command line runs.
A = np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 4))]])
B = np.vstack([np.zeros((2, 2)), np.eye(2)])
result = concord.lqr(A, B, spec["design"]["Q"], spec["design"]["R"])
K, S, E = result  # python-control's order
print(f"lqr: K = {np.round(K[0], 4)} (thesis (6.27): {spec['design']['thesis_K'][0]}), status {result.status}, "
      f"closed loop max Re λ = {E.real.max():.4f}")
gains = concord.design.lqr_consensus(PROBLEM).gains
print(f"design: c = {gains.c:.4g}, λ(L + B) = {np.round(gains.eigenvalues, 4)}")

N = len(spec["agents"])
adjacency = np.zeros((N, N))
for i, j in spec["graph"]["edges"]:
    adjacency[i, j] = 1.0
c = spec["controller"]
law = concord.online.LqrConsensusController(gains, adjacency, spec["graph"]["b"], np.array(c["offsets"]).T,
                                            directed=True)
obstacles = np.array([[o["position"][0], o["position"][1], o["radius"]] for o in c["obstacles"]]).T
alpha, beta = spec["model"]["max_acceleration"], spec["model"]["max_speed"]
safe = concord.online.ZbfQpFilter([alpha] * N, [beta] * N, safety_distance=c["safety_distance"], gamma=c["gamma"],
                                  obstacles=obstacles)
x = np.array([a["x0"] for a in spec["agents"]], dtype=float).T  # 4×N: px, py, vx, vy
goal = np.array(spec["leader"]["value"][:2])[:, None] + np.array(c["offsets"]).T
start = np.linalg.norm(x[:2] - goal, axis=0).max()
leader = np.array(spec["leader"]["value"], dtype=float)
T = spec["time"]["step_s"]
steps = 1000 if "--short" in sys.argv else int(spec["time"]["horizon_s"] / T)
closest, clearance = np.inf, np.inf
for k in range(steps):
    u_hat = law(x, leader)  # (6.3)
    u = safe(x, u_hat)      # (6.24)
    x[:2] += T * x[2:] + 0.5 * T * T * u  # zero-order hold on (6.1)
    x[2:] += T * u
    closest = min(closest, np.linalg.norm(x[:2, 0] - x[:2, 1]))
    for o in obstacles.T:
        clearance = min(clearance, (np.linalg.norm(x[:2] - o[:2, None], axis=0) - o[2]).min())
dist = np.linalg.norm(x[:2] - goal, axis=0).max()
print(f"{steps} steps: closest pair {closest:.3f} m (D_s = {c['safety_distance']}), obstacle clearance "
      f"{clearance:.3f} m, farthest from goal {start:.3f} -> {dist:.3f} m")

# The Robotarium's call, on single integrators.
f = concord.robotarium.create_single_integrator_barrier_certificate_with_boundary()
rng = np.random.default_rng(1)
xs = np.vstack([np.linspace(-1.2, 1.2, 10), rng.uniform(-0.5, 0.5, 10)])
dxi = -xs  # everyone to the centre
for _ in range(200):
    xs = xs + 0.033 * f(dxi if _ == 0 else -xs, xs)
d = np.linalg.norm(xs[:, :, None] - xs[:, None, :], axis=0) + np.eye(10) * 9
print(f"robotarium: 10 robots driven to the centre, closest pair {d.min():.3f} m (safety radius 0.17)")

ok = closest > c["safety_distance"] and clearance > c["safety_distance"] and d.min() > 0.17 - 1e-3
ok = ok and (dist < 0.7 * start if "--short" in sys.argv else dist < 2 * c["goal_tolerance"])
sys.exit(0 if ok else 1)
