"""concord.online on numpy arrays: Chapter 6's ZBF-QP filter (6.24) for double integrators
(states 4×N, inputs 2×N) against the barrier (6.15), (6.21) and per-agent QPs solved here
with cvxopt, and the LQR consensus law (6.3) against its formula."""

import os

import numpy as np
import pytest
from cvxopt import matrix, solvers

import concord
from conftest import SOURCE_DIR

ALPHA, BETA, GAMMA, DS = 1.0, 0.5, 0.1, 0.1


def barrier_terms(pi, vi, pj, vj, alpha_sum, D, gamma):
    """h_ij (6.15) and b_ij (6.21) of the thesis, written out here."""
    dp, dv = pi - pj, vi - vj
    d = np.linalg.norm(dp)
    root = np.sqrt(2 * alpha_sum * (d - D))
    h = root + dp @ dv / d
    b = gamma * h**3 * d - (dv @ dp) ** 2 / d**2 + dv @ dv + alpha_sum * (dv @ dp) / root
    return h, b


def neighbour_radius(alpha_i, alpha_min, beta_i, beta_max):
    """(6.23) with the square (docs/thesis_notes.md)."""
    s = 2 * (alpha_i + alpha_min)
    return DS + (np.cbrt(s / GAMMA) + beta_i + beta_max) ** 2 / s


def scene(rng, N):
    # Agents on a ring heading for the antipodal point (the swap), slow enough that no
    # velocity barrier binds (k_v(β − ‖v‖∞) ≥ α), so the share of (6.22) is α_i/(α_i + α_j).
    ang = 2 * np.pi * np.arange(N) / N + rng.uniform(-0.05, 0.05, N)
    p = 0.6 * np.vstack([np.cos(ang), np.sin(ang)])
    v = -0.3 * p / np.linalg.norm(p, axis=0) + rng.uniform(-0.05, 0.05, (2, N))
    u_nom = -0.8 * p / np.linalg.norm(p, axis=0)
    return np.vstack([p, v]), u_nom


def agent_qp(u_hat, rows_a, rows_b, alpha):
    """min ½‖u − û‖² s.t. a_kᵀu ≤ b_k, |u_c| ≤ α, by cvxopt at tight tolerances."""
    G = np.vstack([np.array(rows_a).reshape(-1, 2), np.eye(2), -np.eye(2)])
    h = np.concatenate([rows_b, [alpha] * 4])
    sol = solvers.qp(matrix(np.eye(2)), matrix(-u_hat), matrix(G), matrix(h),
                     options={"show_progress": False, "abstol": 1e-12, "reltol": 1e-12, "feastol": 1e-12})
    return np.array(sol["x"]).ravel()


@pytest.mark.parametrize("N", [6, 12])
def test_zbf_filter_is_the_per_agent_qp_and_keeps_every_pair(N):
    rng = np.random.default_rng(N)
    x, u_nom = scene(rng, N)
    alpha, beta = np.full(N, ALPHA), np.full(N, BETA)
    f = concord.online.ZbfQpFilter(alpha, beta, safety_distance=DS, gamma=GAMMA)
    u, d = f(x, u_nom, diagnostics=True)
    assert u.shape == (2, N)
    assert d["status"] == "solved" and d["infeasible"] == 0, d
    R = neighbour_radius(ALPHA, ALPHA, BETA, BETA)
    p, v = x[:2], x[2:]
    active = 0
    for i in range(N):
        rows_a, rows_b = [], []
        for j in range(N):
            if j == i or np.linalg.norm(p[:, i] - p[:, j]) > R:
                continue
            h, b = barrier_terms(p[:, i], v[:, i], p[:, j], v[:, j], 2 * ALPHA, DS, GAMMA)
            assert h > 0
            rows_a.append(-(p[:, i] - p[:, j]))
            rows_b.append(0.5 * b)  # (6.22): α_i/(α_i + α_j) = ½
            # (6.19) for the pair, from both agents' answers.
            lhs = -(p[:, i] - p[:, j]) @ (u[:, i] - u[:, j])
            assert lhs <= b + 1e-9 * (1 + abs(b))
        u_ref = agent_qp(u_nom[:, i], rows_a, np.array(rows_b), ALPHA)
        np.testing.assert_allclose(u[:, i], u_ref, atol=1e-6)
        active += np.linalg.norm(u[:, i] - u_nom[:, i]) > 1e-6
        assert np.abs(u[:, i]).max() <= ALPHA + 1e-12
    assert active > 0  # the scene makes the filter act
    assert d["pair_constraints"] > 0 and np.isfinite(d["min_barrier"])


def test_zbf_filter_obstacles_and_bad_arguments():
    f = concord.online.ZbfQpFilter([1.0], [0.5], obstacles=np.array([[1.0], [0.0], [0.3]]))
    # One agent heading into a circular obstacle: the filter brakes it ((6.23) with α_j = β_j = 0).
    u, d = f(np.array([[0.0], [0.0], [0.4], [0.0]]), np.array([[1.0], [0.0]]), diagnostics=True)
    assert d["obstacle_constraints"] == 1
    assert u[0, 0] < 1.0
    with pytest.raises(ValueError, match=r"states must be 4×1, got 2×1"):
        f(np.zeros((2, 1)), np.zeros((2, 1)))
    with pytest.raises(ValueError, match=r"u_nominal must be a 2×1 array"):
        f(np.zeros((4, 1)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="alpha must be > 0"):
        concord.online.ZbfQpFilter([1.0, -1.0], [0.5, 0.5])
    with pytest.raises(ValueError, match="beta must have 2 entries, got 1"):
        concord.online.ZbfQpFilter([1.0, 1.0], [0.5])
    with pytest.raises(ValueError, match="gamma must be > 0"):
        concord.online.ZbfQpFilter([1.0], [0.5], gamma=-0.1)
    with pytest.raises(ValueError, match="obstacles must have radii"):
        concord.online.ZbfQpFilter([1.0], [0.5], obstacles=[[0.0], [0.0], [-1.0]])
    with pytest.raises(ValueError, match="sensing_radius_m"):
        concord.online.ZbfQpFilter([1.0], [0.5], sensing_radius=0.5)  # below (6.23)


def test_lqr_consensus_law_from_its_gains():
    g = concord.design.lqr_consensus(os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch6.yaml")).gains
    rng = np.random.default_rng(3)
    N = 5
    Adj = (rng.random((N, N)) < 0.5).astype(float)
    Adj = np.triu(Adj, 1)
    Adj = Adj + Adj.T
    b = np.zeros(N)
    b[0] = 1.0
    delta = rng.normal(size=(2, N))
    ctrl = concord.online.LqrConsensusController(g, Adj, b, delta)
    x = rng.normal(size=(4, N))
    xr = rng.normal(size=4)
    u = ctrl(x, xr)
    dbar = np.vstack([delta, np.zeros((2, N))])
    e = x - dbar
    ref = np.zeros((2, N))
    for i in range(N):  # (6.3)
        s = sum(Adj[i, j] * (e[:, i] - e[:, j]) for j in range(N)) + b[i] * (e[:, i] - xr)
        ref[:, i] = -g.c * g.K @ s
    np.testing.assert_allclose(u, ref, rtol=1e-13, atol=1e-13)
    with pytest.raises(ValueError, match=r"states must be 4×5"):
        ctrl(np.zeros((4, 4)), xr)
    with pytest.raises(ValueError, match="leader must have 4 entries"):
        ctrl(x, np.zeros(3))
    with pytest.raises(TypeError, match="gains must be LqrConsensusGains"):
        concord.online.LqrConsensusController({"K": 1}, Adj, b)


def test_ismc_network_in_a_python_loop_reproduces_the_command_line(tmp_path):
    """Chapter 2: the controllers set up from the committed gains file and stepped here, on the
    plant (2.1) written out in numpy, give the states `concord simulate --gains` writes."""
    import csv
    import subprocess
    import yaml
    from conftest import TOOL
    problem = os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch2.yaml")
    gains_path = os.path.join(SOURCE_DIR, "examples", "data", "chapter2_gains.json")
    p = subprocess.run([TOOL, "simulate", problem, "--gains", gains_path, "--out", str(tmp_path), "--json"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    with open(tmp_path / "x.csv", newline="") as f:
        rows = list(csv.reader(f))[1:]
    X_cli = np.array([[float(v) for v in r[1:]] for r in rows])  # steps+1 × 2N
    with open(problem) as f:
        spec = yaml.safe_load(f)
    g = concord.gains.load(gains_path)
    N = len(spec["agents"])
    Adj = np.zeros((N, N))
    for i, j in spec["graph"]["edges"]:
        Adj[i, j] = Adj[j, i] = 1.0
    c = spec["controller"]
    net = concord.online.IsmcNetwork(g, Adj, c["scales"], omega=c["Omega"], boundary_layer=c["phi"],
                                     disturbance_bound=c["disturbance_bound"], max_delay_steps=1)
    A, Ad, B, D = (np.array(spec["model"][k]) for k in ("A", "Ad", "B", "D"))
    x = np.array([a["x0"] for a in spec["agents"]], dtype=float).T  # 2×N
    history = [x.copy(), x.copy()]  # x(k) = x(0) for k < 0 (history_value)
    T = spec["time"]["step_s"]
    traj = [x.T.reshape(-1).copy()]
    sent = 0
    for k in range(spec["time"]["steps"]):
        d = abs(np.sin(k))  # d(k) = |sin k| (delay_profile), rounded to {0, 1} steps; w(k) = |sin k|
        u = net.step(x, time_s=T * k, delay=d)
        assert net.status == "solved"
        sent += int(net.transmitted.sum())
        steps = int(np.floor(d + 0.5))
        x_delayed = history[-1 - steps]
        x = A @ x + Ad @ x_delayed + B @ u + D * d  # (2.1)
        history = [history[-1], x.copy()]
        traj.append(x.T.reshape(-1).copy())
    X = np.array(traj)
    assert X.shape == X_cli.shape
    np.testing.assert_allclose(X, X_cli, rtol=0, atol=1e-12)
    with open(tmp_path / "events.csv", newline="") as f:
        events = list(csv.reader(f))[1:]  # one row (t, agent) per transmission (2.10)
    assert sent == len(events) > 0
    with pytest.raises(TypeError, match="gains must be IsmcGains"):
        concord.online.IsmcNetwork(concord.design.lqr_consensus(
            os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch6.yaml")).gains, Adj, c["scales"])
    with pytest.raises(ValueError, match=r"x must be 2×6, got 2×5"):
        net.step(np.zeros((2, 5)))
    with pytest.raises(ValueError, match="scales must have 6 entries"):
        concord.online.IsmcNetwork(g, Adj, [1.0, 2.0])
