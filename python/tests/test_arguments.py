"""Arguments at the door: arrays mapped without a copy where Eigen can use them, copied
otherwise; dtypes that do not convert exactly, wrong shapes, NaN/Inf and broken rules raise
TypeError/ValueError naming the argument and the rule; 10,000 random bad calls never crash."""

import os

import numpy as np
import pytest

import concord
from concord import _concord
from conftest import SOURCE_DIR

A2 = np.array([[0.0, 1.0], [0.0, 0.0]])
B2 = np.array([[0.0], [1.0]])
Q2 = np.eye(2)
R1 = np.eye(1)


def test_mapped_or_copied():
    f = np.asfortranarray(np.arange(6.0).reshape(2, 3))
    assert _concord._matrix_arg_is_mapped(f)  # column-major float64: in place
    assert _concord._matrix_arg_is_mapped(f[:, ::2])  # a column slice keeps an outer stride
    assert not _concord._matrix_arg_is_mapped(np.arange(6.0).reshape(2, 3))  # C order: copied
    assert not _concord._matrix_arg_is_mapped(f.astype(np.float32))  # another dtype: copied
    ro = np.asfortranarray(np.eye(3))
    ro.flags.writeable = False
    assert _concord._matrix_arg_is_mapped(ro)  # read-only is fine for an input that is only read
    swapped = np.asfortranarray(A2).astype(">f8")  # big-endian: copied into native order
    assert not _concord._matrix_arg_is_mapped(swapped)
    # Either way the numbers are the same.
    for a in (np.asfortranarray(A2), A2.copy(order="C"), A2.astype(np.float32), A2.astype(np.int32), A2.tolist(),
              swapped):
        np.testing.assert_allclose(concord.lqr(a, B2, Q2, R1)[0], [[1.0, np.sqrt(3.0)]], rtol=1e-14)


def test_exact_dtypes_are_accepted():
    for dt in (np.float16, np.float32, np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint32, np.uint64,
               np.longdouble):
        r = concord.riccati.care(A2.astype(dt), B2.astype(dt), Q2.astype(dt), R1.astype(dt))
        assert r.status == "solved", dt


@pytest.mark.parametrize("bad, match", [
    (np.array([[2**60 + 1, 0], [0, 1]], dtype=np.int64), "int64 with values that do not convert exactly"),
    (np.array([[1, 0], [0, 1]], dtype=complex), "complex"),
    (np.array([[True, False], [False, True]]), "booleans"),
    (np.array([["a", "b"], ["c", "d"]]), "dtype <U1"),
    (np.array([[object(), 1], [1, 1]], dtype=object), "dtype object"),
    (np.longdouble(1) + np.finfo(np.longdouble).eps * np.eye(2, dtype=np.longdouble), "longdouble|float128"),
])
def test_inexact_dtypes_are_type_errors(bad, match):
    with pytest.raises(TypeError, match=match) as e:
        concord.riccati.care(A2, B2, bad, R1)
    assert str(e.value).startswith("Q ")


@pytest.mark.parametrize("call, exc, match", [
    (lambda: concord.riccati.care(np.zeros((2, 3)), B2, Q2, R1), ValueError, r"A must be square \(n×n\), got 2×3"),
    (lambda: concord.riccati.care(A2, np.zeros((3, 1)), Q2, R1), ValueError, r"B must be 2×any, got 3×1"),
    (lambda: concord.riccati.care(A2, B2, np.eye(3), R1), ValueError, r"Q must be 2×2, got 3×3"),
    (lambda: concord.riccati.care(A2, B2, Q2, np.eye(2)), ValueError, r"R must be 1×1, got 2×2"),
    (lambda: concord.riccati.care(A2, B2, Q2, R1, S=np.zeros((1, 2))), ValueError, r"S must be 2×1, got 1×2"),
    (lambda: concord.riccati.care(A2, B2, Q2, R1, E=np.eye(3)), ValueError, r"E must be 2×2, got 3×3"),
    (lambda: concord.riccati.care([1.0, 2.0], B2, Q2, R1), ValueError, r"A must be a 2-D array \(a matrix\), got a 1-D"),
    (lambda: concord.riccati.care(A2, B2, [[1.0, np.nan], [0, 1]], R1), ValueError,
     r"Q must be finite \(no NaN or Inf\), got nan at \[0, 1\]"),
    (lambda: concord.riccati.care(A2, B2, Q2, [[np.inf]]), ValueError, r"R must be finite \(no NaN or Inf\), got inf"),
    (lambda: concord.riccati.care(A2, B2, Q2, [[-1.0]]), ValueError, r"R positive definite"),
    (lambda: concord.riccati.care(A2, B2, [[1.0, 2.0], [0.0, 1.0]], R1), ValueError, r"Q symmetric"),
    (lambda: concord.riccati.dare(A2, B2, Q2, [[-1.0]]), ValueError, r"R positive semidefinite"),
    (lambda: concord.riccati.care(None, B2, Q2, R1), TypeError, r"A must be an array of real numbers, got None"),
    (lambda: concord.riccati.care([[1, 2], [3]], B2, Q2, R1), ValueError, r"A must be a rectangular array"),
    (lambda: concord.lqr(A2, B2, Q2, "one"), TypeError, r"R must hold real numbers"),
    (lambda: concord.riccati.care(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((0, 0)), R1), ValueError,
     r"A must be at least 1×1"),
])
def test_bad_arguments_name_the_argument_and_the_rule(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


def test_ten_thousand_random_bad_calls_never_crash():
    rng = np.random.default_rng(2026)
    values = [None, "x", b"y", 1j, True, object(), [], [[]], [[1, 2], [3]], np.nan, np.inf, -1.0, 0, 1e308,
              np.zeros((0, 0)), np.zeros((2, 3)), np.zeros((3, 2)), np.full((2, 2), np.nan), np.eye(2) * -1,
              np.eye(2, dtype=complex), np.eye(2, dtype=bool), np.ones((2, 2, 2)), np.eye(2)[:, ::-1],
              np.array([[1, 2], [3, 4]], dtype=np.int64) * (2**62), A2, B2, Q2, R1, np.eye(3), {"a": 1},
              [1.0, 2.0], np.float32(2.5), np.zeros((2, 0)), np.zeros((4, 3)), np.zeros((2, 3))]
    f = concord.robotarium.create_single_integrator_barrier_certificate()
    z = concord.online.ZbfQpFilter([1.0, 1.0], [0.5, 0.5])
    data = os.path.join(SOURCE_DIR, "problems", "data")
    ch3 = concord.online.AdaptiveBacksteppingNetwork(os.path.join(data, "thesis_ch3.yaml"))
    ch4 = concord.online.RbfnnFaultTolerantNetwork(os.path.join(data, "thesis_ch4.yaml"))
    ch5 = concord.online.NussbaumMimoNetwork(os.path.join(data, "thesis_ch5_case2.yaml"))
    calls = [
        lambda a, b, c, d: concord.riccati.care(a, b, c, d),
        lambda a, b, c, d: concord.riccati.dare(a, b, c, d, S=c),
        lambda a, b, c, d: concord.lqr(a, b, c, d),
        lambda a, b, c, d: concord.dlqr(a, b, c, d),
        lambda a, b, c, d: f(a, b),
        lambda a, b, c, d: f(a, b, diagnostics=True),
        lambda a, b, c, d: z(a, b),
        lambda a, b, c, d: concord.robotarium.create_single_integrator_barrier_certificate(a, b, c),
        lambda a, b, c, d: concord.sdp.solve(c=a, F=b),
        lambda a, b, c, d: concord.online.ZbfQpFilter(a, b, safety_distance=c),
        lambda a, b, c, d: concord.gains.load(a),
        lambda a, b, c, d: concord.design.lqr_consensus(a, set=b),
        lambda a, b, c, d: ch3.evaluate(a, b, c),
        lambda a, b, c, d: ch3.step(a, b),
        lambda a, b, c, d: setattr(ch3, "controller_state", a),
        lambda a, b, c, d: ch4.evaluate(a, b, c, d),
        lambda a, b, c, d: ch4.step(a, b, c),
        lambda a, b, c, d: setattr(ch4, "estimates", a),
        lambda a, b, c, d: ch5.evaluate(a, b, c, d),
        lambda a, b, c, d: ch5.step(a, b, c),
        lambda a, b, c, d: ch5.messages(a, b),
        lambda a, b, c, d: concord.online.NussbaumMimoNetwork(a, set=b),
    ]
    outcomes = {"ok": 0, "TypeError": 0, "ValueError": 0}
    for k in range(10_000):
        call = calls[k % len(calls)]
        args = [values[i] for i in rng.integers(0, len(values), size=4)]
        try:
            call(*args)
            outcomes["ok"] += 1
        except (TypeError, ValueError) as e:
            outcomes[type(e).__name__ if type(e) in (TypeError, ValueError) else "ValueError"] += 1
            assert str(e)  # a message, always
    assert outcomes["TypeError"] > 0 and outcomes["ValueError"] > 0
    print(outcomes)


def test_long_solves_release_the_gil():
    # While an SDP solves in a thread, this thread keeps running Python: with the GIL held
    # it would stall for the whole solve.
    import os
    import threading
    import time
    from conftest import DATA_DIR
    path = os.path.join(DATA_DIR, "sdplib", "hinf1.dat-s")
    done = {}
    t = threading.Thread(target=lambda: done.setdefault("r", concord.sdp.solve(path)))
    start = time.perf_counter()
    t.start()
    stamps = [start]
    while t.is_alive():
        stamps.append(time.perf_counter())
    t.join()
    total = time.perf_counter() - start
    gaps = np.diff(stamps)
    assert done["r"].status in ("optimal", "inaccurate")
    assert total > 0.05, total  # a solve long enough to tell
    assert gaps.max() < 0.5 * total, (gaps.max(), total)
