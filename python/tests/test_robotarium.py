"""concord.robotarium against an independent cvxopt implementation of the
Robotarium's algorithm (robotarium_reference.py) on random scenes, N = 10 … 100."""

import numpy as np
import pytest

import concord
import robotarium_reference as ref

GAMMA, RADIUS, LIMIT = 100.0, 0.17, 0.2
SIZES = [10, 25, 50, 100]


def pair_check(u, x, gamma=GAMMA, radius=RADIUS, boundary=None, requested=None, strict=False):
    """Every pair (and wall) row of all C(N, 2), evaluated here: (worst excess, rows violated)."""
    worst, count, _ = ref.violations(u, x, gamma, radius, boundary, requested, strict)
    return worst, count


@pytest.mark.parametrize("N", SIZES)
@pytest.mark.parametrize("seed", [1, 2])
def test_centralized_matches_exact_qp_and_every_pair_holds(N, seed):
    rng = np.random.default_rng(1000 * N + seed)
    dxi, x = ref.random_scene(rng, N)
    f = concord.robotarium.create_single_integrator_barrier_certificate(GAMMA, RADIUS, LIMIT)
    u, d = f(dxi, x, diagnostics=True)
    assert u.shape == (2, N) and u.dtype == np.float64
    assert d["status"] == "solved", d
    # The diagnostics: the smallest barrier value and slack over the rows formed, from here.
    A, b = ref.constraint_rows(x, GAMMA, RADIUS)
    slack = b - A @ np.reshape(u, -1, order="F")
    iu, ju = np.triu_indices(N, 1)
    h = np.sum((x[:, iu] - x[:, ju]) ** 2, axis=0) - RADIUS**2
    assert d["min_barrier"] == pytest.approx(h.min(), rel=1e-12)
    assert d["min_slack"] == pytest.approx(slack.min(), rel=1e-6, abs=1e-12)
    assert d["violations"] == 0 and d["max_violation"] == 0.0
    # Every pair constraint of all C(N, 2), evaluated here, holds — strictly
    # (the centralized QP solves its rows tightened by 1e-9·(1 + |b|)).
    worst, count = pair_check(u, x, strict=True)
    assert count == 0, (worst, count)
    # The objective is the exact centralized QP's (cvxopt at 1e-11, all pairs).
    u_exact, obj_exact, status = ref.barrier_certificate(dxi, x, GAMMA, RADIUS, LIMIT, options=ref.EXACT_OPTIONS)
    assert status in ("optimal", "near_optimal")
    obj = float(np.sum((u - ref.clip(dxi, LIMIT)) ** 2))
    assert abs(obj - d["objective"]) <= 1e-12 * (1 + obj)
    assert abs(obj - obj_exact) <= 1e-6, (obj, obj_exact)
    assert np.max(np.abs(u - u_exact)) <= 1e-4
    # The Robotarium's own tolerance (1e-2) may break some pair rows; reported, not asserted.
    u_rps, obj_rps, _ = ref.barrier_certificate(dxi, x, GAMMA, RADIUS, LIMIT)
    rps_worst, rps_count = pair_check(u_rps, x)
    print(f"N={N} seed={seed}: concord obj {obj:.9g}, exact {obj_exact:.9g}; rps-tolerance reference: "
          f"{rps_count} violated rows, worst {rps_worst:.3g}")


@pytest.mark.parametrize("N", SIZES)
def test_distributed_is_feasible_and_reports_its_gap(N):
    rng = np.random.default_rng(77 + N)
    dxi, x = ref.random_scene(rng, N)
    f = concord.robotarium.create_single_integrator_barrier_certificate(GAMMA, RADIUS, LIMIT, mode="distributed")
    u, d = f(dxi, x, diagnostics=True)
    assert d["mode"] == "distributed"
    assert d["status"] == "solved", d
    assert d["fallbacks"] == 0
    # Every pair row holds to the rounding of a double-precision solve at the
    # data's scale (the per-agent 2-D solver meets its active rows with equality).
    worst, count = pair_check(u, x, requested=ref.clip(dxi, LIMIT))
    assert count == 0, (worst, count)
    _, obj_exact, _ = ref.barrier_certificate(dxi, x, GAMMA, RADIUS, LIMIT, options=ref.EXACT_OPTIONS)
    obj = float(np.sum((u - ref.clip(dxi, LIMIT)) ** 2))
    gap = obj - obj_exact
    assert gap >= -1e-6  # a feasible point cannot beat the optimum
    print(f"N={N}: distributed objective {obj:.6g}, exact {obj_exact:.6g}, gap {gap:.3g} "
          f"(infeasible {d['infeasible']}, repaired {d['repaired']})")


@pytest.mark.parametrize("mode", ["centralized", "distributed"])
def test_with_boundary_matches_the_reference_rows(mode):
    rng = np.random.default_rng(5)
    boundary = [-1.6, 1.6, -1.0, 1.0]
    dxi, x = ref.random_scene(rng, 30)
    # Drive everyone outwards, towards the walls.
    dxi = x * 1.0
    f = concord.robotarium.create_single_integrator_barrier_certificate_with_boundary(
        GAMMA, RADIUS, LIMIT, boundary_points=boundary, mode=mode)
    u, d = f(dxi, x, diagnostics=True)
    assert d["status"] == "solved", d
    assert d["wall_rows"] == 4 * 30
    worst, count = pair_check(u, x, boundary=boundary, requested=ref.clip(dxi, LIMIT), strict=mode == "centralized")
    assert count == 0, worst
    if mode == "centralized":
        _, obj_exact, _ = ref.barrier_certificate(dxi, x, GAMMA, RADIUS, LIMIT, boundary, options=ref.EXACT_OPTIONS)
        assert abs(d["objective"] - obj_exact) <= 1e-6


def test_clipping_and_shapes_as_rps():
    rng = np.random.default_rng(9)
    N = 12
    # Far apart: no pair row can bind, so the answer is the clipped request.
    x = np.vstack([np.linspace(-10, 10, N), np.zeros(N)]) * 3
    dxi = rng.normal(scale=0.5, size=(2, N))
    dxi[:, 0] = [0.05, 0.0]  # below the limit: unchanged
    keep = dxi.copy()
    for mode in ("centralized", "distributed"):
        f = concord.robotarium.create_single_integrator_barrier_certificate(mode=mode)
        u = f(dxi, x)
        assert u.shape == (2, N)
        np.testing.assert_allclose(u, ref.clip(dxi, 0.2), atol=1e-8)
        assert np.all(np.linalg.norm(u, axis=0) <= 0.2 + 1e-8)
        np.testing.assert_array_equal(dxi, keep)  # not modified in place (rps scales its argument)
        assert f.last_diagnostics["clipped"] == int(np.sum(np.linalg.norm(keep, axis=0) > 0.2))
    # One agent, and agents given as lists.
    f = concord.robotarium.create_single_integrator_barrier_certificate()
    np.testing.assert_allclose(f([[1.0], [0.0]], [[0.0], [0.0]]), [[0.2], [0.0]], atol=1e-12)
    # The same certificate serves calls with another N.
    u = f(np.zeros((2, 3)), np.array([[0.0, 1.0, 2.0], [0.0, 0.0, 0.0]]))
    assert u.shape == (2, 3)
    np.testing.assert_allclose(u, 0.0, atol=1e-9)


def test_reach_radius_is_the_root_it_claims():
    # γ(R² − r²)³ = 4RU: pairs farther apart hold for any inputs of norm ≤ U.
    R = concord.online.SingleIntegratorBarrierCertificate.reach_radius(GAMMA, RADIUS, 0.2)
    assert R > RADIUS
    assert abs(GAMMA * (R * R - RADIUS**2) ** 3 - 4 * R * 0.2) <= 1e-9


def test_bad_arguments():
    with pytest.raises(ValueError, match="safety_radius must be > 0"):
        concord.robotarium.create_single_integrator_barrier_certificate(safety_radius=-0.1)
    with pytest.raises(ValueError, match="barrier_gain must be > 0"):
        concord.robotarium.create_single_integrator_barrier_certificate(barrier_gain=0)
    with pytest.raises(ValueError, match="magnitude_limit must be finite"):
        concord.robotarium.create_single_integrator_barrier_certificate(magnitude_limit=float("nan"))
    with pytest.raises(ValueError, match="mode must be"):
        concord.robotarium.create_single_integrator_barrier_certificate(mode="joint")
    with pytest.raises(ValueError, match="boundary_points must have 4 entries"):
        concord.robotarium.create_single_integrator_barrier_certificate_with_boundary(boundary_points=[0, 1, 2])
    with pytest.raises(ValueError, match="boundary_points must be"):
        concord.robotarium.create_single_integrator_barrier_certificate_with_boundary(boundary_points=[1, 0, 0, 1])
    f = concord.robotarium.create_single_integrator_barrier_certificate()
    with pytest.raises(ValueError, match=r"x must be a 2×3 array"):
        f(np.zeros((2, 3)), np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"dxi must be a 2×N array"):
        f(np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"x must be finite \(no NaN or Inf\), got nan at \[1, 0\]"):
        f(np.zeros((2, 2)), np.array([[0.0, 1.0], [np.nan, 0.0]]))
    with pytest.raises(TypeError, match="dxi must hold real numbers"):
        f(np.zeros((2, 2), dtype=complex), np.zeros((2, 2)))
