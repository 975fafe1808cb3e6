"""Ctrl-C during concord.simulate: SIGINT, sent to a Python process while the run is inside the
C++ loop (the GIL released), stops it at its next step; the process gets KeyboardInterrupt with
the partial result, the results folder says `interrupted` like `concord simulate` does, and
Python's own SIGINT handler is back afterwards."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from conftest import SOURCE_DIR

CH6 = os.path.join(SOURCE_DIR, "problems", "data", "ch6_swap_n10.yaml")

# A run far longer than the test waits (10⁶ steps of ten robots), interrupted after it started.
SCRIPT = r"""
import json, signal, sys
import concord
out, problem = sys.argv[1], sys.argv[2]
print("ready", flush=True)
try:
    concord.simulate(problem, set={"time.horizon_s": 10000.0}, out=out)
except KeyboardInterrupt as e:
    r = e.result
    print(json.dumps({"message": str(e), "status": r["status"], "t_reached_s": r["t_reached_s"],
                      "horizon_s": r["horizon_s"], "exit_code": r.exit_code,
                      "handler_restored": signal.getsignal(signal.SIGINT) is signal.default_int_handler}))
    sys.exit(3)
sys.exit(0)
"""


def test_sigint_stops_the_run_and_raises_keyboard_interrupt_with_the_partial_result():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "results")
        p = subprocess.Popen([sys.executable, "-c", SCRIPT, out, CH6], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ.copy())
        assert p.stdout.readline().strip() == "ready"
        time.sleep(2.0)  # import done; the run is in its loop
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=120)
        stopped_after = time.monotonic() - t0
        assert p.returncode == 3, stderr
        r = json.loads(stdout.strip().splitlines()[-1])
        assert r["status"] == "interrupted"
        assert r["exit_code"] == 1  # as `concord simulate` exits after SIGINT
        assert 0.0 < r["t_reached_s"] < r["horizon_s"] == 10000.0
        assert "interrupted at t = " in r["message"] and out in r["message"]
        assert r["handler_restored"]
        # The folder is written and says the same.
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        assert s["status"] == "interrupted"
        assert s["t_reached_s"] == r["t_reached_s"]
        assert stopped_after < 60.0  # stopped at a step, not at the horizon (10⁶ steps)
