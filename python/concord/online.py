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
