"""concord.design and concord.gains against the command line (`concord design --json -o`,
run here) and against analysis (scipy's CARE for Chapter 6's K, Lemma 6.1's c_min)."""

import json
import os
import subprocess

import numpy as np
import pytest
import scipy.linalg as sla
import yaml

import concord
from conftest import SOURCE_DIR, TOOL

CH2 = os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch2.yaml")
CH6 = os.path.join(SOURCE_DIR, "problems", "data", "thesis_ch6.yaml")
# A lighter Chapter 2 search (fewer NLopt evaluations) at a certifiable (ε, τ_M).
CH2_SETS = {"design.search_evaluations": 10}
EPS, TAU = 0.002, 0.5


def cli_design(problem, out, sets=()):
    args = [TOOL, "design", problem, "--json", "-o", str(out)]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    # 1: no definite answer for some condition (Chapter 2's LMI (2.19) ends `inaccurate`
    # here) while the analysis condition certifies the exported gains.
    assert p.returncode in (0, 1), p.stderr
    report = json.loads(p.stdout)
    report["exit_code"] = p.returncode
    with open(out) as f:
        return report, json.load(f)


@pytest.fixture(scope="module")
def ch6_cli(tmp_path_factory):
    return cli_design(CH6, tmp_path_factory.mktemp("ch6") / "gains.json")


@pytest.fixture(scope="module")
def ch2_cli(tmp_path_factory):
    sets = [f"design.epsilon={EPS}", f"design.tau_max={TAU}", "design.search_evaluations=10"]
    out = tmp_path_factory.mktemp("ch2") / "gains.json"
    report, gains = cli_design(CH2, out, sets)
    return report, gains, out


def test_lqr_consensus_design_equals_the_command_line_and_the_analysis(ch6_cli):
    report, file = ch6_cli
    r = concord.design.lqr_consensus(CH6)
    assert report["exit_code"] == 0
    assert r.ok and isinstance(r.gains, concord.gains.LqrConsensusGains)
    g = r.gains
    assert g.K.tolist() == file["gains"]["K"]
    assert g.c == file["gains"]["c"]
    assert r.report["K"] == report["K"]
    # K = R⁻¹BᵀP (6.7) with P the CARE (6.4) solution, here from scipy.
    P = sla.solve_continuous_are(g.A, g.B, g.Q, g.R)
    np.testing.assert_allclose(g.P, P, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(g.K, np.linalg.solve(g.R, g.B.T @ P), rtol=1e-9, atol=1e-12)
    # c ≥ c_min = 1/(2 min Re λ_i(L + B)), and every A − cλ_iBK Hurwitz (Lemma 6.1).
    lam = g.eigenvalues
    assert g.c >= 1 / (2 * lam.real.min()) * (1 - 1e-12)
    for l in lam:
        assert np.linalg.eigvals(g.A - g.c * l * g.B @ g.K).real.max() < 0
    assert g.check_certificate()["passed"]


def test_gains_load_and_save_are_the_command_lines_files(ch6_cli, ch2_cli, tmp_path):
    _, _, ch2_path = ch2_cli
    for path in (ch2_path,):
        g = concord.gains.load(path)
        with open(path) as f:
            file = json.load(f)
        for k in ("K", "Psi", "M"):
            assert getattr(g, k).tolist() == file["gains"][k]
        for k in ("epsilon", "tau_max", "gamma"):
            assert getattr(g, k) == file["gains"][k]
        out = tmp_path / "again.json"
        concord.gains.save(g, out)
        with open(path) as a, open(out) as b:
            assert a.read() == b.read()  # the same text, byte for byte
    # A Chapter 6 file written by the CLI, loaded, saved, and read back.
    report6, file6 = ch6_cli
    p6 = tmp_path / "ch6.json"
    with open(p6, "w") as f:
        json.dump(file6, f)
    g6 = concord.gains.load(p6)
    assert g6.K.tolist() == file6["gains"]["K"] and g6.c == file6["gains"]["c"]
    assert g6.provenance["problem"] == "thesis_ch6"
    concord.gains.save(g6, tmp_path / "ch6_saved.json")
    assert concord.gains.load(tmp_path / "ch6_saved.json").K.tolist() == file6["gains"]["K"]


def test_theorem_2_1_with_overrides_equals_the_command_line(ch2_cli):
    report, file, _ = ch2_cli
    r = concord.design.theorem_2_1(CH2, epsilon=EPS, tau_max=TAU, set=CH2_SETS)
    assert r.exit_code == report["exit_code"]
    assert r.report["lmi_2_19"]["status"] == report["lmi_2_19"]["status"]
    g = r.gains
    assert isinstance(g, concord.gains.IsmcGains)
    assert g.epsilon == EPS and g.tau_max == TAU
    for k in ("K", "Psi", "M"):
        assert getattr(g, k).tolist() == file["gains"][k]
    assert g.gamma == file["gains"]["gamma"]
    assert g.check_certificate()["passed"]
    # M B = I ((2.28)); the certificate's blocks are re-checked with Eigen alone.
    np.testing.assert_allclose(g.M @ g.B, np.eye(g.B.shape[1]), atol=1e-9)
    assert r.report["selected"] == report["selected"]


def test_design_from_a_dict():
    with open(CH6) as f:
        problem = yaml.safe_load(f)
    a = concord.design.lqr_consensus(problem)
    b = concord.design.lqr_consensus(CH6)
    assert a.gains.K.tolist() == b.gains.K.tolist()
    assert a.gains.provenance["problem_source"] == "<dict>"


def test_design_bad_input():
    with pytest.raises(ValueError, match="controller.kind must be 'ismc_event_triggered'"):
        concord.design.theorem_2_1(CH6)
    with pytest.raises(ValueError, match="no_such_field"):
        concord.design.lqr_consensus(CH6, set={"design.no_such_field": 1})
    with pytest.raises(ValueError, match="epsilon"):
        concord.design.theorem_2_1(CH2, epsilon=-1.0)
    with pytest.raises(TypeError, match="problem must be a path"):
        concord.design.lqr_consensus(42)
    with pytest.raises(TypeError, match="set must be a dict"):
        concord.design.lqr_consensus(CH6, set=["a=1"])
    with pytest.raises(ValueError):
        concord.design.lqr_consensus(os.path.join(SOURCE_DIR, "no_such_problem.yaml"))


def test_gains_refused_files(ch6_cli, tmp_path):
    _, file6 = ch6_cli
    bad = json.loads(json.dumps(file6))
    bad["provenance"]["problem"] = "someone_else"  # an edit: the digest no longer matches
    p = tmp_path / "edited.json"
    with open(p, "w") as f:
        json.dump(bad, f)
    with pytest.raises(ValueError, match="digest"):
        concord.gains.load(p)
    with pytest.raises(ValueError, match="cannot read the gains file .*missing.json"):
        concord.gains.load(tmp_path / "missing.json")
    with pytest.raises(ValueError, match="larger than the limit"):  # read within the readers' limits
        concord.gains.load("/dev/zero")
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100000)
    with pytest.raises(ValueError, match="nested more than"):
        concord.gains.load(deep)
    p2 = tmp_path / "not.json"
    p2.write_text("{ not json")
    with pytest.raises(ValueError, match="not_json"):
        concord.gains.load(p2)
    with pytest.raises(TypeError, match="gains must be IsmcGains or LqrConsensusGains"):
        concord.gains.save({"K": 1}, tmp_path / "x.json")
