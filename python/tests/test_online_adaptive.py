"""concord.online's adaptive networks of Chapters 3-5 against adaptive_reference.py, numpy
references written from the thesis' equations and the documented conventions, with every
parameter, graph and pinning read here from the scenario file (PyYAML), not from concord.

* AdaptiveBacksteppingNetwork (thesis_ch3.yaml): v of (3.38) and dc/dt of (3.6), (3.39);
  the sampled-data step (forward Euler of c between calls, the trigger (3.29)).
* RbfnnFaultTolerantNetwork (thesis_ch4.yaml): omega (4.31), theta-hat-dot (4.13),
  vartheta-hat-dot (4.33), the messages (4.4), (4.7); a safe failure; a closed loop on the
  reactors (4.44) integrated here keeps the output constraint (4.2).
* NussbaumMimoNetwork (thesis_ch5_case1.yaml square (5.24), thesis_ch5_case2.yaml
  non-square (5.28)): u and d/dt of [zeta, theta-hat, filter (5.19)].
* Bad arguments raise ValueError naming what is wrong.

Tolerance of the comparisons: rtol 1e-9 with an absolute floor of 1e-9 times the largest
entry compared. Both sides evaluate the same closed forms in double precision, in a
different order (the C++ takes Chapter 3's partial derivatives by automatic
differentiation, the reference by hand), so they differ by rounding: about 1e-16 relative
to the largest term, amplified by the cancellation in sums such as alpha_2, z_1 or
xi_2 - xi_1-dot and by the Nussbaum gain, to at most ~1e-12 on these states. A wrong term,
gain or sign changes the result by 1e-4 relative or more.
"""

import math
import os

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import adaptive_reference as ref
import concord
from conftest import SOURCE_DIR

DATA = os.path.join(SOURCE_DIR, "problems", "data")
CH3 = os.path.join(DATA, "thesis_ch3.yaml")
CH4 = os.path.join(DATA, "thesis_ch4.yaml")
CH5_1 = os.path.join(DATA, "thesis_ch5_case1.yaml")
CH5_2 = os.path.join(DATA, "thesis_ch5_case2.yaml")

RTOL = 1e-9


def assert_close(actual, expected, what):
    expected = np.asarray(expected, dtype=float)
    actual = np.asarray(actual, dtype=float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape}, expected {expected.shape}"
    floor = RTOL * max(1.0, float(np.max(np.abs(expected)))) if expected.size else 0.0
    np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=floor, err_msg=what)


# Every gain distinct from the others (the shipped files set most of them to 1, where a
# mix-up would not show), and, for Chapters 4 and 5, an RBF width at which the network's
# terms are not negligible (with the printed 0.1, |phi|^2 ~ 0 off the diagonal).
CH3_SETS = {"controller.k": [0.7, 1.3], "controller.Gamma": 1.4, "controller.Gamma_neighbour": 0.6,
            "controller.gamma": 0.8, "controller.rho": 0.25, "controller.zeta": 1.7, "controller.epsilon": 0.3,
            "controller.eta0": 0.35, "controller.eta_decay": 0.05, "controller.mu": 0.7, "controller.alpha": 0.4}
CH4_SETS = {"controller.rbf.width": 1.0, "controller.c": [9.0, 7.0], "controller.mu": 0.8, "controller.tau": 1.3,
            "controller.kappa": 0.05, "controller.delta": 0.03, "controller.epsilon": 0.2,
            "controller.k_a_bar": -0.3, "controller.k_b_bar": 0.5}
CH5_SETS = {"controller.rbf.width": 1.5, "controller.kappa": [4.0, 7.0], "controller.lambda": [0.7, 1.3],
            "controller.mu": [0.2, 0.05], "controller.filter.rho": [0.8, 1.2], "controller.filter.k": [15.0, 25.0],
            "controller.filter.beta": [2.0, 5.0]}


# ---- the reference checked on its own (no concord) ---------------------------------------


def test_reference_ch3_alpha2_cancels_the_derivative_of_alpha1():
    """The hand-derived alpha_2 of adaptive_reference equals -e_1 - k_2 e_2 - theta-hat sin x_1
    + d(alpha_1)/dt, the derivative taken by central differences along the flow (xdot_j1 =
    x_j2 since phi_1 = 0, zdot of (3.6)): (3.37) for n = 2 with the (d alpha_1/d z) zdot term."""
    prob = ref.load_problem(CH3, CH3_SETS)
    p = ref.Ch3Params(prob)
    A, _ = ref.graph(prob)
    rng = np.random.default_rng(7)
    h = 1e-6
    for _ in range(5):
        X = rng.uniform(-1, 1, (2, 4))
        for i in range(4):
            c = np.r_[rng.normal(size=2), np.zeros(3), rng.uniform(0, 1, 3)]
            nb = ref.ch3_neighbours(A, i, X)
            zdot = ref.ch3_zdot(X[:, i], nb)
            flow = np.vstack([X[1], np.zeros(4)])

            def a1(s):
                Xs = X + s * flow
                return ref.ch3_alpha1(Xs[:, i], c[0] + s * zdot, c[1], ref.ch3_neighbours(A, i, Xs), p)

            a1_dot = (a1(h) - a1(-h)) / (2 * h)
            vc = ref.ch3_virtual_controls(X[:, i], nb, c, p)
            expected = -vc["e1"] - p.k2 * vc["e2"] - c[1] * math.sin(X[0, i]) + a1_dot
            assert vc["alpha2"] == pytest.approx(expected, rel=1e-7, abs=1e-7)


def test_reference_transformations_have_their_partial_derivatives():
    """psi = d chi/dx (4.7), (5.4) and omega = d chi/dt (5.4) of the reference by central differences."""
    h = 1e-6
    p5 = ref.Ch5Params(ref.load_problem(CH5_1))
    p4 = ref.Ch4Params(ref.load_problem(CH4))
    rng = np.random.default_rng(11)
    for _ in range(10):
        t = rng.uniform(0, 20)
        ka, kb, _, _ = p5.bounds(t)
        x1 = rng.uniform(-0.8 * ka, 0.8 * kb)
        chi, psi, om = p5.transform(t, x1)
        np.testing.assert_allclose(psi, (p5.transform(t, x1 + h)[0] - p5.transform(t, x1 - h)[0]) / (2 * h),
                                   rtol=1e-6)
        np.testing.assert_allclose(om, (p5.transform(t + h, x1)[0] - p5.transform(t - h, x1)[0]) / (2 * h),
                                   rtol=1e-5, atol=1e-9)
        x = rng.uniform(-2.0, 1.8)
        assert p4.transform(x)[1] == pytest.approx((p4.transform(x + h)[0] - p4.transform(x - h)[0]) / (2 * h),
                                                   rel=1e-6)
    # The RBF layer: diagonal centres evenly spaced, the Gaussian of Section 4.2.2.
    c = ref.rbf_centres(3, 41, -2.0, 2.0)
    assert c.shape == (3, 41) and c[0, 0] == -2.0 and c[2, -1] == 2.0 and c[1, 20] == pytest.approx(0.0)
    Z = np.array([0.1, 0.2, 0.3])
    assert ref.rbf_basis(Z, c, 0.1)[21] == pytest.approx(math.exp(-np.sum((Z - 0.1) ** 2) / 0.01))


# ---- Chapter 3 --------------------------------------------------------------------------


def ch3_random_state(rng, m):
    """[z, theta-hat, theta-hat_ij (m), psi-hat >= 0, D-hat >= 0, p-hat >= 0]."""
    return np.r_[rng.uniform(-1, 1), rng.normal(), rng.normal(size=m), rng.uniform(0, 2, 3)]


@pytest.mark.parametrize("sets", [None, CH3_SETS, {**CH3_SETS, "controller.include_dalpha_dz": False}],
                         ids=["as_shipped", "distinct_gains", "as_printed_derivatives"])
def test_ch3_evaluate_matches_the_reference(sets):
    """net.evaluate: v (3.38) and dc/dt (3.6), (3.39) per agent against adaptive_reference.ch3_law
    at random states and controller states; the graph (complete digraph) and c(0)."""
    net = concord.online.AdaptiveBacksteppingNetwork(CH3, set=sets)
    prob = ref.load_problem(CH3, sets)
    p = ref.Ch3Params(prob)
    A, _ = ref.graph(prob)
    N = A.shape[0]
    assert net.num_agents == N and net.order == 2
    np.testing.assert_array_equal(np.asarray(net.adjacency), A)
    m = [int(np.count_nonzero(A[i])) for i in range(N)]
    assert list(net.controller_state_sizes) == [ref.ch3_state_size(k) for k in m]
    X0 = ref.initial_states(prob)
    for i, c0 in enumerate(net.initial_controller_state(X0)):
        assert_close(c0, ref.ch3_initial_state(X0[:, i], m[i]), f"c_{i}(0)")
    rng = np.random.default_rng(31)
    for trial in range(6):
        t = rng.uniform(0.2, 30.0)
        X = rng.uniform(-1.2, 1.2, (2, N))
        C = [ch3_random_state(rng, m[i]) for i in range(N)]
        v, c_dot = net.evaluate(t, X, C)
        v_ref, c_dot_ref, _ = ref.ch3_network(t, X, C, A, p)
        assert_close(v, v_ref, f"trial {trial}: v")
        assert len(c_dot) == N
        for i in range(N):
            assert_close(c_dot[i], c_dot_ref[i], f"trial {trial}: dc_{i}/dt")


def test_ch3_step_is_forward_euler_and_the_trigger():
    """net.step at t0, t1, t2: c advanced by forward Euler with the previous call's dc/dt, v
    evaluated there, and w_i = v_i only where f_i >= 0 (3.29) (the first call fires); the
    held w, net.events, net.controller_state and net.last against the reference."""
    net = concord.online.AdaptiveBacksteppingNetwork(CH3, set=CH3_SETS)
    prob = ref.load_problem(CH3, CH3_SETS)
    p = ref.Ch3Params(prob)
    A, _ = ref.graph(prob)
    N = A.shape[0]
    m = [int(np.count_nonzero(A[i])) for i in range(N)]
    rng = np.random.default_rng(5)
    X = rng.uniform(-1, 1, (2, N))
    C = [ch3_random_state(rng, m[i]) for i in range(N)]
    net.reset()
    net.controller_state = C
    t = 0.4
    v, c_dot, diags = ref.ch3_network(t, X, C, A, p)
    w_ref = v.copy()  # t_0: every agent's first event
    events = np.ones(N, dtype=int)
    assert_close(net.step(t, X), w_ref, "w at the first step")
    np.testing.assert_array_equal(np.asarray(net.events), events)
    last = net.last
    for key in ("v", "alpha_n", "alpha_bar", "eta"):
        assert_close(last[key], [d[key] for d in diags], f"last[{key!r}]")
    assert_close(last["e"], np.column_stack([d["e"] for d in diags]), "last['e']")
    fired_any = held_any = False
    # A small step (nothing should fire) and a large change of state (most agents fire).
    for dt, dX in ((1e-3, 1e-4 * rng.normal(size=(2, N))), (0.6, rng.uniform(-2.5, 2.5, (2, N)))):
        t += dt
        X = X + dX
        C = [C[i] + dt * c_dot[i] for i in range(N)]
        v, c_dot, _ = ref.ch3_network(t, X, C, A, p)
        fired = np.zeros(N, dtype=bool)
        for i in range(N):
            f = ref.ch3_trigger_function(t, v[i], w_ref[i], p)
            assert abs(f) > 1e-9, "a trigger decision on the edge: choose another state"
            if f >= 0:
                w_ref[i] = v[i]
                events[i] += 1
                fired[i] = True
        fired_any, held_any = fired_any or fired.any(), held_any or not fired.all()
        w = net.step(t, X)
        np.testing.assert_array_equal(np.asarray(net.fired), fired)
        for i, c in enumerate(net.controller_state):
            assert_close(c, C[i], f"t = {t}: c_{i}")
        assert_close(w, w_ref, f"t = {t}: w")
        assert_close(net.last["v"], v, f"t = {t}: last['v']")
        np.testing.assert_array_equal(np.asarray(net.events), events)
    assert fired_any and held_any  # both branches of (3.29) were exercised


# ---- Chapter 4 --------------------------------------------------------------------------


def ch4_setup(sets=None):
    net = concord.online.RbfnnFaultTolerantNetwork(CH4, set=sets)
    prob = ref.load_problem(CH4, sets)
    p = ref.Ch4Params(prob)
    A, b = ref.graph(prob)
    return net, prob, p, A, b


def ch4_random(rng, N, p):
    X = np.vstack([rng.uniform(-0.85 * p.ka, 0.85 * p.kb, N), rng.uniform(-2, 2, N)])
    E = np.vstack([rng.uniform(0, 2, N), rng.uniform(0.2, 2, N)])  # theta-hat >= 0 (estimates |W|^2)
    return X, E


@pytest.mark.parametrize("sets", [None, CH4_SETS, {**CH4_SETS, "controller.last_step_coupling": "as_printed"}],
                         ids=["as_shipped", "distinct_gains", "as_printed_coupling"])
def test_ch4_evaluate_matches_the_reference(sets):
    """net.evaluate: omega (4.31) and the estimates' rates (4.13), (4.33) against
    adaptive_reference.ch4_law with the messages of the same instant; net.messages against
    [x_1, chi, psi, x_2] of (4.4), (4.7); graph, pinning and the initial estimates."""
    net, prob, p, A, b = ch4_setup(sets)
    N = A.shape[0]
    assert net.num_agents == N and net.order == 2
    np.testing.assert_array_equal(np.asarray(net.adjacency), A)
    np.testing.assert_array_equal(np.asarray(net.pinning), b)
    assert_close(net.initial_estimates(), np.vstack([np.full(N, p.theta_hat0), np.full(N, p.vartheta_hat0)]),
                 "initial estimates")
    rng = np.random.default_rng(41)
    for trial in range(6):
        t = rng.uniform(0.5, 30.0)
        X, E = ch4_random(rng, N, p)
        y_r = float(ref.leader(prob, t)[0])
        omega, d = net.evaluate(t, X, y_r, E)
        omega_ref, d_ref, diags = ref.ch4_network(X, y_r, E, A, b, p)
        assert all(dg["status"] == "solved" for dg in diags)
        assert_close(omega, omega_ref, f"trial {trial}: omega")
        assert_close(d, d_ref, f"trial {trial}: d estimates/dt")
        assert_close(net.messages(X), np.column_stack([ref.ch4_message(X[:, j], p) for j in range(N)]),
                     f"trial {trial}: messages")


def test_ch4_step_is_forward_euler():
    """Two net.step calls = evaluate at t0 with E0, then at t1 with E0 + (t1 - t0)·dE0/dt
    (both against the reference); net.estimates, net.last's status, z, alpha and v."""
    net, prob, p, A, b = ch4_setup(CH4_SETS)
    N = A.shape[0]
    rng = np.random.default_rng(43)
    X0, E0 = ch4_random(rng, N, p)
    X1, _ = ch4_random(rng, N, p)
    t0, t1 = 1.3, 1.35
    y0, y1 = float(ref.leader(prob, t0)[0]), float(ref.leader(prob, t1)[0])
    net.reset()
    net.estimates = E0
    om0_ref, d0_ref, _ = ref.ch4_network(X0, y0, E0, A, b, p)
    assert_close(net.step(t0, X0, y0), om0_ref, "omega at t0")
    assert_close(net.estimates, E0, "estimates at t0")
    E1 = E0 + (t1 - t0) * d0_ref
    om1_ref, _, diags = ref.ch4_network(X1, y1, E1, A, b, p)
    om_net_eval, _ = net.evaluate(t1, X1, y1, E1)
    omega1 = net.step(t1, X1, y1)
    assert_close(net.estimates, E1, "estimates at t1")
    assert_close(omega1, om1_ref, "omega at t1")
    assert_close(omega1, om_net_eval, "step = evaluate at t1")
    last = net.last
    assert list(last["status"]) == ["solved"] * N
    assert_close(np.reshape(last["z"], (2, N)), np.column_stack([dg["z"] for dg in diags]), "last['z']")
    assert_close(np.ravel(last["alpha"]), [dg["alpha"] for dg in diags], "last['alpha']")
    assert_close(np.ravel(last["v"]), [dg["v"] for dg in diags], "last['v']")


def test_ch4_agent_outside_its_constraint_fails_safely():
    """Agent 0's output above k_b: its omega and rates are 0 (numerical_failure); agents 1 and
    2 hear agent 0, whose chi_0 is not defined, and fail too (invalid_input, the word
    Chapter 5's header gives a non-finite neighbour chi); agent 3 (hears 1 and 2) still
    matches the reference."""
    net, prob, p, A, b = ch4_setup()
    N = A.shape[0]
    rng = np.random.default_rng(47)
    X, E = ch4_random(rng, N, p)
    X[0, 0] = p.kb + 0.05
    t = 2.0
    y_r = float(ref.leader(prob, t)[0])
    omega_ref, d_ref, diags = ref.ch4_network(X, y_r, E, A, b, p)
    words = [dg["status"] for dg in diags]
    assert words == ["numerical_failure", "invalid_input", "invalid_input", "solved"]
    omega, d = net.evaluate(t, X, y_r, E)
    assert_close(omega, omega_ref, "omega")
    assert_close(d, d_ref, "rates")
    net.reset()
    net.estimates = E
    omega = net.step(t, X, y_r)
    assert_close(omega, omega_ref, "omega (step)")
    assert list(net.last["status"]) == words


def test_ch4_closed_loop_keeps_the_output_constraint():
    """One second of the reactors (4.44) (f_1 = 0.6 sin x_1, f_2 = x_1 + 0.1 x_2, reactor 3's
    loss of effectiveness 0.3 sin t + 0.3 from t = 0) integrated here (RK45, x and the
    estimates) with omega and the rates from net.evaluate: every output stays strictly inside
    -k_a < x_1 < k_b (4.2), and the outputs move toward y_r."""
    net, prob, p, A, b = ch4_setup()
    prob = ref.load_problem(CH4, {"agents[2].fault.start_s": 0.0})  # the plant only; the law has no fault input
    N = A.shape[0]
    X0 = ref.initial_states(prob)
    E0 = np.asarray(net.initial_estimates(), dtype=float)

    def rhs(t, y):
        X = y[:2 * N].reshape(N, 2).T
        E = y[2 * N:].reshape(2, N)
        omega, d = net.evaluate(t, X, float(ref.leader(prob, t)[0]), E)
        dX = np.column_stack([ref.ch4_reactor_rhs(t, X[:, i], ref.ch4_actuator(t, omega[i], prob, i), prob, i)
                              for i in range(N)])
        return np.concatenate([dX.T.ravel(), np.asarray(d, dtype=float).ravel()])

    sol = solve_ivp(rhs, (0.0, 1.0), np.concatenate([X0.T.ravel(), E0.ravel()]), rtol=1e-6, atol=1e-8,
                    dense_output=True)
    assert sol.status == 0, sol.message
    ts = np.linspace(0.0, 1.0, 401)
    Y = sol.sol(ts)
    assert np.all(np.isfinite(Y))
    x1 = Y[0:2 * N:2]
    margin = np.minimum(x1 + p.ka, p.kb - x1)
    assert margin.min() > 0.0
    err0 = np.abs(X0[0] - ref.leader(prob, 0.0)[0]).max()
    err1 = np.abs(x1[:, -1] - ref.leader(prob, 1.0)[0]).max()
    assert err1 < 0.5 * err0


# ---- Chapter 5 --------------------------------------------------------------------------

CH5_CASES = [(CH5_1, None), (CH5_2, None), (CH5_1, CH5_SETS),
             (CH5_2, {**CH5_SETS, "controller.nussbaum": "zeta2_cos"})]
CH5_IDS = ["case1", "case2", "case1_distinct_gains", "case2_distinct_gains_cos"]


def ch5_setup(path, sets=None):
    net = concord.online.NussbaumMimoNetwork(path, set=sets)
    prob = ref.load_problem(path, sets)
    p = ref.Ch5Params(prob)
    A, b = ref.graph(prob)
    return net, prob, p, A, b


def ch5_random(rng, t, N, p):
    """Outputs at least 10 % of the interval inside the bounds at t; adaptive states with
    zeta >= zeta(0) (zeta-dot >= 0) and theta-hat >= 0."""
    ka, kb, _, _ = p.bounds(t)
    margin = 0.1 * (ka + kb)
    X1 = rng.uniform((-ka + margin)[:, None], (kb - margin)[:, None], (p.n, N))
    X2 = rng.normal(scale=0.5, size=(p.n, N))
    S = np.vstack([p.zeta0 + rng.uniform(0, 2.5, (2, N)), rng.uniform(0, 1, (2, N)),
                   rng.normal(size=(2 * p.n, N))])
    return np.vstack([X1, X2]), S


@pytest.mark.parametrize("path,sets", CH5_CASES, ids=CH5_IDS)
def test_ch5_evaluate_matches_the_reference(path, sets):
    """net.evaluate: u (5.24) / (5.28) and d/dt of [zeta_1, zeta_2, theta_1, theta_2, xi_1, xi_2]
    ((5.13), (5.24), (5.19)) against adaptive_reference.ch5_law; sizes, graph, pinning and the
    initial adaptive state."""
    net, prob, p, A, b = ch5_setup(path, sets)
    N = A.shape[0]
    assert (net.num_agents, net.order, net.outputs, net.inputs) == (N, 2, p.n, p.inputs)
    assert net.adaptive_state_size == p.state_size
    np.testing.assert_array_equal(np.asarray(net.adjacency), A)
    np.testing.assert_array_equal(np.asarray(net.pinning), b)
    assert_close(net.initial_adaptive_state(), np.column_stack([ref.ch5_initial_state(p)] * N), "a(0)")
    rng = np.random.default_rng(53)
    for trial in range(6):
        t = rng.uniform(0.5, 25.0)
        X, S = ch5_random(rng, t, N, p)
        y_r = ref.leader(prob, t)
        u, a_dot = net.evaluate(t, X, y_r, S)
        u_ref, a_dot_ref, diags = ref.ch5_network(t, X, y_r, S, A, b, p)
        assert all(dg["status"] == "solved" for dg in diags)
        assert_close(u, u_ref, f"trial {trial}: u")
        assert_close(a_dot, a_dot_ref, f"trial {trial}: d adaptive/dt")


@pytest.mark.parametrize("path", [CH5_1, CH5_2], ids=["case1", "case2"])
def test_ch5_step_is_forward_euler(path):
    """Two net.step calls = evaluate at t0 with S0, then at t1 with S0 + (t1 - t0)·dS0/dt
    (against the reference); net.adaptive_state and the status words."""
    net, prob, p, A, b = ch5_setup(path)
    N = A.shape[0]
    rng = np.random.default_rng(59)
    t0, t1 = 2.0, 2.002
    X0, S0 = ch5_random(rng, t0, N, p)
    X1, _ = ch5_random(rng, t1, N, p)
    y0, y1 = ref.leader(prob, t0), ref.leader(prob, t1)
    net.reset()
    net.adaptive_state = S0
    u0_ref, d0_ref, _ = ref.ch5_network(t0, X0, y0, S0, A, b, p)
    assert_close(net.step(t0, X0, y0), u0_ref, "u at t0")
    S1 = S0 + (t1 - t0) * d0_ref
    u1_ref, _, _ = ref.ch5_network(t1, X1, y1, S1, A, b, p)
    u1 = net.step(t1, X1, y1)
    assert_close(net.adaptive_state, S1, "adaptive state at t1")
    assert_close(u1, u1_ref, "u at t1")
    assert list(net.last["status"]) == ["solved"] * N


def test_ch5_agent_outside_its_constraint_fails_safely():
    """Case 1, agent 0's second output below -k_a(t): its u and rates are 0
    (numerical_failure); agent 1 hears agent 0 (chi_0 undefined) and fails (invalid_input);
    agents 2 and 3 still match the reference; evaluate and step agree."""
    net, prob, p, A, b = ch5_setup(CH5_1)
    N = A.shape[0]
    rng = np.random.default_rng(61)
    t = 3.0
    X, S = ch5_random(rng, t, N, p)
    X[1, 0] = -p.bounds(t)[0][1] - 0.02
    y_r = ref.leader(prob, t)
    u_ref, a_dot_ref, diags = ref.ch5_network(t, X, y_r, S, A, b, p)
    words = [dg["status"] for dg in diags]
    assert words == ["numerical_failure", "invalid_input", "solved", "solved"]
    u, a_dot = net.evaluate(t, X, y_r, S)
    assert_close(u, u_ref, "u")
    assert_close(a_dot, a_dot_ref, "rates")
    net.reset()
    net.adaptive_state = S
    assert_close(net.step(t, X, y_r), u_ref, "u (step)")
    assert list(net.last["status"]) == words


# ---- bad arguments -------------------------------------------------------------------------


def test_bad_arguments_raise_value_errors():
    """Wrong shapes name the argument; a NaN state is refused; a scenario of another
    chapter is refused naming controller.kind."""
    net3 = concord.online.AdaptiveBacksteppingNetwork(CH3)
    X3 = ref.initial_states(ref.load_problem(CH3))
    C3 = net3.initial_controller_state(X3)
    with pytest.raises(ValueError, match=r"\bx\b"):
        net3.evaluate(1.0, np.zeros((3, 4)), C3)
    with pytest.raises(ValueError, match=r"\bc\b"):
        net3.evaluate(1.0, X3, C3[:3])
    with pytest.raises(ValueError, match=r"\bc\b"):
        net3.evaluate(1.0, X3, [np.zeros(len(c) + 1) for c in C3])
    bad = X3.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"\bx\b.*finite"):
        net3.evaluate(1.0, bad, C3)
    with pytest.raises(ValueError, match=r"\bx\b.*finite"):
        net3.step(1.0, bad)

    net4 = concord.online.RbfnnFaultTolerantNetwork(CH4)
    X4 = ref.initial_states(ref.load_problem(CH4))
    E4 = net4.initial_estimates()
    with pytest.raises(ValueError, match=r"\bx\b"):
        net4.evaluate(1.0, np.zeros((2, 3)), 0.1, E4)
    with pytest.raises(ValueError, match="estimates"):
        net4.evaluate(1.0, X4, 0.1, np.zeros((3, 4)))
    bad = X4.copy()
    bad[0, 1] = np.nan
    with pytest.raises(ValueError, match=r"\bx\b.*finite"):
        net4.evaluate(1.0, bad, 0.1, E4)
    with pytest.raises(ValueError, match=r"\bx\b.*finite"):
        net4.step(1.0, bad, 0.1)

    net5 = concord.online.NussbaumMimoNetwork(CH5_1)
    X5 = ref.initial_states(ref.load_problem(CH5_1))
    S5 = net5.initial_adaptive_state()
    y5 = np.array([0.3, 0.2])
    with pytest.raises(ValueError, match=r"\bx\b"):
        net5.evaluate(1.0, X5[:2], y5, S5)
    with pytest.raises(ValueError, match="y_r"):
        net5.evaluate(1.0, X5, np.zeros(3), S5)
    with pytest.raises(ValueError, match="adaptive"):
        net5.evaluate(1.0, X5, y5, np.zeros((5, 4)))
    bad = X5.copy()
    bad[3, 0] = np.nan
    with pytest.raises(ValueError, match=r"\bx\b.*finite"):
        net5.evaluate(1.0, bad, y5, S5)

    with pytest.raises(ValueError, match=r"controller\.kind"):
        concord.online.NussbaumMimoNetwork(CH4)
    with pytest.raises(ValueError, match=r"controller\.kind"):
        concord.online.RbfnnFaultTolerantNetwork(CH5_1)
    with pytest.raises(ValueError, match=r"controller\.kind"):
        concord.online.AdaptiveBacksteppingNetwork(CH4)
