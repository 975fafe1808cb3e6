"""An independent reference for the Robotarium's single-integrator barrier certificate.

Written from the published method (Wang, Ames, Egerstedt, "Safety barrier
certificates for collisions-free multirobot systems", IEEE T-RO 2017; the
Robotarium's rps/utilities/barrier_certificates.py describes the same QP):
single integrators ẋ_i = u_i, h_ij = ‖x_i − x_j‖² − r², the condition
ḣ_ij ≥ −γ h_ij³, i.e. −2(x_i − x_j)ᵀ(u_i − u_j) ≤ γ h_ij³ for every pair
i < j, and (with a boundary [x_min, x_max, y_min, y_max]) per agent and wall
n_wᵀu_i ≤ 0.4γ (c_w − r/2 − n_wᵀx_i)³; every column of dxi first scaled to
norm ≤ magnitude_limit; then the dense QP

    minimise ½ vᵀ(2I)v − 2 dxiᵀv   (= Σ‖u_i − dxi_i‖² up to a constant)

over all C(N, 2) pair rows, solved by cvxopt — at rps' tolerances
(reltol = feastol = 1e-2) by default, or at tight ones for the exact optimum.
Used by python/tests/test_robotarium.py and bench/python_door.py.
"""

import numpy as np
from cvxopt import matrix, solvers

RPS_OPTIONS = {"show_progress": False, "reltol": 1e-2, "feastol": 1e-2, "maxiters": 50}
EXACT_OPTIONS = {"show_progress": False, "abstol": 1e-10, "reltol": 1e-10, "feastol": 1e-10, "maxiters": 200}


def clip(dxi, magnitude_limit):
    dxi = np.array(dxi, dtype=float, copy=True)
    norms = np.linalg.norm(dxi, axis=0)
    big = norms > magnitude_limit
    dxi[:, big] *= magnitude_limit / norms[big]
    return dxi


def constraint_rows(x, barrier_gain, safety_radius, boundary_points=None):
    """(A, b) of every pair row (i < j, in order) then, per agent, the four wall rows."""
    N = x.shape[1]
    iu, ju = np.triu_indices(N, 1)
    P = len(iu)
    rows = P + (4 * N if boundary_points is not None else 0)
    A = np.zeros((rows, 2 * N))
    b = np.zeros(rows)
    e = x[:, iu] - x[:, ju]  # 2×P
    h = np.sum(e * e, axis=0) - safety_radius**2
    k = np.arange(P)
    A[k, 2 * iu] = -2 * e[0]
    A[k, 2 * iu + 1] = -2 * e[1]
    A[k, 2 * ju] = 2 * e[0]
    A[k, 2 * ju + 1] = 2 * e[1]
    b[:P] = barrier_gain * h**3
    if boundary_points is not None:
        x_min, x_max, y_min, y_max = boundary_points
        g = 0.4 * barrier_gain
        m = r2 = safety_radius / 2
        del r2
        for a in range(N):
            base = P + 4 * a
            A[base, 2 * a + 1], b[base] = 1.0, g * (y_max - m - x[1, a]) ** 3
            A[base + 1, 2 * a + 1], b[base + 1] = -1.0, g * (-y_min - m + x[1, a]) ** 3
            A[base + 2, 2 * a], b[base + 2] = 1.0, g * (x_max - m - x[0, a]) ** 3
            A[base + 3, 2 * a], b[base + 3] = -1.0, g * (-x_min - m + x[0, a]) ** 3
    return A, b


def barrier_certificate(dxi, x, barrier_gain=100.0, safety_radius=0.17, magnitude_limit=0.2, boundary_points=None,
                        options=None):
    """(u 2×N, objective Σ‖u_i − ĉ_i‖², cvxopt status). The status is "optimal", or
    "near_optimal" when cvxopt stopped ("unknown") with a relative gap and a primal
    infeasibility both ≤ 1e-8 (tight tolerances can stall it at rounding level)."""
    N = dxi.shape[1]
    c = clip(dxi, magnitude_limit)
    A, b = constraint_rows(x, barrier_gain, safety_radius, boundary_points)
    H = matrix(2.0 * np.eye(2 * N))
    f = matrix(-2.0 * np.reshape(c, 2 * N, order="F"))
    if A.shape[0] == 0:
        return c, 0.0, "optimal"
    sol = solvers.qp(H, f, matrix(A), matrix(b), options=dict(options or RPS_OPTIONS))
    u = np.reshape(np.array(sol["x"]).ravel(), (2, -1), order="F")
    status = sol["status"]
    if status == "unknown" and sol["primal infeasibility"] is not None and sol["relative gap"] is not None:
        if sol["primal infeasibility"] <= 1e-8 and abs(sol["relative gap"]) <= 1e-8:
            status = "near_optimal"
    return u, float(np.sum((u - c) ** 2)), status


def violations(u, x, barrier_gain, safety_radius, boundary_points=None, requested=None, strict=False):
    """(worst (Av − b)₊ over every row, number of rows violated, largest allowance).

    strict: a row is violated when Av > b. Otherwise when Av − b exceeds the
    rounding of the row at the data's scale, 16ε(|b| + Σ_k |A_k|(|v_k| + |ĉ_k|))
    with ĉ the (clipped) request: what a solver working in double precision
    on that row can promise."""
    A, b = constraint_rows(x, barrier_gain, safety_radius, boundary_points)
    if A.shape[0] == 0:
        return 0.0, 0, 0.0
    v = np.reshape(u, -1, order="F")
    excess = A @ v - b
    c = np.zeros_like(v) if requested is None else np.abs(np.reshape(requested, -1, order="F"))
    rounding = 0.0 if strict else 16 * np.finfo(float).eps * (np.abs(b) + np.abs(A) @ (np.abs(v) + c))
    return float(max(0.0, excess.max())), int(np.sum(excess > rounding)), float(np.max(rounding))


def random_scene(rng, N, safety_radius=0.17, arena=(-1.6, 1.6, -1.0, 1.0), spacing=1.05, speed=0.3):
    """N positions in the arena at least spacing·r apart (rejection sampling) and requested
    velocities: half of the agents drive towards the arena's centre (so pairs meet), the rest at random."""
    x_min, x_max, y_min, y_max = arena
    pts = []
    while len(pts) < N:
        p = np.array([rng.uniform(x_min + 0.1, x_max - 0.1), rng.uniform(y_min + 0.1, y_max - 0.1)])
        if all(np.linalg.norm(p - q) > spacing * safety_radius for q in pts):
            pts.append(p)
    x = np.array(pts).T
    dxi = rng.normal(scale=speed, size=(2, N))
    towards = rng.random(N) < 0.5
    dxi[:, towards] = -x[:, towards] * speed * rng.uniform(0.5, 3.0, size=towards.sum())
    return dxi, x
