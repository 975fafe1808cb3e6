#!/usr/bin/python3
"""Times scipy.linalg.solve_continuous_are / solve_discrete_are on the real
cases of tests/data/riccati/ and prints one JSON object
{name: {"time_s": median wall time, "rel_residual": ||Res||_F/||X||_F (double),
"runs": k, "X": scipy's solution}}; the C++ side evaluates both solutions'
residuals with the same long-double evaluator.
Called by bench/riccati_vs_scipy.cc in the same run (same matrices, same machine).
Usage: riccati_vs_scipy.py DATA_DIR/riccati [name ...]"""
import glob, json, os, statistics, sys, time
import numpy as np
import scipy.linalg as sl


def mat(x):
    return np.array(x, dtype=float)


def residual(kind, A, B, Q, R, S, E, X):
    n, m = B.shape
    E = np.eye(n) if E is None else E
    S = np.zeros((n, m)) if S is None else S
    if kind == "care":
        M = E.T @ X @ B + S
        return A.T @ X @ E + E.T @ X @ A - M @ np.linalg.solve(R, M.T) + Q
    M = A.T @ X @ B + S
    return A.T @ X @ A - E.T @ X @ E - M @ np.linalg.solve(R + B.T @ X @ B, M.T) + Q


def main():
    folder = sys.argv[1]
    only = set(sys.argv[2:])
    out = {}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        d = json.load(open(path))
        if only and d["name"] not in only:
            continue
        if any(isinstance(d[k], dict) or (isinstance(d[k], list) and any(isinstance(v, dict) for r in d[k] for v in r))
               for k in ("A", "B", "Q", "R", "S", "E") if k in d):
            continue  # complex: Concord rejects these
        A, B, Q, R = (mat(d[k]) for k in "ABQR")
        S = mat(d["S"]) if "S" in d else None
        E = mat(d["E"]) if "E" in d else None
        solve = sl.solve_continuous_are if d["kind"] == "care" else sl.solve_discrete_are
        times, X, err = [], None, None
        runs = 1 if A.shape[0] > 200 else 5
        for _ in range(runs):
            t = time.perf_counter()
            try:
                X = solve(A, B, Q, R, e=E, s=S)
            except Exception as e:  # scipy raises on some cases
                err = str(e)
                break
            times.append(time.perf_counter() - t)
        if err is not None:
            out[d["name"]] = {"error": err}
            continue
        res = np.linalg.norm(residual(d["kind"], A, B, Q, R, S, E, X)) / np.linalg.norm(X)
        out[d["name"]] = {"time_s": statistics.median(times), "rel_residual": float(res), "runs": runs,
                          "X": X.tolist()}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
