"""concord.simulate: ``concord simulate`` in process, time series as numpy."""

import csv
import os
import tempfile
import threading

import numpy as np

from . import _concord
from . import gains as _gains
from ._problem import problem_source


class SimulationResult(dict):
    """The summary (the dict of ``summary.json``) with ``series`` and ``exit_code``.

    ``series[name][column]`` is a numpy array per column of each CSV time
    series of the results folder (``states``: ``t_s``, ``px_0``, ...).
    """

    def __init__(self, exit_code, summary, series, out):
        super().__init__(summary)
        self.summary = summary
        self.series = series
        self.exit_code = exit_code
        self.out = out

    @property
    def ok(self):
        return self.exit_code == 0


def _read_series(folder):
    series = {}
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".csv"):
            continue
        with open(os.path.join(folder, name), newline="") as f:
            rows = list(csv.reader(f))
        if not rows:
            continue
        header, body = rows[0], rows[1:]
        columns = {}
        for k, col in enumerate(header):
            values = [r[k] if k < len(r) else "" for r in body]
            try:
                columns[col] = np.array([float(v) if v != "" else np.nan for v in values])
            except ValueError:
                columns[col] = np.array(values)
        series[name[:-4]] = columns
    return series


def simulate(problem, set=None, gains=None, out=None):
    """Runs the problem's online controllers as ``concord simulate`` does.

    problem: a problem file path or a dict; set: ``{field path: value}``
    overrides (as ``--set``); gains: None (design in process, as the command
    line without ``--gains``), a gains file path, or typed gains
    (``concord.gains.load`` / ``concord.design``); out: a results folder to
    write (CSV, summary.json, figures), or None to write nothing (a temporary
    folder is used and removed). Returns a SimulationResult.

    Ctrl-C (SIGINT, on the main thread) stops the run at its next step, as on
    the command line: the results folder is written and consistent (its
    summary's status is ``interrupted``) and KeyboardInterrupt is raised with
    the partial SimulationResult as its ``result`` attribute. A second Ctrl-C
    during the same run ends the process at once.
    """
    source, is_path, overrides = problem_source(problem, set)
    if out is not None and not isinstance(out, (str, os.PathLike)):
        raise TypeError(f"out must be a path (str, os.PathLike) or None, got {type(out).__name__}")
    with tempfile.TemporaryDirectory(prefix="concord-simulate-") as tmp:
        if gains is None:
            gains_path = ""
        elif isinstance(gains, (str, os.PathLike)):
            gains_path = os.fspath(gains)
        elif isinstance(gains, (_gains.IsmcGains, _gains.LqrConsensusGains)):
            gains_path = os.path.join(tmp, "gains.json")
            _gains.save(gains, gains_path)
        else:
            raise TypeError(f"gains must be None, a path or typed gains, got {type(gains).__name__}")
        folder = os.fspath(out) if out is not None else os.path.join(tmp, "results")
        on_main_thread = threading.current_thread() is threading.main_thread()
        exit_code, summary, interrupted = _concord._design.simulate(source, is_path, overrides, gains_path, folder,
                                                                    on_main_thread)
        series = _read_series(folder)
    result = SimulationResult(exit_code, summary, series, os.fspath(out) if out is not None else None)
    if interrupted:
        where = f"; the results so far are in {result.out}" if result.out else ""
        e = KeyboardInterrupt(f"concord.simulate: interrupted at t = {summary.get('t_reached_s', 0.0):g} s"
                              f" of {summary.get('horizon_s', 0.0):g} s{where}")
        e.result = result  # what ran, as a SimulationResult whose status is 'interrupted'
        raise e
    return result
