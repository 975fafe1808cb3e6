"""Independent numpy references for the adaptive consensus laws of the thesis' Chapters 3-5.

Written from the equations of Y. Sun, *Consensus Control of Multi-Agent Systems Under
Constraints* (PhD thesis, Adelaide, 2022) and from the conventions the Concord headers
document (online/include/concord/online/*.h, docs/thesis_notes.md); nothing here imports
concord, and every parameter is read from the scenario file with PyYAML. One agent at a
time, plain numpy. Used by python/tests/test_online_adaptive.py.

* Chapter 3, the manipulator of Section 3.5 (order n = 2, phi_1 = 0, phi_2 = sin x_1, one
  parameter): the auxiliary system (3.6), the errors (3.7), alpha_1 (3.9), alpha_2 (3.37)
  with the derivatives worked out by hand below, v (3.38) and the adaptation (3.39).
* Chapter 4, order n = 2: the transformation (4.4), (4.7), the errors (4.6), alpha_1 (4.14),
  v (4.26), omega (4.31), theta-hat (4.13), vartheta-hat (4.33); Gaussian RBF layer 4.2.2.
* Chapter 5, order p = 2 with n outputs: the time-varying transformation (5.3)-(5.5), the
  errors (5.6), (5.13), the sliding-mode filter (5.19) and the last step (5.24) (square) or
  (5.28) (non-square, with the known factor g_p1).
"""

import copy
import math
import re

import numpy as np
import yaml

# --------------------------------------------------------------------------------------------
# Scenario files


def load_problem(path, overrides=None):
    """The YAML file as a dict, with `overrides` {field path: value} applied (paths such as
    "controller.k", "controller.rbf.width" or "agents[2].gain_sign", as concord's `set`)."""
    with open(path) as f:
        tree = yaml.safe_load(f)
    tree = copy.deepcopy(tree)
    for key, value in (overrides or {}).items():
        set_path(tree, key, value)
    return tree


def set_path(tree, path, value):
    tokens = []
    for part in path.split("."):
        m = re.fullmatch(r"([^\[\]]+)((?:\[\d+\])*)", part)
        if not m:
            raise ValueError(f"bad field path {path!r}")
        tokens.append(m.group(1))
        tokens.extend(int(k) for k in re.findall(r"\[(\d+)\]", m.group(2)))
    node = tree
    for tok in tokens[:-1]:
        node = node[tok]
    node[tokens[-1]] = value.tolist() if hasattr(value, "tolist") else value


def graph(problem):
    """(A, b): A[i, j] = a_ij > 0 when agent i receives from agent j. An edge [from, to]
    or [from, to, weight] (default weight 1) gives A[to, from]; an undirected edge goes both
    ways (docs/problem_format.md). `generator: complete` gives every a_ij = 1 (i != j).
    b: the leader pinning gains (zeros when absent)."""
    g = problem["graph"]
    N = len(problem["agents"])
    A = np.zeros((N, N))
    directed = bool(g["directed"])
    if "edges" in g:
        edges = g["edges"]
    elif g.get("generator") == "complete":
        edges = [[i, j] for i in range(N) for j in range(N) if i != j and (directed or i < j)]
    else:
        raise NotImplementedError(f"graph generator {g.get('generator')!r}")
    for e in edges:
        frm, to = int(e[0]), int(e[1])
        w = float(e[2]) if len(e) == 3 else 1.0
        A[to, frm] = w
        if not directed:
            A[frm, to] = w
    b = np.array(g["b"], dtype=float) if "b" in g else np.zeros(N)
    return A, b


def sinusoid(spec, t):
    """(value, d/dt) of offset + amplitude·sin(frequency·t + phase), entry by entry."""
    off = np.asarray(spec["offset"], dtype=float)
    amp = np.asarray(spec["amplitude"], dtype=float)
    w = np.asarray(spec["frequency_rad_s"], dtype=float)
    ph = np.asarray(spec.get("phase_rad", np.zeros_like(off)), dtype=float)
    arg = w * t + ph
    return off + amp * np.sin(arg), amp * w * np.cos(arg)


def leader(problem, t):
    """y_r(t) of a `sinusoid` leader (array)."""
    return sinusoid(problem["leader"], t)[0]


def initial_states(problem):
    """x(0), one column per agent."""
    return np.array([a["x0"] for a in problem["agents"]], dtype=float).T


# --------------------------------------------------------------------------------------------
# Chapter 3: event-triggered adaptive backstepping, the manipulator (order 2)


class Ch3Params:
    """Gains of (3.9), (3.37)-(3.39) and the trigger (3.29) from the `controller` section."""

    def __init__(self, problem):
        c = problem["controller"]
        self.k1, self.k2 = (float(v) for v in c["k"])
        self.b_sign = 1.0  # b_i = 1/M_i > 0 for the manipulator (3.49)
        self.Gamma = float(c["Gamma"])
        self.Gamma_neighbour = float(c.get("Gamma_neighbour", c["Gamma"]))
        self.gamma = float(c["gamma"])
        self.rho = float(c["rho"])
        self.zeta = float(c["zeta"])
        self.eta0 = float(c["eta0"])
        self.eta_decay = float(c["eta_decay"])
        self.delta = float(c["epsilon"])  # delta_i of (3.29) = sigma_i of (3.38) = epsilon_i
        self.mu = float(c["mu"])
        self.alpha = float(c["alpha"])
        self.include_dalpha_dz = bool(c.get("include_dalpha_dz", True))


def ch3_neighbours(A, i, X):
    """[(a_ij, x_j)] over the in-neighbours j of agent i, in increasing j."""
    return [(A[i, j], X[:, j]) for j in range(A.shape[0]) if A[i, j] > 0]


def ch3_state_size(neighbour_count):
    """[z, theta-hat, theta-hat_ij per in-neighbour, psi-hat, D-hat, p-hat]: p_i = p_j = 1."""
    return 1 + 1 + neighbour_count + 3


def ch3_initial_state(x_i, neighbour_count):
    """z_i(0) = y_i(0), every estimate 0 (the documented defaults)."""
    c = np.zeros(ch3_state_size(neighbour_count))
    c[0] = x_i[0]
    return c


def ch3_zdot(x_i, neighbours):
    """(3.6): zdot_i = -sum_j a_ij (y_i - y_j)."""
    return -sum(a * (x_i[0] - xj[0]) for a, xj in neighbours)


def ch3_alpha1(x_i, z, theta, neighbours, p):
    """(3.9) with phi_1 = 0: alpha_1 = -k1 (x_i1 - z) + zdot_i (no theta-hat term)."""
    del theta  # phi_1 = 0: alpha_1 does not depend on theta-hat
    return -p.k1 * (x_i[0] - z) + ch3_zdot(x_i, neighbours)


def ch3_virtual_controls(x_i, neighbours, c, p):
    """e_1, e_2, alpha_1, alpha_2 for order 2 with phi_1 = 0, phi_2 = sin x_1.

    By hand, with d_i = sum_j a_ij:
      alpha_1 = -k1 (x_i1 - z_i) - sum_j a_ij (x_i1 - x_j1)
      d alpha_1/d x_i1 = -(k1 + d_i), d/d x_i2 = 0, d/d z_i = k1, d/d theta-hat_i = 0,
      d/d x_j1 = a_ij, d/d x_j2 = 0, d/d theta-hat_ij = 0.
    The tuning vectors of step 2: w_i2 = phi_2 - (d alpha_1/d x_i1) phi_1 = sin x_i1,
    w_ij2 = -(d alpha_1/d x_j1) phi_j1 = 0; tau_i1 = phi_1 e_1 = 0, tau_i2 = e_2 sin x_i1,
    tau_ij1 = 0. In (3.37) with n = 2 the terms with d alpha_1/d theta-hat vanish, the
    sum over m = 2 .. n-1 is empty, and the neighbour bracket keeps only
    (d alpha_1/d x_j1) x_j2 = a_ij x_j2 (the chain rule, no extra a_ij). So
      alpha_2 = -e_1 - k2 e_2 - (k1 + d_i) x_i2 - theta-hat_i sin x_i1 + sum_j a_ij x_j2
                + k1 zdot_i                        (the last term: include_dalpha_dz)."""
    z, theta = c[0], c[1]
    d = sum(a for a, _ in neighbours)
    zdot = ch3_zdot(x_i, neighbours)
    e1 = x_i[0] - z
    alpha1 = ch3_alpha1(x_i, z, theta, neighbours, p)
    e2 = x_i[1] - alpha1
    alpha2 = (-e1 - p.k2 * e2 - (p.k1 + d) * x_i[1] - theta * math.sin(x_i[0])
              + sum(a * xj[1] for a, xj in neighbours))
    if p.include_dalpha_dz:
        alpha2 += p.k1 * zdot
    return {"e1": e1, "e2": e2, "alpha1": alpha1, "alpha2": alpha2, "zdot": zdot}


def ch3_eta(t, p):
    return p.eta0 * math.exp(-p.eta_decay * t)


def ch3_law(t, x_i, neighbours, c, p):
    """(v_i of (3.38), dc/dt, diagnostics) for agent i at time t.

    c = [z_i, theta-hat_i, theta-hat_ij (one per in-neighbour, increasing j), psi-hat_i,
    D-hat_i, p-hat_i]; dc/dt = [zdot (3.6), Gamma tau_i2, Gamma_ij tau_ij1 = 0 (each),
    gamma e_2 alpha-bar, rho e_2 tanh(e_2/eta), zeta |e_2|] (3.39)."""
    x_i = np.asarray(x_i, dtype=float)
    c = np.asarray(c, dtype=float)
    m = len(neighbours)
    if c.shape != (ch3_state_size(m),):
        raise ValueError("controller state size")
    vc = ch3_virtual_controls(x_i, neighbours, c, p)
    psi, D, ph = c[2 + m], c[3 + m], c[4 + m]
    eta = ch3_eta(t, p)
    e2 = vc["e2"]
    abar = D * math.tanh(e2 / eta) - vc["alpha2"]
    v = -p.b_sign * (1.0 + p.delta) * (abar * psi * math.tanh(e2 * abar * psi / eta)
                                       + ph * math.tanh(e2 * ph / eta))
    cdot = np.zeros_like(c)
    cdot[0] = vc["zdot"]
    cdot[1] = p.Gamma * e2 * math.sin(x_i[0])  # Gamma tau_i2
    cdot[2:2 + m] = 0.0  # Gamma_ij tau_ij1, tau_ij1 = 0 since phi_j1 = 0
    cdot[2 + m] = p.gamma * e2 * abar
    cdot[3 + m] = p.rho * e2 * math.tanh(e2 / eta)
    cdot[4 + m] = p.zeta * abs(e2)
    diag = {"v": v, "alpha_n": vc["alpha2"], "alpha_bar": abar, "eta": eta, "e": np.array([vc["e1"], e2])}
    return v, cdot, diag


def ch3_trigger_function(t, v, w, p):
    """f_i = |v - w| - delta |w| - mu e^{-alpha t} of (3.29); an event is due when >= 0."""
    return abs(v - w) - p.delta * abs(w) - p.mu * math.exp(-p.alpha * t)


def ch3_network(t, X, C, A, p):
    """Every agent: (v (N,), [dc_i/dt], [diagnostics])."""
    out = [ch3_law(t, X[:, i], ch3_neighbours(A, i, X), C[i], p) for i in range(X.shape[1])]
    return np.array([o[0] for o in out]), [o[1] for o in out], [o[2] for o in out]


# --------------------------------------------------------------------------------------------
# Constraint transformations (4.4)/(4.7) and (5.3)-(5.5), RBF layer, Nussbaum functions


def constraint_transform(x, ka, kb, ka_bar, kb_bar, ka_dot=0.0, kb_dot=0.0):
    """(chi, psi, omega) of (5.3)-(5.5) (omega = 0 for constant bounds: (4.4), (4.7)), or
    NaNs when x is not strictly inside (-ka, kb)."""
    if not (-ka < x < kb):
        return math.nan, math.nan, math.nan
    a, b = ka + x, kb - x
    chi = (ka * x + ka_bar) / (2 * a) + (kb * x - kb_bar) / (2 * b)
    psi = (ka * ka - ka_bar) / (2 * a * a) + (kb * kb - kb_bar) / (2 * b * b)
    omega = (x * x - ka_bar) * ka_dot / (2 * a * a) - (x * x - kb_bar) * kb_dot / (2 * b * b)
    return chi, psi, omega


def rbf_centres(input_size, nodes, lower, upper, layout="diagonal"):
    """Centres c_k = s_k (1, ..., 1), s_k evenly spaced in [lower, upper] (one per column)."""
    if layout != "diagonal":
        raise NotImplementedError(layout)
    s = np.array([0.5 * (lower + upper)]) if nodes == 1 else np.linspace(lower, upper, nodes)
    return np.tile(s, (input_size, 1))


def rbf_basis(Z, centres, width):
    """phi(Z): phi_k = exp(-||Z - c_k||^2 / w^2) (Sections 4.2.2, 5.2)."""
    Z = np.asarray(Z, dtype=float).reshape(-1, 1)
    return np.exp(-np.sum((Z - centres) ** 2, axis=0) / width**2)


def rbf_squared_norm(Z, centres, width):
    phi = rbf_basis(Z, centres, width)
    return float(phi @ phi)


def nussbaum(zeta, kind="zeta2_sin"):
    """N(zeta) of Definition 5.1's examples."""
    if kind == "zeta2_sin":
        return zeta * zeta * math.sin(zeta)
    if kind == "zeta2_cos":
        return zeta * zeta * math.cos(zeta)
    if kind == "exp_zeta2_cos":
        return math.exp(zeta * zeta) * math.cos(math.pi * zeta / 2)
    raise ValueError(kind)


# --------------------------------------------------------------------------------------------
# Chapter 4: RBFNN fault-tolerant consensus, order 2


class Ch4Params:
    def __init__(self, problem):
        c = problem["controller"]
        self.ka, self.kb = float(c["k_a"]), float(c["k_b"])
        self.ka_bar, self.kb_bar = float(c["k_a_bar"]), float(c["k_b_bar"])
        self.c1, self.c2 = (float(v) for v in c["c"])
        self.mu, self.tau = float(c["mu"]), float(c["tau"])
        self.kappa, self.delta, self.epsilon = float(c["kappa"]), float(c["delta"]), float(c["epsilon"])
        r = c["rbf"]
        self.width = float(r["width"])
        layout = r.get("layout", "diagonal")
        self.centres = rbf_centres(3, int(r["nodes"]), float(r["lower"]), float(r["upper"]), layout)
        self.theta_hat0 = float(c.get("theta_hat0", 0.0))
        self.vartheta_hat0 = float(c.get("vartheta_hat0", 1.0))
        self.coupling = c.get("last_step_coupling", "lyapunov")
        # sgn(g_i): the reactor's input gain is g/v2 (4.44); the scenario requires it > 0.
        m = problem["model"]
        self.gain_sign = [math.copysign(1.0, float(a.get("g", m["g"])) / float(a.get("v2", m["v2"])))
                          for a in problem["agents"]]

    def transform(self, x):
        return constraint_transform(x, self.ka, self.kb, self.ka_bar, self.kb_bar)


def ch4_message(x, p):
    """[x_1, chi(x_1), psi(x_1), x_2]: what an agent transmits (NaN chi, psi outside)."""
    chi, psi, _ = p.transform(x[0])
    return np.array([x[0], chi, psi, x[1]])


def ch4_basis(Z, p):
    """phi(Z) of every step's network (41 diagonal centres in R^3 for the thesis)."""
    return rbf_basis(Z, p.centres, p.width)


def ch4_law(x_i, messages, b, y_r, theta_hat, vartheta_hat, p, gain_sign=1.0):
    """(omega (4.31), theta-hat-dot (4.13), vartheta-hat-dot (4.33), diagnostics) for one agent.

    messages: [(a_ij, [x_j1, chi_j, psi_j, x_j2])] over its in-neighbours; b = b_i. With
    d = sum a_ij, h = d + b, gamma_r = chi(y_r):
      z_1 = sum a_ij (chi - chi_j) + b (chi - gamma_r)                       (4.6)
      Z_1 = [x_1, xbar_j1, y_r], xbar_j1 = sum a_ij x_j1 / d (y_r when d = 0; y_r replaced by
            xbar_j1 when b = 0: the documented reading of "x_{j,1}")
      alpha_1 = (-theta z_1 |phi_1|^2/(2 mu^2) - c_1 z_1 - z_1/2 + sum a_ij psi_j x_j2)/(h psi)
      z_2 = x_2 - alpha_1, Z_2 = [x_1, x_2, alpha_1]
      v = c_2 z_2 + C_2 + z_2/2 + theta z_2 |phi_2|^2/(2 mu^2), C_2 = h psi z_1 (default,
          cancels the cross term of (4.15)) or z_1 (as printed)
      omega = -sgn(g) z_2 vartheta^2 v^2 / sqrt(z_2^2 vartheta^2 v^2 + eps^2)
    A failed step returns omega = 0 and zero derivatives with a status word:
    numerical_failure for the own output outside (-k_a, k_b) or a non-finite result,
    invalid_input for the leader's output outside, nobody heard, or a neighbour's message
    that is not finite (its output outside)."""
    chi, psi, _ = p.transform(x_i[0])

    def failed(word):
        return 0.0, 0.0, 0.0, {"status": word}

    if not math.isfinite(chi):
        return failed("numerical_failure")
    gamma_r = 0.0
    if b > 0:
        gamma_r = p.transform(y_r)[0]
        if not math.isfinite(gamma_r):
            return failed("invalid_input")
    d = sum(a for a, _ in messages)
    h = d + b
    if not h > 0:
        return failed("invalid_input")
    if not all(np.all(np.isfinite(m)) for _, m in messages):
        return failed("invalid_input")  # a neighbour's chi_j, psi_j undefined (its output outside)
    z1 = sum(a * (chi - m[1]) for a, m in messages) + b * (chi - gamma_r)
    coupling = sum(a * m[2] * m[3] for a, m in messages)
    xbar = sum(a * m[0] for a, m in messages) / d if d > 0 else y_r
    Z1 = np.array([x_i[0], xbar, y_r if b > 0 else xbar])
    phi1 = rbf_squared_norm(Z1, p.centres, p.width)
    mu2 = p.mu * p.mu
    alpha1 = (-theta_hat * z1 * phi1 / (2 * mu2) - p.c1 * z1 - 0.5 * z1 + coupling) / (h * psi)
    z2 = x_i[1] - alpha1
    Z2 = np.array([x_i[0], x_i[1], alpha1])
    phi2 = rbf_squared_norm(Z2, p.centres, p.width)
    C2 = h * psi * z1 if p.coupling == "lyapunov" else z1
    v = p.c2 * z2 + C2 + 0.5 * z2 + theta_hat * z2 * phi2 / (2 * mu2)
    q = (z2 * vartheta_hat * v) ** 2
    omega = -gain_sign * z2 * vartheta_hat**2 * v**2 / math.sqrt(q + p.epsilon**2)
    theta_dot = (z1 * z1 * phi1 + z2 * z2 * phi2) / (2 * p.mu) - p.kappa * theta_hat
    vartheta_dot = p.tau * z2 * v - p.delta * vartheta_hat
    if not all(math.isfinite(s) for s in (omega, theta_dot, vartheta_dot)):
        return failed("numerical_failure")
    diag = {"status": "solved", "z": np.array([z1, z2]), "alpha": alpha1, "v": v, "chi": chi, "psi": psi,
            "gamma_r": gamma_r, "phi2": np.array([phi1, phi2])}
    return omega, theta_dot, vartheta_dot, diag


def ch4_network(X, y_r, E, A, b, p):
    """Every agent from the messages of the same instant: (omega (N,), d (2×N), [diag])."""
    N = X.shape[1]
    M = np.column_stack([ch4_message(X[:, j], p) for j in range(N)])
    omega, D, diags = np.zeros(N), np.zeros((2, N)), []
    for i in range(N):
        msgs = [(A[i, j], M[:, j]) for j in range(N) if A[i, j] > 0]
        w, td, vd, dg = ch4_law(X[:, i], msgs, b[i], y_r, E[0, i], E[1, i], p, p.gain_sign[i])
        omega[i], D[0, i], D[1, i] = w, td, vd
        diags.append(dg)
    return omega, D, diags


def ch4_reactor_rhs(t, x, u_f, problem, agent):
    """The reactor (4.44) with f_1 = 0.6 sin x_1 and f_2 = x_1 + 0.1 x_2 (Section 4.4)."""
    m = dict(problem["model"])
    m.update({k: v for k, v in problem["agents"][agent].items() if k in m})
    x1, x2 = x
    dx1 = -x1 / m["T1"] - m["C1"] * x1 + (1 - m["R2"]) / m["v1"] * x2 + 0.6 * math.sin(x1)
    dx2 = -x2 / m["T2"] - m["C2"] * x2 + m["g"] / m["v2"] * u_f + x1 + 0.1 * x2
    return np.array([dx1, dx2])


def ch4_actuator(t, omega, problem, agent):
    """u^F = rho(t) omega + h(t) (4.3) after the fault's start (Table 4.1 entries of the file)."""
    a = problem["agents"][agent]
    f = a.get("fault")
    if not f or not problem["model"].get("faults_enabled", True) or t < f["start_s"]:
        return omega
    rho = f["rho_offset"] + f["rho_amplitude"] * math.sin(f["rho_frequency_rad_s"] * t)
    h = f.get("h_slope", 0.0) * t + f.get("h_offset", 0.0)
    if f.get("h_amplitude", 0.0):
        h += f["h_amplitude"] * math.sin(f.get("h_frequency_rad_s", 1.0) * t)
    return rho * omega + h


# --------------------------------------------------------------------------------------------
# Chapter 5: Nussbaum MIMO consensus, order p = 2, n outputs, l inputs


class Ch5Params:
    def __init__(self, problem):
        c = problem["controller"]
        self.ka_spec, self.kb_spec = c["k_a"], c["k_b"]
        self.ka_bar = np.asarray(c["k_a_bar"], dtype=float)
        self.kb_bar = np.asarray(c["k_b_bar"], dtype=float)
        self.n = len(self.ka_bar)
        self.zeta0 = float(c["zeta0"])
        self.nussbaum = c.get("nussbaum", "zeta2_sin")
        self.kappa = np.asarray(c["kappa"], dtype=float)
        self.lam = np.asarray(c["lambda"], dtype=float)
        self.mu = np.asarray(c["mu"], dtype=float)
        f = c["filter"]
        self.f_rho = np.asarray(f["rho"], dtype=float)
        self.f_k = np.asarray(f["k"], dtype=float)
        self.f_beta = np.asarray(f["beta"], dtype=float)
        r = c["rbf"]
        layout = r.get("layout", "diagonal")
        self.width = float(r["width"])
        self.centres1 = rbf_centres(3 * self.n, int(r["nodes"]), float(r["lower"]), float(r["upper"]), layout)
        self.centres2 = rbf_centres(2 * self.n, int(r["nodes"]), float(r["lower"]), float(r["upper"]), layout)
        self.g_p1 = np.asarray(c["g_p1"], dtype=float) if c.get("g_p1") is not None else None
        self.inputs = self.n if self.g_p1 is None else self.g_p1.shape[1]
        self.g_p1_norm = float(np.linalg.norm(self.g_p1, 2)) if self.g_p1 is not None else 1.0
        self.theta_hat0 = 0.0

    @property
    def state_size(self):
        return 2 * 2 + 2 * self.n  # [zeta_1, zeta_2, theta_1, theta_2, xi_1 (n), xi_2 (n)]

    def bounds(self, t):
        """(k_a, k_b, k_a-dot, k_b-dot) at t, each of size n."""
        ka, kad = sinusoid(self.ka_spec, t)
        kb, kbd = sinusoid(self.kb_spec, t)
        return ka, kb, kad, kbd

    def transform(self, t, x1):
        """(chi, psi, omega) per output entry of x_1 (NaN entries outside)."""
        ka, kb, kad, kbd = self.bounds(t)
        out = np.array([constraint_transform(x1[k], ka[k], kb[k], self.ka_bar[k], self.kb_bar[k], kad[k], kbd[k])
                        for k in range(self.n)])
        return out[:, 0], out[:, 1], out[:, 2]


def ch5_initial_state(p):
    a = np.zeros(p.state_size)
    a[0:2] = p.zeta0
    a[2:4] = p.theta_hat0
    return a


def ch5_message(t, x, p):
    """[x_1 (n), chi_1 (n)] at time t."""
    chi, _, _ = p.transform(t, x[:p.n])
    return np.concatenate([x[:p.n], chi])


def smc_filter(alpha, xi1, xi2, stage1, stage2):
    """(5.19): the two stages (rho, k, beta) driven by alpha; returns (xi1-dot, xi2-dot)."""
    r1, k1, b1 = stage1
    r2, k2, b2 = stage2
    e1 = xi1 - alpha
    xi1_dot = -e1 / r1 - k1 * e1 / (np.linalg.norm(e1) + b1)
    e2 = xi2 - xi1_dot
    xi2_dot = -e2 / r2 - k2 * e2 / (np.linalg.norm(e2) + b2)
    return xi1_dot, xi2_dot


def ch5_law(t, x_i, messages, b, y_r, a, p):
    """(u (l,), d/dt of the adaptive state, diagnostics) for one agent, p = 2.

    x_i = [x_1 (n), x_2 (n)]; messages [(a_ij, [x_j1 (n), chi_j1 (n)])]; a = [zeta_1, zeta_2,
    theta_1, theta_2, xi_1 (n), xi_2 (n)] (the filter of alpha_1).
      z_1 = sum a_ij (chi - chi_j) + b (chi - eta_r)                          (5.6)
      Z_1 = [x_1, omega_1, eta_r] (eta_r -> the a_ij-weighted mean of chi_j when b = 0)
      v_1 = kappa_1 + |psi_1|^2/2 + 1/2 + theta_1 |phi_1|^2/2, |psi_1| = max_k |psi_1k|  (5.13)
      alpha_1 = N(zeta_1) v_1 z_1, zeta_1-dot = v_1 |z_1|^2,
      theta_1-dot = lambda_1 |z_1|^2 |phi_1|^2 / 2 - mu_1 theta_1
      z_2 = x_2 - alpha_1, Z_2 = [x_1, x_2] (the last step's input)
      v_2 = kappa_2 + 3/2 + theta_2 |phi_2|^2/2 + |xi_2|^2/2                   (5.24)
      u = N(zeta_2) v_2 z_2 (square) or N(zeta_2) g_p1^T v_2 z_2 / |g_p1|_2   (5.24), (5.28)
      filter (5.19) of alpha_1 with stages (rho_1, k_1, beta_1), (rho_2, k_2, beta_2)."""
    n = p.n
    x_i = np.asarray(x_i, dtype=float)
    a = np.asarray(a, dtype=float)

    def failed(word):
        return np.zeros(p.inputs), np.zeros_like(a), {"status": word}

    chi, psi, omega = p.transform(t, x_i[:n])
    if not np.all(np.isfinite(chi)):
        return failed("numerical_failure")
    pinned = b > 0
    eta_r = None
    if pinned:
        eta_r, _, _ = p.transform(t, np.asarray(y_r, dtype=float))
        if not np.all(np.isfinite(eta_r)):
            return failed("invalid_input")
    d = sum(w for w, _ in messages)
    if not d + b > 0:
        return failed("invalid_input")
    z1 = sum(w * (chi - m[n:]) for w, m in messages) + (b * (chi - eta_r) if pinned else 0.0)
    z1 = np.asarray(z1, dtype=float) * np.ones(n)
    if not np.all(np.isfinite(z1)):
        return failed("invalid_input")
    reference = eta_r if pinned else sum(w * m[n:] for w, m in messages) / d
    Z1 = np.concatenate([x_i[:n], omega, reference])
    phi1 = rbf_squared_norm(Z1, p.centres1, p.width)
    zeta1, zeta2, th1, th2 = a[0], a[1], a[2], a[3]
    xi1, xi2 = a[4:4 + n], a[4 + n:4 + 2 * n]
    psi_norm = np.max(np.abs(psi))
    v1 = p.kappa[0] + 0.5 * psi_norm**2 + 0.5 + 0.5 * th1 * phi1
    N1 = nussbaum(zeta1, p.nussbaum)
    alpha1 = N1 * v1 * z1
    z2 = x_i[n:2 * n] - alpha1
    Z2 = x_i[:2 * n]
    phi2 = rbf_squared_norm(Z2, p.centres2, p.width)
    v2 = p.kappa[1] + 1.5 + 0.5 * th2 * phi2 + 0.5 * float(xi2 @ xi2)
    N2 = nussbaum(zeta2, p.nussbaum)
    if p.g_p1 is None:
        u = N2 * v2 * z2
    else:
        u = N2 * v2 * (p.g_p1.T @ z2) / p.g_p1_norm
    adot = np.zeros_like(a)
    adot[0] = v1 * float(z1 @ z1)
    adot[1] = v2 * float(z2 @ z2)
    adot[2] = 0.5 * p.lam[0] * float(z1 @ z1) * phi1 - p.mu[0] * th1
    adot[3] = 0.5 * p.lam[1] * float(z2 @ z2) * phi2 - p.mu[1] * th2
    x1d, x2d = smc_filter(alpha1, xi1, xi2, (p.f_rho[0], p.f_k[0], p.f_beta[0]), (p.f_rho[1], p.f_k[1], p.f_beta[1]))
    adot[4:4 + n], adot[4 + n:4 + 2 * n] = x1d, x2d
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(adot))):
        return failed("numerical_failure")
    diag = {"status": "solved", "z": np.column_stack([z1, z2]), "alpha": alpha1, "v": np.array([v1, v2]),
            "gains": np.array([N1, N2]), "chi": chi, "psi": psi, "omega": omega, "phi2": np.array([phi1, phi2])}
    return u, adot, diag


def ch5_network(t, X, y_r, S, A, b, p):
    """Every agent from the messages of the same instant: (u l×N, d/dt S×N, [diag])."""
    N = X.shape[1]
    M = np.column_stack([ch5_message(t, X[:, j], p) for j in range(N)])
    U, Sd, diags = np.zeros((p.inputs, N)), np.zeros_like(S), []
    for i in range(N):
        msgs = [(A[i, j], M[:, j]) for j in range(N) if A[i, j] > 0]
        u, ad, dg = ch5_law(t, X[:, i], msgs, b[i], y_r, S[:, i], p)
        U[:, i], Sd[:, i] = u, ad
        diags.append(dg)
    return U, Sd, diags
