#!/usr/bin/python3
"""The Python door against its peers, in the same run (on demand, never asserted):

1. The Robotarium's barrier certificate: concord.robotarium (centralized, exact) called from
   Python against the Robotarium algorithm (python/tests/robotarium_reference.py: rps' dense
   cvxopt QP over all C(N,2) pairs at reltol = feastol = 1e-2) at N = 10, 50, 100, 500 on the
   same random scenes. Prints the median wall time of each, the ratio, and the worst violation
   of any pair row (max (Av − b)₊ over all C(N,2) rows, evaluated independently) of each.
   At N = 500 the reference's A has 124,750 × 1,000 entries (1 GB dense); it is given to cvxopt
   as a sparse matrix there (same QP, same solver and tolerances) unless --dense-500.
2. care/dare from Python against scipy.linalg.solve_continuous_are/solve_discrete_are on the
   real cases of tests/data/riccati: the median of the per-case ratios of median wall times.

Usage: PYTHONPATH=build/python python3 bench/python_door.py [--repeat K] [--dense-500] [--skip-riccati]
"""

import glob
import json
import os
import statistics
import sys
import time

import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.join(ROOT, "python", "tests"))

import concord  # noqa: E402
import robotarium_reference as ref  # noqa: E402
from cvxopt import matrix, solvers, spmatrix  # noqa: E402


def median_time(f, repeat):
    times = []
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def reference_sparse(dxi, x, gamma=100.0, r=0.17, m=0.2):
    """The same QP as ref.barrier_certificate with A stored sparse (4 entries per pair row)."""
    N = dxi.shape[1]
    c = ref.clip(dxi, m)
    iu, ju = np.triu_indices(N, 1)
    e = x[:, iu] - x[:, ju]
    h = np.sum(e * e, axis=0) - r * r
    P = len(iu)
    rows = np.repeat(np.arange(P), 4)
    cols = np.stack([2 * iu, 2 * iu + 1, 2 * ju, 2 * ju + 1], axis=1).ravel()
    vals = np.stack([-2 * e[0], -2 * e[1], 2 * e[0], 2 * e[1]], axis=1).ravel()
    G = spmatrix(vals.tolist(), rows.tolist(), cols.tolist(), (P, 2 * N))
    H = spmatrix(2.0, range(2 * N), range(2 * N))
    f = matrix(-2.0 * np.reshape(c, 2 * N, order="F"))
    sol = solvers.qp(H, f, G, matrix(gamma * h**3), options=dict(ref.RPS_OPTIONS))
    return np.reshape(np.array(sol["x"]).ravel(), (2, -1), order="F")


def worst_violation(u, x, gamma=100.0, r=0.17):
    N = x.shape[1]
    iu, ju = np.triu_indices(N, 1)
    e = x[:, iu] - x[:, ju]
    h = np.sum(e * e, axis=0) - r * r
    lhs = -2 * np.sum(e * (u[:, iu] - u[:, ju]), axis=0)
    excess = lhs - gamma * h**3
    return max(0.0, float(excess.max())), int(np.sum(excess > 0))


def barrier(repeat, dense_500):
    print("barrier certificate (gamma 100, r 0.17, m 0.2), median wall time over", repeat, "calls")
    print(f"{'N':>5} {'concord_s':>11} {'reference_s':>12} {'ratio':>8} {'concord_worst':>14} {'concord_viol':>12} "
          f"{'ref_worst':>11} {'ref_viol':>9}  reference")
    for N in (10, 50, 100, 500):
        rng = np.random.default_rng(N)
        dxi, x = ref.random_scene(rng, N, arena=(-1.6, 1.6, -1.0, 1.0) if N <= 100 else (-4.0, 4.0, -2.5, 2.5))
        f = concord.robotarium.create_single_integrator_barrier_certificate()
        f(dxi, x)  # storage set up for this N (as the Robotarium's loop: every later call reuses it)
        t_c, u_c = median_time(lambda: f(dxi, x), repeat)
        status = f.last_diagnostics["status"]
        sparse = N > 100 and not dense_500
        if sparse:
            t_r, u_r = median_time(lambda: reference_sparse(dxi, x), max(1, repeat // 5))
        else:
            t_r, u_r = median_time(lambda: ref.barrier_certificate(dxi, x)[0], max(1, repeat // 5 if N >= 100 else repeat))
        wc, nc = worst_violation(u_c, x)
        wr, nr = worst_violation(u_r, x)
        print(f"{N:>5} {t_c:>11.3e} {t_r:>12.3e} {t_r / t_c:>8.1f} {wc:>14.3e} {nc:>12d} {wr:>11.3e} {nr:>9d}  "
              f"{'cvxopt, A sparse' if sparse else 'cvxopt, A dense (rps)'}; concord {status}")


def riccati(repeat):
    import scipy.linalg as sla
    ratios = []
    for path in sorted(glob.glob(os.path.join(ROOT, "tests", "data", "riccati", "*.json"))):
        with open(path) as fh:
            d = json.load(fh)
        if any(isinstance(v, dict) for k in ("A", "B", "Q", "R", "S", "E") for v in [d.get(k)]) or any(
                isinstance(v, dict) for k in ("A", "B", "Q", "R", "S", "E") if isinstance(d.get(k), list)
                for row in d[k] if isinstance(row, list) for v in row):
            continue  # complex cases: Concord refuses them
        M = {k: np.array(d[k], dtype=float) if d.get(k) is not None else None for k in ("A", "B", "Q", "R", "S", "E")}
        for k in ("B", "S"):
            if M[k] is not None and M[k].ndim == 1:
                M[k] = M[k].reshape(-1, 1)
        for k in ("Q", "R", "A", "E"):
            if M[k] is not None and M[k].ndim < 2:
                M[k] = M[k].reshape(1, -1) if M[k].ndim == 1 else M[k].reshape(1, 1)
        disc = d["kind"] == "dare"
        ours = concord.riccati.dare if disc else concord.riccati.care
        theirs = sla.solve_discrete_are if disc else sla.solve_continuous_are
        k = max(1, repeat if M["A"].shape[0] <= 100 else 1)
        t_c, _ = median_time(lambda: ours(M["A"], M["B"], M["Q"], M["R"], S=M["S"], E=M["E"]), k)
        try:
            t_s, _ = median_time(lambda: theirs(M["A"], M["B"], M["Q"], M["R"], e=M["E"], s=M["S"]), k)
        except Exception:  # scipy refuses or fails the case (carex_2.6): no ratio
            continue
        ratios.append(t_s / t_c)
    print(f"care/dare from Python vs scipy on {len(ratios)} cases: median time ratio scipy/concord "
          f"{statistics.median(ratios):.2f} (>1: concord faster; min {min(ratios):.2f}, max {max(ratios):.2f})")


def main():
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 10
    barrier(repeat, "--dense-500" in sys.argv)
    if "--skip-riccati" not in sys.argv:
        riccati(5)


if __name__ == "__main__":
    main()
