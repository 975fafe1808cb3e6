"""Chapter 4 from Python: RBFNN fault-tolerant constrained consensus, run in process.

    python3 examples/python/chapter4_rbfnn.py [--short]

Exits 1 unless the run completes with the output constraints kept (margin > 0).
"""

import os
import sys

import concord

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
horizon = 2.0 if "--short" in sys.argv else 30.0
r = concord.simulate(os.path.join(ROOT, "problems", "data", "thesis_ch4.yaml"), set={"time.horizon_s": horizon})
print(f"{r['scenario']}: {horizon} s, min constraint margin {r['min_constraint_margin']:.4g}, "
      f"max |u| {r['max_abs_input']:.4g}, tracking rms (last 20 %) {r['tracking_rms_last_20pct']:.4g}")
sys.exit(0 if r["completed"] and r["min_constraint_margin"] > 0 else 1)
