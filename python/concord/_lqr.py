"""concord.lqr / concord.dlqr: python-control's calls, with the status kept."""

import numpy as np

from . import _concord


class LqrTuple(tuple):
    """``(K, S, E)`` as python-control returns it, plus the solve's record.

    ``status`` is the word of ``concord riccati`` (``"solved"``, ``"inaccurate"``,
    ``"no_stabilizing_solution"``, ...); ``riccati`` the full RiccatiSolution.
    When the solve has no answer K, S and E are filled with NaN (never raises).
    """

    def __new__(cls, K, S, E, status, riccati):
        t = super().__new__(cls, (K, S, E))
        t.status = status
        t.riccati = riccati
        return t

    @property
    def K(self):
        return self[0]

    @property
    def S(self):
        return self[1]

    @property
    def E(self):
        return self[2]


def _result(r, A, B, discrete):
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if A.ndim == 0:
        A = A.reshape(1, 1)
    if B.ndim == 0:
        B = B.reshape(1, 1)
    n, m = A.shape[0], B.shape[1]
    K, P = r.K, r.P
    if K is None or P is None or r.status not in ("solved", "inaccurate"):
        K = np.full((m, n), np.nan)
        P = np.full((n, n), np.nan)
        E = np.full(n, np.nan + 0j)
    else:
        E = np.linalg.eigvals(A - B @ K)
    return LqrTuple(K, P, E, r.status, r.riccati)


def lqr(A, B, Q, R, N=None):
    """Continuous LQR: u = −Kx minimising ∫ xᵀQx + 2xᵀNu + uᵀRu dt for ẋ = Ax + Bu.

    Returns ``(K, S, E)``: the gain K = R⁻¹(BᵀS + Nᵀ), the stabilising CARE
    solution S and the closed-loop eigenvalues E of A − BK (python-control's
    order), as an LqrTuple that also carries ``status``.
    """
    return _result(_concord.riccati._lqr(A, B, Q, R, N), A, B, False)


def dlqr(A, B, Q, R, N=None):
    """Discrete LQR: u = −Kx minimising Σ xᵀQx + 2xᵀNu + uᵀRu for x⁺ = Ax + Bu.

    Returns ``(K, S, E)`` with K = (R + BᵀSB)⁻¹(BᵀSA + Nᵀ), S the stabilising
    DARE solution and E the eigenvalues of A − BK, as an LqrTuple with ``status``.
    """
    return _result(_concord.riccati._dlqr(A, B, Q, R, N), A, B, True)
