"""concord.robotarium: the Robotarium's barrier certificates, same call and meaning.

``create_single_integrator_barrier_certificate(barrier_gain=100,
safety_radius=0.17, magnitude_limit=0.2)`` returns ``f(dxi, x)`` on 2×N arrays
as rps does (rps/utilities/barrier_certificates.py): single integrators,
h_ij = ‖x_i − x_j‖² − r², ḣ_ij ≥ −γh_ij³, every column of ``dxi`` scaled to
norm ≤ magnitude_limit first, then

    minimise Σ‖u_i − dxi_i‖²  s.t.  −2(x_i − x_j)ᵀ(u_i − u_j) ≤ γ h_ij³  for every pair.

Differences from rps, by design (docs/python.md):

* ``mode='centralized'`` (default) solves that QP exactly (sparse interior
  point at 1e-9, not cvxopt at 1e-2) on the pairs within reach — the pairs
  farther apart cannot bind for inputs of the answer's size (the reach is
  grown until that holds), so it is the optimum over all C(N,2) pairs;
* ``mode='distributed'`` solves per-agent QPs, each agent holding half of each
  pair row, with the neighbourhood repair: feasible (every pair row holds),
  not the joint optimum (``diagnostics['objective']`` reports its cost);
* ``dxi`` is not modified in place (rps scales its argument's columns).

``f(dxi, x, diagnostics=True)`` returns ``(u, dict)`` with the status, the
minimum barrier value and slack, the violations, the repairs; ``f.last_diagnostics``
keeps the last call's dict either way.
"""

from . import _concord

_Certificate = _concord._online.SingleIntegratorBarrierCertificate


class BarrierCertificate:
    """A callable f(dxi, x[, diagnostics]) holding one certificate's storage between calls."""

    def __init__(self, barrier_gain, safety_radius, magnitude_limit, mode, boundary_points):
        if not isinstance(mode, str):
            raise TypeError(f"mode must be 'centralized' or 'distributed', got {type(mode).__name__}")
        self._c = _Certificate(barrier_gain, safety_radius, magnitude_limit, mode, boundary_points)
        self.mode = mode

    def __call__(self, dxi, x, diagnostics=False):
        return self._c(dxi, x, bool(diagnostics))

    @property
    def last_diagnostics(self):
        return self._c.last_diagnostics


def create_single_integrator_barrier_certificate(barrier_gain=100, safety_radius=0.17, magnitude_limit=0.2,
                                                 mode="centralized"):
    """f(dxi, x): safe single-integrator velocities (2×N) for requested dxi at positions x (2×N)."""
    return BarrierCertificate(barrier_gain, safety_radius, magnitude_limit, mode, None)


def create_single_integrator_barrier_certificate_with_boundary(barrier_gain=100, safety_radius=0.17,
                                                               magnitude_limit=0.2,
                                                               boundary_points=(-1.6, 1.6, -1.0, 1.0),
                                                               mode="centralized"):
    """As above, plus the arena's walls [x_min, x_max, y_min, y_max]:
    n_wᵀu_i ≤ 0.4γ(c_w − r/2 − n_wᵀx_i)³ per wall and agent (rps' boundary rows)."""
    if boundary_points is None:
        raise ValueError("boundary_points must be [x_min, x_max, y_min, y_max], got None")
    return BarrierCertificate(barrier_gain, safety_radius, magnitude_limit, mode, boundary_points)
