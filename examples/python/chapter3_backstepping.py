"""Chapter 3 from Python: the event-triggered adaptive backstepping scenario with
hysteresis compensation, run in process (concord.simulate), time series as numpy.

    python3 examples/python/chapter3_backstepping.py [--short]

Exits 1 unless the run completes and the output disagreement shrinks.
"""

import os
import sys

import concord

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
horizon = 2.0 if "--short" in sys.argv else 40.0
r = concord.simulate(os.path.join(ROOT, "problems", "data", "thesis_ch3.yaml"), set={"time.horizon_s": horizon})
print(f"{r['scenario']}: {horizon} s, output disagreement {r['initial_output_disagreement']:.4g} -> "
      f"{r['final_output_disagreement']:.4g}, {r['total_events']} events (update ratio {r['update_ratio']:.3g})")
print("series:", {name: sorted(cols)[:4] for name, cols in r.series.items()})
sys.exit(0 if r["completed"] and r["final_output_disagreement"] < r["initial_output_disagreement"] else 1)
