"""concord.simulate against `concord simulate --json --out` (run here): the same summary and
the same time series, returned as numpy arrays, with no files written unless asked."""

import csv
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import concord
from conftest import SOURCE_DIR, TOOL

CH6 = os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch6.yaml")
CH2 = os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch2.yaml")
TIMING = {"wall_time_s", "qp_time_us_mean", "qp_time_us_p99", "design_time_s", "solve_time_s"}


def strip_timing(d):
    if isinstance(d, dict):
        return {k: strip_timing(v) for k, v in d.items() if k not in TIMING and not k.endswith("time_s")}
    if isinstance(d, list):
        return [strip_timing(v) for v in d]
    return d


def cli_simulate(problem, out, sets=(), gains=None):
    args = [TOOL, "simulate", problem, "--json", "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    if gains:
        args += ["--gains", str(gains)]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert p.returncode in (0, 1), p.stderr
    return p.returncode, json.loads(p.stdout)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_chapter6_equals_the_command_line(tmp_path, monkeypatch):
    code, summary = cli_simulate(CH6, tmp_path / "cli", ["time.horizon_s=2"])
    scratch = tmp_path / "scratch"  # a temporary folder of its own (the shared /tmp changes under other runs)
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    r = concord.simulate(CH6, set={"time.horizon_s": 2})
    assert os.listdir(scratch) == []  # nothing left behind
    assert r.exit_code == code
    assert strip_timing(r.summary) == strip_timing(summary)
    assert r["controller_kind"] == "lqr_zbf_qp" and r.out is None
    header, rows = read_csv(tmp_path / "cli" / "states.csv")
    states = r.series["states"]
    assert list(states) == header
    for k, col in enumerate(header):
        np.testing.assert_array_equal(states[col], np.array([float(row[k]) for row in rows]))
    assert states["t_s"][-1] == pytest.approx(2.0)


def test_chapter2_with_typed_gains_and_an_output_folder(tmp_path):
    sets = ["design.epsilon=0.002", "design.tau_max=0.5", "design.search_evaluations=10"]
    d = concord.design.theorem_2_1(CH2, epsilon=0.002, tau_max=0.5, set={"design.search_evaluations": 10},
                                   output=tmp_path / "gains.json")
    assert os.path.exists(tmp_path / "gains.json")
    code, summary = cli_simulate(CH2, tmp_path / "cli", sets, gains=tmp_path / "gains.json")
    r = concord.simulate(CH2, set={"design.epsilon": 0.002, "design.tau_max": 0.5, "design.search_evaluations": 10},
                         gains=d.gains, out=tmp_path / "py")
    assert r.exit_code == code
    a, b = strip_timing(r.summary), strip_timing(summary)
    assert a.pop("gains_source") != b.pop("gains_source")  # the temporary copy of the typed gains
    for k in set(a["gain"]) | set(b["gain"]):
        if k not in ("gains_source", "source"):  # where the gains file was: a temporary copy here
            assert a["gain"].get(k) == b["gain"].get(k), k
    a.pop("gain"), b.pop("gain")
    assert a == b
    assert os.path.exists(tmp_path / "py" / "summary.json")  # asked for: written
    assert set(r.series) >= {"x", "u", "z", "events"}
    assert r.series["x"]["t_s"].shape[0] > 10


def test_simulate_bad_input():
    with pytest.raises(ValueError, match="time.horizon_s"):
        concord.simulate(CH6, set={"time.horizon_s": -1})
    with pytest.raises(TypeError, match="gains must be None, a path or typed gains"):
        concord.simulate(CH6, gains=3)
    with pytest.raises(ValueError, match="cannot read the gains file"):
        concord.simulate(CH6, gains="/no/such/gains.json")
