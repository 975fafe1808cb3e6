"""Chapter 5 from Python: Nussbaum/UCD constrained MIMO consensus (case 1), run in process.

    python3 examples/python/chapter5_nussbaum.py [--short]

--short runs 0.5 s (the start is violent and the 1 ms output step is fine).
Exits 1 unless the run completes with the constraints kept (margin > 0).
"""

import os
import sys

import concord

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
horizon = 0.5 if "--short" in sys.argv else 30.0
r = concord.simulate(os.path.join(ROOT, "problems", "data", "thesis_ch5_case1.yaml"),
                     set={"time.horizon_s": horizon})
print(f"{r['scenario']}: {horizon} s, min constraint margin {r['min_constraint_margin']:.4g}, "
      f"max |u| {r['max_abs_input']:.4g}, {r['steps']} steps")
sys.exit(0 if r["completed"] and r["min_constraint_margin"] > 0 else 1)
