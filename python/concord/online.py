"""concord.online: online controllers stepped on numpy arrays (one column per agent).

Each is set up once (every option checked, storage allocated) and then called
per step; the step releases the GIL and never raises for a solver outcome (the
status is in the diagnostics). Families:

* ``ZbfQpFilter`` — Chapter 6's ZBF-QP safety filter (6.24) for planar double
  integrators: states 4×N (rows px, py, vx, vy), inputs 2×N;
* ``LqrConsensusController`` — Chapter 6's nominal law (6.3) from its gains
  (``concord.design.lqr_consensus(...).gains`` or ``concord.gains.load``);
* ``SingleIntegratorBarrierCertificate`` — the Robotarium's barrier
  certificate (``concord.robotarium`` builds it with rps' call);
* ``IsmcNetwork`` — Chapter 2's event-triggered integral sliding mode from its gains;
* ``AdaptiveBacksteppingNetwork``, ``RbfnnFaultTolerantNetwork``,
  ``NussbaumMimoNetwork`` — the adaptive laws of Chapters 3, 4 and 5, set up
  from a scenario file exactly as ``concord simulate`` sets them up, each with
  ``evaluate`` (the law and its adaptive-state derivatives, for your
  integrator) and ``step`` (sampled data: forward Euler between calls).
"""

import numpy as np

from . import _concord
from ._problem import problem_source

_o = _concord._online
SingleIntegratorBarrierCertificate = _o.SingleIntegratorBarrierCertificate


class ZbfQpFilter:
    """The distributed ZBF-QP filter (6.24) with the neighbourhood repair.

    alpha, beta: per-agent acceleration and speed bounds (length N, > 0);
    safety_distance D_s (m) and gamma γ of (6.15), (6.18); sensing_radius 0
    uses the corrected neighbour radius (6.23); obstacles: a 3×K array of
    circle centres (rows 0, 1) and radii (row 2). ``f(states, u_nominal,
    diagnostics=False)`` returns the safe 2×N inputs (and a dict).
    """

    def __init__(self, alpha, beta, *, safety_distance=0.1, gamma=0.1, sensing_radius=0.0, obstacles=None,
                 enforce_velocity_limits=True, velocity_barrier_gain=10.0, repair="neighbourhood"):
        if not isinstance(enforce_velocity_limits, bool):
            raise TypeError("enforce_velocity_limits must be a bool")
        if not isinstance(repair, str):
            raise TypeError("repair must be 'neighbourhood' or 'none'")
        self._f = _o.ZbfQpFilter(alpha, beta, safety_distance, gamma, sensing_radius, obstacles,
                                 enforce_velocity_limits, velocity_barrier_gain, repair)

    @property
    def num_agents(self):
        return self._f.num_agents

    def __call__(self, states, u_nominal, diagnostics=False):
        return self._f(states, u_nominal, bool(diagnostics))


class LqrConsensusController:
    """û = −cK[Σ_j a_ij((x_i − δ̄_i) − (x_j − δ̄_j)) + b_i((x_i − δ̄_i) − x_r)]  (6.3).

    gains: LqrConsensusGains; adjacency: N×N (a_ij > 0: i receives from j);
    pinning: b (length N); offsets: 2×N formation offsets δ_i or None.
    ``f(states, leader)`` with states 4×N and leader (p_r, v_r) of length 4 returns û (2×N).
    """

    def __init__(self, gains, adjacency, pinning, offsets=None, directed=False):
        from .gains import LqrConsensusGains
        if not isinstance(gains, LqrConsensusGains):
            raise TypeError(f"gains must be LqrConsensusGains, got {type(gains).__name__}")
        self._f = _o.LqrConsensusController(gains, adjacency, pinning, offsets, bool(directed))

    def __call__(self, states, leader):
        return self._f(states, leader)


class IsmcNetwork:
    """Chapter 2's event-triggered integral sliding-mode scaled consensus, N agents.

    gains: IsmcGains (``concord.design.theorem_2_1(...).gains`` or
    ``concord.gains.load``); adjacency: N×N (a_ij > 0: i receives from j;
    symmetric = undirected); scales: α_1 … α_N; omega Ω (m×m), boundary_layer φ
    and disturbance_bound ω̄ of (2.28) (defaults: the thesis scenario's choices,
    problems/data/thesis_ch2.yaml); max_delay_steps: τ_M in steps (default
    ⌊gains.tau_max⌋). ``step(x, time_s=0, delay=0)`` takes the states (n×N),
    runs every agent's event decision (2.10) and then (2.28), and returns u
    (m×N); ``transmitted`` says who sent this step, ``status`` how it went.
    """

    def __init__(self, gains, adjacency, scales, omega=None, boundary_layer=1.0, disturbance_bound=1.0,
                 max_delay_steps=None, periodic=False):
        from .gains import IsmcGains as _G
        if not isinstance(gains, _G):
            raise TypeError(f"gains must be IsmcGains, got {type(gains).__name__}")
        m = gains.B.shape[1]
        if omega is None:
            omega = 0.2 * np.eye(m)
        if max_delay_steps is None:
            max_delay_steps = int(np.floor(gains.tau_max))
        if not isinstance(max_delay_steps, (int, np.integer)) or isinstance(max_delay_steps, bool):
            raise TypeError("max_delay_steps must be an int")
        self._n = _o.IsmcNetwork(gains, adjacency, scales, omega, boundary_layer, disturbance_bound,
                                 int(max_delay_steps), bool(periodic))

    def step(self, x, time_s=0.0, delay=0.0):
        return self._n.step(x, float(time_s), float(delay))

    @property
    def transmitted(self):
        return np.array(self._n.transmitted, dtype=bool)

    @property
    def status(self):
        return self._n.status

    def reset(self):
        self._n.reset()


class _ScenarioNetwork:
    """The Chapter 3–5 networks: set up from a scenario file (path or dict) and ``set`` overrides."""

    _binding = None

    def __init__(self, problem, set=None):
        source, is_path, overrides = problem_source(problem, set)
        self._n = type(self)._binding(source, is_path, overrides)

    @property
    def num_agents(self):
        return self._n.num_agents

    @property
    def order(self):
        return self._n.order

    @property
    def adjacency(self):
        """N×N weights a_ij (> 0: agent i hears agent j), as the scenario's graph sets them."""
        return self._n.adjacency

    @property
    def last(self):
        """What the last evaluate()/step() computed, per agent (``status`` words first)."""
        return self._n.last

    def reset(self):
        self._n.reset()


class AdaptiveBacksteppingNetwork(_ScenarioNetwork):
    """Chapter 3's event-triggered adaptive backstepping consensus (3.6)–(3.39), N agents.

    problem: a scenario file (path or dict) with controller kind
    ``adaptive_backstepping_event_triggered``; set: ``{field path: value}``
    overrides. Every agent transmits its state x_i; agent i's controller state
    c_i = [z_i, θ̂_i, θ̂_ij per in-neighbour (increasing j), ψ̂_i, D̂_i, p̂_i].

    * ``evaluate(time_s, x, c)``: x n×N, c a list of N arrays → (v, ċ): the
      candidate inputs v_i (3.38) (N,) and dc_i/dt (a list), nothing kept —
      for an integrator that owns c;
    * ``step(time_s, x)``: the sampled-data use: each c_i advances by forward
      Euler from the previous call, v_i is evaluated, the trigger (3.29)
      decides, and the held inputs w_i (N,) are returned (``fired`` says who
      updated, ``events`` counts the updates).
    """

    _binding = _o.AdaptiveBacksteppingNetwork

    @property
    def controller_state_sizes(self):
        return self._n.controller_state_sizes

    def initial_controller_state(self, x):
        """c_i(0) for the states x (n×N): z_i(0) = y_i(0), the estimates as the file sets them."""
        return self._n.initial_controller_state(x)

    def evaluate(self, time_s, x, c):
        return self._n.evaluate(float(time_s), x, c)

    def step(self, time_s, x):
        return self._n.step(float(time_s), x)

    @property
    def controller_state(self):
        return self._n.controller_state

    @controller_state.setter
    def controller_state(self, c):
        """The next step() evaluates at c as given (no Euler move)."""
        self._n.controller_state = c

    @property
    def events(self):
        return np.array(self._n.events, dtype=np.int64)

    @property
    def fired(self):
        return np.array(self._n.fired, dtype=bool)


class RbfnnFaultTolerantNetwork(_ScenarioNetwork):
    """Chapter 4's RBF-NN fault-tolerant constrained consensus (4.6)–(4.33), N agents.

    problem: a scenario file (path or dict) with controller kind
    ``rbfnn_fault_tolerant``. States x are n×N (rows x_1 … x_n), the leader's
    output y_r a number; the estimates are 2×N (rows θ̂_i (4.13), ϑ̂_i (4.33)).

    * ``evaluate(time_s, x, y_r, estimates)`` → (ω (N,), d/dt of the estimates (2×N));
    * ``step(time_s, x, y_r)``: the estimates advance by forward Euler from the
      previous call, then ω (N,) is returned (``estimate_derivatives`` kept).
    """

    _binding = _o.RbfnnFaultTolerantNetwork

    @property
    def pinning(self):
        return self._n.pinning

    def initial_estimates(self):
        return self._n.initial_estimates()

    def messages(self, x):
        """What each agent transmits, 4×N: rows x_1, χ(x_1) (4.4), ψ(x_1) (4.7), x_2."""
        return self._n.messages(x)

    def evaluate(self, time_s, x, y_r, estimates):
        return self._n.evaluate(float(time_s), x, float(y_r), estimates)

    def step(self, time_s, x, y_r):
        return self._n.step(float(time_s), x, float(y_r))

    @property
    def estimates(self):
        return self._n.estimates

    @estimates.setter
    def estimates(self, value):
        """The next step() evaluates at these estimates as given (no Euler move)."""
        self._n.estimates = value

    @property
    def estimate_derivatives(self):
        return self._n.estimate_derivatives


class NussbaumMimoNetwork(_ScenarioNetwork):
    """Chapter 5's Nussbaum-gain MIMO consensus under time-varying constraints (5.6)–(5.28), N agents.

    problem: a scenario file (path or dict) with controller kind
    ``nussbaum_mimo``. States x are (p·n)×N (rows x_1 (n entries), …, x_p),
    y_r has n entries, inputs are l×N; the adaptive state of each agent
    (``adaptive_state_size`` rows) is [ζ_1 … ζ_p, θ̂_1 … θ̂_p, ξ₁(α_1), ξ₂(α_1), …].

    * ``evaluate(time_s, x, y_r, adaptive)`` → (u (l×N), d/dt of the adaptive state);
    * ``step(time_s, x, y_r)``: the adaptive state advances by forward Euler
      from the previous call, then u (l×N) is returned.
    """

    _binding = _o.NussbaumMimoNetwork

    @property
    def outputs(self):
        return self._n.outputs

    @property
    def inputs(self):
        return self._n.inputs

    @property
    def adaptive_state_size(self):
        return self._n.adaptive_state_size

    @property
    def pinning(self):
        return self._n.pinning

    def initial_adaptive_state(self):
        return self._n.initial_adaptive_state()

    def messages(self, time_s, x):
        """What each agent transmits, 2n×N: rows x_1 (n), χ_1 (n) (5.3)."""
        return self._n.messages(float(time_s), x)

    def evaluate(self, time_s, x, y_r, adaptive):
        return self._n.evaluate(float(time_s), x, y_r, adaptive)

    def step(self, time_s, x, y_r):
        return self._n.step(float(time_s), x, y_r)

    @property
    def adaptive_state(self):
        return self._n.adaptive_state

    @adaptive_state.setter
    def adaptive_state(self, value):
        """The next step() evaluates at this state as given (no Euler move)."""
        self._n.adaptive_state = value

    @property
    def adaptive_state_derivative(self):
        return self._n.adaptive_state_derivative
