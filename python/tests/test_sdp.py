"""concord.sdp.solve on SDPLIB (tests/data/sdplib): the same results as the command line
`concord sdp --json` (run here), from the file and from numpy blocks read by the small
independent SDPA reader below."""

import json
import os
import subprocess

import numpy as np
import pytest

import concord
from conftest import DATA_DIR, TOOL

SDPLIB = os.path.join(DATA_DIR, "sdplib")
FILES = ["control1", "truss1", "theta1", "hinf1", "infp1", "infd1"]


def cli(path):
    p = subprocess.run([TOOL, "sdp", path, "--json"], capture_output=True, text=True, timeout=300)
    assert p.returncode in (0, 1), p.stderr
    return json.loads(p.stdout), p.returncode


def read_sdpa(path):
    """c and F_0 … F_m as numpy blocks (SDPA sparse format: m, nblocks, block sizes, c, then
    'matno block i j value' lines, 1-based, upper triangle)."""
    tokens = []
    with open(path) as f:
        for line in f:
            line = line.split('"')[0].split("*")[0]
            tokens.extend(line.replace(",", " ").replace("{", " ").replace("}", " ").replace("(", " ").replace(")", " ").split())
    m, nb = int(tokens[0]), int(tokens[1])
    sizes = [int(float(t)) for t in tokens[2:2 + nb]]
    c = np.array([float(t) for t in tokens[2 + nb:2 + nb + m]])
    F = [[np.zeros((s, s)) if s > 0 else np.zeros(-s) for s in sizes] for _ in range(m + 1)]
    rest = tokens[2 + nb + m:]
    for k in range(0, len(rest), 5):
        i, b, r, col, v = int(rest[k]), int(rest[k + 1]) - 1, int(rest[k + 2]) - 1, int(rest[k + 3]) - 1, float(rest[k + 4])
        blk = F[i][b]
        if blk.ndim == 1:
            blk[r] += v
        else:
            blk[r, col] += v
            if r != col:
                blk[col, r] += v
    return c, F


@pytest.mark.parametrize("name", FILES)
def test_file_identical_to_the_command_line(name):
    path = os.path.join(SDPLIB, name + ".dat-s")
    ref, code = cli(path)
    r = concord.sdp.solve(path)
    d = r.to_dict()
    assert d["status"] == ref["status"]
    assert (code == 0) == (d["status"] in ("optimal", "primal_infeasible", "ill_posed", "dual_infeasible"))
    # Identical numbers: the CLI prints each double so that it reads back exactly.
    assert d["x"].tolist() == ref["x"]
    assert d["objective"] == ref["objective"]
    assert d["dual_objective"] == ref["dual_objective"]
    if ref["dimacs"] is None:
        assert d["dimacs"] is None
    else:
        assert d["dimacs"].tolist() == ref["dimacs"]
    assert d["iterations"] == ref["iterations"]
    assert d["ipopt_status"] == ref["ipopt_status"]
    if "certificate" in ref:
        assert d["certificate"]["kind"] == ref["certificate"]["kind"]
        if ref["certificate"]["kind"] == "dual_infeasible":
            assert d["certificate"]["d"].tolist() == ref["certificate"]["d"]
        else:
            assert [b.tolist() for b in d["certificate"]["X"]] == ref["certificate"]["X"]
    else:
        assert d["certificate"] is None


@pytest.mark.parametrize("name", ["control1", "truss1", "theta1", "infp1"])
def test_numpy_blocks_give_the_file_result(name):
    path = os.path.join(SDPLIB, name + ".dat-s")
    c, F = read_sdpa(path)
    a = concord.sdp.solve(path)
    b = concord.sdp.solve(c=c, F=F)
    # The same problem (entries in the reader's canonical order), so the same solve, bit for bit.
    assert b.status == a.status
    assert b.x.tolist() == a.x.tolist()
    assert b.to_dict()["objective"] == a.to_dict()["objective"]
    if a.status == "optimal":
        assert b.dimacs.tolist() == a.dimacs.tolist()
        assert np.all(np.abs(b.dimacs) <= 1e-6)
    # Optimal values from SDPLIB's table.
    if name == "control1":
        assert abs(b.objective - 17.78463) <= 1e-4


def test_small_problem_by_hand():
    # minimise x s.t. [[x, 1], [1, x]] ⪰ 0  ⇒  x = 1 (F_1 = I, F_0 = −[[0, 1], [1, 0]]).
    r = concord.sdp.solve(c=[1.0], F=[[np.array([[0.0, -1.0], [-1.0, 0.0]])], [np.eye(2)]])
    assert r.status == "optimal"
    assert abs(r.x[0] - 1.0) <= 1e-6
    # A diagonal (LP) block: minimise x s.t. x − 2 ≥ 0.
    r = concord.sdp.solve(c=[1.0], F=[[np.array([2.0])], [np.array([1.0])]])
    assert r.status == "optimal" and abs(r.x[0] - 2.0) <= 1e-6


def test_bad_data():
    with pytest.raises(ValueError, match=r"F must hold m \+ 1 = 2 matrices"):
        concord.sdp.solve(c=[1.0], F=[[np.eye(2)]])
    with pytest.raises(ValueError, match="must be symmetric"):
        concord.sdp.solve(c=[1.0], F=[[np.array([[0.0, 1.0], [0.0, 0.0]])], [np.eye(2)]])
    with pytest.raises(ValueError, match=r"F\[1\]\[0\] must be 2×2, got 3×3"):
        concord.sdp.solve(c=[1.0], F=[[np.eye(2)], [np.eye(3)]])
    with pytest.raises(ValueError, match="either a path or c and F"):
        concord.sdp.solve(os.path.join(SDPLIB, "control1.dat-s"), c=[1.0], F=[])
    with pytest.raises(TypeError, match="path must be a str"):
        concord.sdp.solve(42)
    with pytest.raises(ValueError):
        concord.sdp.solve(os.path.join(SDPLIB, "no_such_file.dat-s"))
