#!/usr/bin/python3
"""Records the summary metrics of every shipped scenario, for
tests/problems/golden_summaries_test.cc: runs `concord simulate FILE
--set ... --out DIR --json` for each case below and writes
golden_summaries.json next to this script.

Usage: /usr/bin/python3 record_golden_summaries.py PATH/TO/concord [CASE ...]
(with CASE names: re-record only those cases, keeping the others as recorded)

What is kept: the summary printed by `concord simulate --json`, without the
keys that are not results of the run (timings, file lists, messages, the
in-process design report; the design is checked by its own tests).
Short horizons keep the slow scenarios within seconds. Re-record in the
change that moves a number on purpose, and say why in its commit."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))

CASES = [
    ("thesis_ch2", "thesis_ch2.yaml", ["design.search_evaluations=12"]),
    ("thesis_ch2_printed_gain", "thesis_ch2.yaml", ["controller.gain=thesis"]),
    ("thesis_ch2_tradeoff", "thesis_ch2_tradeoff.yaml",
     ["design.front_tau_max=[0.5,1.0]", "design.front_epsilon_points=2", "design.front_evaluations=8"]),
    ("thesis_ch3", "thesis_ch3.yaml", []),
    ("ch3_third_order", "ch3_third_order.yaml", []),
    ("thesis_ch4", "thesis_ch4.yaml", []),
    ("thesis_ch4_compliant", "thesis_ch4_compliant.yaml", []),
    ("thesis_ch4_compliant_no_faults", "thesis_ch4_compliant.yaml", ["model.faults_enabled=false"]),
    ("thesis_ch5_case1", "thesis_ch5_case1.yaml", ["time.horizon_s=0.5"]),
    ("thesis_ch5_case1_flipped", "thesis_ch5_case1_flipped.yaml", ["time.horizon_s=0.5"]),
    ("thesis_ch5_case2", "thesis_ch5_case2.yaml", ["time.horizon_s=0.2"]),
    ("thesis_ch6", "thesis_ch6.yaml", []),
    ("ch6_swap_n10", "ch6_swap_n10.yaml", []),
    ("ch6_swap_n100", "ch6_swap_n100.yaml", ["time.horizon_s=10"]),
    ("ch6_swap_n100_centralized", "ch6_swap_n100.yaml", ["time.horizon_s=5", "controller.qp=centralized"]),
    ("ch6_crowd", "ch6_crowd.yaml", ["time.horizon_s=2"]),
    ("ch6_swap_n1000", "ch6_swap_n1000.yaml", ["time.horizon_s=2"]),
]

# Keys that are not results of the run (at any depth).
DROPPED = {"wall_time_s", "wall_s", "solve_time_s", "seconds", "qp_time_us_mean", "qp_time_us_p99", "files",
           "design", "message", "qp_time_note"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in DROPPED}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def main():
    concord = os.path.abspath(sys.argv[1])
    only = set(sys.argv[2:])
    path = os.path.join(HERE, "golden_summaries.json")
    kept = {}
    if only:
        with open(path) as f:
            kept = {c["name"]: c for c in json.load(f)["cases"]}
    out = {"recorded_with": "record_golden_summaries.py", "cases": []}
    for name, file, sets in CASES:
        if only and name not in only:
            out["cases"].append(kept[name])
            continue
        if only:
            print(name, "re-recorded", file=sys.stderr)
        with tempfile.TemporaryDirectory() as d:
            cmd = [concord, "simulate", os.path.join(ROOT, "problems", "data", file), "--out", d, "--json"]
            for s in sets:
                cmd += ["--set", s]
            run = subprocess.run(cmd, capture_output=True, text=True)
            if run.returncode not in (0, 1):
                sys.exit(f"{name}: exit {run.returncode}: {run.stderr}")
            summary = json.loads(run.stdout)
        out["cases"].append({"name": name, "file": file, "sets": sets, "exit_code": run.returncode,
                             "summary": strip(summary)})
        print(name, run.returncode, file=sys.stderr)
    with open(path, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    main()
