"""concord.online: online controllers stepped on numpy arrays (one column per agent).

Each is set up once (every option checked, storage allocated) and then called
per step; the step releases the GIL and never raises for a solver outcome (the
status is in the diagnostics). Families:

* ``ZbfQpFilter`` — Chapter 6's ZBF-QP safety filter (6.24) for planar double
  integrators: states 4×N (rows px, py, vx, vy), inputs 2×N;
* ``LqrConsensusController`` — Chapter 6's nominal law (6.3) from its gains
  (``concord.design.lqr_consensus(...).gains`` or ``concord.gains.load``);
* ``SingleIntegratorBarrierCertificate`` — the Robotarium's barrier
  certificate (``concord.robotarium`` builds it with rps' call).
"""

import numpy as np

from . import _concord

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
