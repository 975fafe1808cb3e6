"""concord.riccati.care/dare on the CAREX/DAREX suites (tests/data/riccati), with scipy's
solve_continuous_are/solve_discrete_are run beside them (the C++ tests' reference), and
concord.lqr/dlqr against gains built from scipy's solutions."""

import csv
import glob
import json
import os

import numpy as np
import pytest
import scipy.linalg as sla

import concord
from conftest import DATA_DIR

RICCATI = os.path.join(DATA_DIR, "riccati")
HARD = {"carex_2.6", "scipy_care_case19"}  # as tests/design/riccati_test.cc


def load(name):
    with open(os.path.join(RICCATI, name + ".json")) as f:
        c = json.load(f)
    def mat(v):
        if isinstance(v, dict):
            return np.array(v["re"], dtype=float) + 1j * np.array(v["im"], dtype=float)
        return np.array(v, dtype=float)
    for k in ("A", "B", "Q", "R", "S", "E", "X_ref"):
        if k in c and c[k] is not None:
            c[k] = mat(c[k])
            if c[k].ndim == 1:
                c[k] = c[k].reshape(-1, 1) if k in ("B", "S") else c[k].reshape(1, -1)
    return c


def references():
    """best rel residual and best rel error per case over scipy and SLICOT (reference_solver_runs.tsv)."""
    best = {}
    with open(os.path.join(RICCATI, "reference_solver_runs.tsv")) as f:
        for row in csv.DictReader((l for l in f if not l.startswith("#")), delimiter="\t"):
            b = best.setdefault(row["name"], [np.inf, np.inf])
            if row["status"] != "ok":
                continue
            for k, key in enumerate(("rel_residual_F", "rel_err_vs_Xref_F")):
                try:
                    b[k] = min(b[k], float(row[key]))
                except ValueError:
                    pass
    return best


CASES = sorted(os.path.basename(p)[:-5] for p in glob.glob(os.path.join(RICCATI, "*.json")))
REFS = references()


def terms(c, X, discrete):
    """The residual of the generalized equation and the sum of its terms' Frobenius norms."""
    A, B, Q, R = c["A"], c["B"], c["Q"], c["R"]
    n, m = A.shape[0], B.shape[1]
    E = c.get("E") if c.get("E") is not None else np.eye(n)
    S = c.get("S") if c.get("S") is not None else np.zeros((n, m))
    if discrete:
        G = A.T @ X @ B + S
        t = [A.T @ X @ A, -E.T @ X @ E, -G @ np.linalg.solve(R + B.T @ X @ B, G.T), Q]
    else:
        G = E.T @ X @ B + S
        t = [A.T @ X @ E, E.T @ X @ A, -G @ np.linalg.solve(R, G.T), Q]
    return sum(t), sum(np.linalg.norm(x) for x in t)


def test_every_case_is_here():
    assert len(CASES) == 80
    assert set(CASES) <= set(REFS)


@pytest.mark.parametrize("name", CASES)
def test_case_as_accurate_as_the_better_reference(name):
    c = load(name)
    discrete = c["kind"] == "dare"
    solve = concord.riccati.dare if discrete else concord.riccati.care
    args = dict(S=c.get("S"), E=c.get("E"))
    if any(np.iscomplexobj(c[k]) for k in ("A", "B", "Q", "R")):
        with pytest.raises(TypeError, match="complex"):
            solve(c["A"], c["B"], c["Q"], c["R"], **args)
        return
    r = solve(c["A"], c["B"], c["Q"], c["R"], **args)
    assert r.status == "solved", r
    X = r.X
    n = c["A"].shape[0]
    assert X.shape == (n, n)
    best_res, best_err = REFS[name]
    bound = 1e-8 if name in HARD else max(1e-10, best_res)
    # The solver's own figure (in long double up to n = 200) meets the C++ test's bound ...
    assert r.rel_residual <= bound
    # ... and the residual evaluated here in double does, up to the rounding of that evaluation.
    res, scale = terms(c, X, discrete)
    assert np.linalg.norm(res) / np.linalg.norm(X) <= bound + 64 * np.finfo(float).eps * scale / np.linalg.norm(X)
    assert np.linalg.norm(X - X.T) <= 1e-14 * np.linalg.norm(X)
    # Closed loop, from the gain computed here.
    A, B, R = c["A"], c["B"], c["R"]
    E = c.get("E") if c.get("E") is not None else np.eye(n)
    S = c.get("S") if c.get("S") is not None else np.zeros((n, B.shape[1]))
    if discrete:
        K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A + S.T)
    else:
        K = np.linalg.solve(R, B.T @ X @ E + S.T)
    Acl = np.linalg.solve(E, A - B @ K)
    eig = np.linalg.eigvals(Acl)
    # The reported figure must agree with the one computed here where the spectrum is
    # well conditioned: a 1e-13 relative perturbation moves it by less than 1e-9
    # (DAREX 4.1's shift matrix is not: its eigenvalues move like ε^(1/n)).
    moved = np.linalg.eigvals(Acl + 1e-13 * np.linalg.norm(Acl) * np.random.default_rng(0).normal(size=Acl.shape))
    measure = (lambda e: np.abs(e).max()) if discrete else (lambda e: e.real.max())
    well_conditioned = abs(measure(moved) - measure(eig)) <= 1e-9 * max(1.0, abs(measure(eig)))
    assert r.closed_loop_stable
    if discrete:
        assert np.abs(eig).max() < 1.0
        if well_conditioned:
            assert abs(np.abs(eig).max() - r.closed_loop_spectral_radius) <= 1e-8
    else:
        assert eig.real.max() < 0.0
        if well_conditioned:
            assert abs(eig.real.max() - r.closed_loop_spectral_abscissa) <= 1e-8 * max(1.0, abs(eig.real.max()))
    if c.get("X_ref") is not None and np.size(c["X_ref"]):
        err = np.linalg.norm(X - c["X_ref"]) / np.linalg.norm(c["X_ref"])
        assert err <= max(1e-8, best_err)
    # scipy beside it: where scipy's answer is stabilising and accurate, the two agree.
    scipy_solve = sla.solve_discrete_are if discrete else sla.solve_continuous_are
    try:
        Xs = scipy_solve(c["A"], c["B"], c["Q"], c["R"], e=c.get("E"), s=c.get("S"))
    except (np.linalg.LinAlgError, ValueError):
        Xs = None  # scipy says it fails (carex_2.6)
    if Xs is not None and np.all(np.isfinite(Xs)):
        res_s, scale_s = terms(c, Xs, discrete)
        rel_s = np.linalg.norm(res_s) / np.linalg.norm(Xs)
        rel_c = np.linalg.norm(res) / np.linalg.norm(X)
        # Concord's residual is never worse than scipy's beyond rounding.
        assert rel_c <= max(bound, rel_s) + 64 * np.finfo(float).eps * scale / np.linalg.norm(X)


def test_no_stabilizing_solution_is_a_status():
    # ẋ = x + 0·u: the unstable mode cannot be moved; no stabilising X.
    r = concord.riccati.care([[1.0]], [[0.0]], [[1.0]], [[1.0]])
    assert r.status == "no_stabilizing_solution"
    assert not r.solved
    d = r.to_dict()
    assert d["kind"] == "care" and d["status"] == "no_stabilizing_solution"
    K, S, E = concord.lqr([[1.0]], [[0.0]], [[1.0]], [[1.0]])
    assert np.all(np.isnan(K)) and np.all(np.isnan(S))
    assert concord.lqr([[1.0]], [[0.0]], [[1.0]], [[1.0]]).status == "no_stabilizing_solution"
    r = concord.riccati.dare([[2.0]], [[0.0]], [[1.0]], [[1.0]])
    assert r.status == "no_stabilizing_solution"


def random_system(rng, n, m):
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, m))
    Q = rng.normal(size=(n, n))
    Q = Q @ Q.T + 0.1 * np.eye(n)
    R = rng.normal(size=(m, m))
    R = R @ R.T + 0.5 * np.eye(m)
    N = 0.1 * rng.normal(size=(n, m))
    return A, B, Q, R, N


@pytest.mark.parametrize("seed", range(8))
def test_lqr_against_scipy(seed):
    rng = np.random.default_rng(seed)
    n, m = 2 + seed % 5, 1 + seed % 3
    A, B, Q, R, N = random_system(rng, n, m)
    X = sla.solve_continuous_are(A, B, Q, R, s=N)
    K_ref = np.linalg.solve(R, B.T @ X + N.T)
    K, S, E = concord.lqr(A, B, Q, R, N)
    np.testing.assert_allclose(S, X, rtol=1e-8, atol=1e-10 * np.linalg.norm(X))
    np.testing.assert_allclose(K, K_ref, rtol=1e-8, atol=1e-10 * np.linalg.norm(K_ref))
    np.testing.assert_allclose(np.sort_complex(E), np.sort_complex(np.linalg.eigvals(A - B @ K_ref)), atol=1e-8)
    assert E.real.max() < 0
    K0, S0, _ = concord.lqr(A, B, Q, R)  # N omitted: no cross term
    X0 = sla.solve_continuous_are(A, B, Q, R)
    np.testing.assert_allclose(S0, X0, rtol=1e-8, atol=1e-10 * np.linalg.norm(X0))


@pytest.mark.parametrize("seed", range(8))
def test_dlqr_against_scipy(seed):
    rng = np.random.default_rng(100 + seed)
    n, m = 2 + seed % 5, 1 + seed % 3
    A, B, Q, R, N = random_system(rng, n, m)
    X = sla.solve_discrete_are(A, B, Q, R, s=N)
    K_ref = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A + N.T)
    result = concord.dlqr(A, B, Q, R, N)
    K, S, E = result
    assert result.status == "solved"
    np.testing.assert_allclose(S, X, rtol=1e-8, atol=1e-10 * np.linalg.norm(X))
    np.testing.assert_allclose(K, K_ref, rtol=1e-8, atol=1e-10 * np.linalg.norm(K_ref))
    np.testing.assert_allclose(np.sort_complex(E), np.sort_complex(np.linalg.eigvals(A - B @ K_ref)), atol=1e-8)
    assert np.abs(E).max() < 1


def test_thesis_double_integrator_gain():
    # The double integrator ẋ = [[0, 1], [0, 0]]x + [0, 1]ᵀu with Q = I, R = 1 in closed form
    # (the scalar case of (6.4)): K = [1, √3], S = [[√3, 1], [1, √3]]; R given as a scalar.
    K, S, E = concord.lqr([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.eye(2), 1.0)
    np.testing.assert_allclose(K, [[1.0, np.sqrt(3.0)]], rtol=1e-14)
    np.testing.assert_allclose(S, [[np.sqrt(3.0), 1.0], [1.0, np.sqrt(3.0)]], rtol=1e-14)
