"""concord.design: the offline designs of ``concord design``, in process.

Each call takes a problem file path or a problem dict (docs/problem_format.md),
optional ``set={path: value}`` overrides (as ``--set``), and returns a
DesignResult: ``gains`` (the typed gains, certificate re-checked; None when the
design exported none), ``report`` (the dict ``concord design --json`` prints),
``ok`` (exit status 0: a definite answer) and ``status``.
"""

import os

from . import _concord
from ._problem import problem_source


class DesignResult:
    def __init__(self, exit_code, report, gains, controller_kind):
        self.exit_code = exit_code
        self.report = report
        self.gains = gains
        self.controller_kind = controller_kind

    @property
    def ok(self):
        return self.exit_code == 0

    @property
    def status(self):
        return self.report.get("status") if isinstance(self.report, dict) else None

    def __repr__(self):
        return f"<concord.design.DesignResult {self.controller_kind} exit={self.exit_code} gains={self.gains!r}>"


def _run(problem, sets, extra, kind, output, export_sdpa):
    source, is_path, overrides = problem_source(problem, sets, extra)
    for name, v in (("output", output), ("export_sdpa", export_sdpa)):
        if v is not None and not isinstance(v, (str, os.PathLike)):
            raise TypeError(f"{name} must be a path (str, os.PathLike) or None, got {type(v).__name__}")
    out = os.fspath(output) if output is not None else ""
    sdpa = os.fspath(export_sdpa) if export_sdpa is not None else ""
    return DesignResult(*_concord._design.run(source, is_path, overrides, kind, out, sdpa))


def theorem_2_1(problem, *, epsilon=None, tau_max=None, set=None, output=None, export_sdpa=None):
    """Chapter 2's Theorem 2.1 design (event-triggered ISMC, LMI (2.19)).

    ``epsilon`` (ε of (2.10)) and ``tau_max`` (τ_M) override the problem's
    ``design.epsilon`` / ``design.tau_max``. ``output``: also write the gains file.
    """
    extra = {"design.epsilon": epsilon, "design.tau_max": tau_max}
    return _run(problem, set, extra, "ismc_event_triggered", output, export_sdpa)


def lqr_consensus(problem, *, set=None, output=None):
    """Chapter 6's LQR consensus design: K = R⁻¹BᵀP from the CARE (6.4), (6.7), and c ≥ c_min (Lemma 6.1)."""
    return _run(problem, set, None, "lqr_zbf_qp", output, None)


def design(problem, *, set=None, output=None):
    """Whatever design the problem's controller kind has (as ``concord design``)."""
    return _run(problem, set, None, "", output, None)
