"""Chapter 2 from Python: Theorem 2.1 gains, then the event-triggered ISMC
controllers (2.10), (2.28) stepped in a numpy loop of the reactors (2.1).

    python3 examples/python/chapter2_ismc.py [--short]

Without --short the gains are designed here (concord.design.theorem_2_1 at
ε = 0.002, τ_M = 0.5 and the problem's gain search); with --short the
committed examples/data/chapter2_gains.json is loaded (concord.gains.load).
Exits 1 unless the scaled disagreement shrinks tenfold in 100 steps.
"""

import os
import sys

import numpy as np
import yaml

import concord

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PROBLEM = os.path.join(ROOT, "problems", "data", "thesis_ch2.yaml")

with open(PROBLEM) as f:
    spec = yaml.safe_load(f)
if "--short" in sys.argv:
    gains = concord.gains.load(os.path.join(ROOT, "examples", "data", "chapter2_gains.json"))
else:
    result = concord.design.theorem_2_1(PROBLEM, epsilon=0.002, tau_max=1.0)
    gains = result.gains
    if gains is None:
        sys.exit(f"no certified gains: {result.report.get('selected')}")
print(f"gains: K = {gains.K.ravel()}, ε = {gains.epsilon:.4g}, τ_M = {gains.tau_max}, γ = {gains.gamma:.4g}, "
      f"certificate passed: {gains.check_certificate()['passed']}")

N = len(spec["agents"])
adjacency = np.zeros((N, N))
for i, j in spec["graph"]["edges"]:
    adjacency[i, j] = adjacency[j, i] = 1.0
c = spec["controller"]
alpha = np.array(c["scales"])
net = concord.online.IsmcNetwork(gains, adjacency, alpha, omega=c["Omega"], boundary_layer=c["phi"],
                                 disturbance_bound=c["disturbance_bound"], max_delay_steps=1)
A, Ad, B, D = (np.array(spec["model"][k]) for k in ("A", "Ad", "B", "D"))
x = np.array([a["x0"] for a in spec["agents"]], dtype=float).T  # 2×N
previous = x.copy()  # x(k − 1), with x(k) = x(0) for k < 0


def disagreement(x):
    s = x / alpha
    return np.abs(s[:, :, None] - s[:, None, :]).max()


start, sent = disagreement(x), 0
for k in range(100):
    d = abs(np.sin(k))  # delay d(k) and disturbance w(k), as the scenario
    u = net.step(x, time_s=0.1 * k, delay=d)
    sent += int(net.transmitted.sum())
    delayed = previous if round(d) == 1 else x
    previous, x = x, A @ x + Ad @ delayed + B @ u + D * d  # (2.1)
end = disagreement(x)
print(f"scaled disagreement {start:.4f} -> {end:.5f}, {sent}/{100 * N} transmissions")
sys.exit(0 if end < 0.1 * start else 1)
