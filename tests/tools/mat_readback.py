#!/usr/bin/python3
"""Reads Concord's MAT files back with scipy.io.loadmat, an independent reader,
and compares them with the JSON and CSV files the same commands write.

  mat_readback.py gains GAINS.json GAINS.mat INSPECT.json
      `concord design -o GAINS.mat` against `concord design -o GAINS.json`
      (docs/gains_format.md, "MAT files"): every field of the JSON file under
      its MAT name, no MAT variable that the doc does not name, and the graph
      (`L`, `L_eigenvalues`, Chapter 6's `b`) against `concord inspect --json`
      and numpy (eigenvalues to 1e-9 relative: inspect prints values below
      1e-12 of the largest as 0).
  mat_readback.py series CSV_DIR MAT_DIR
      `concord simulate --format mat` against the default CSV run
      (docs/results_format.md): every series file, its `t`, its values and its
      column names; the same files listed in summary.json.
  mat_readback.py dump FILE.mat
      prints the file as JSON: per variable its kind, shape and value
      (column-major; a non-finite number as the string "inf", "-inf", "nan").

Doubles compare exactly: the JSON numbers and the CSV text (17 significant
digits) both read back to the doubles that were written. Eigenvalues computed
here with numpy compare to 1e-9 relative. Exit status 0 when everything
matches, 1 with one line per difference, 2 on bad usage.
"""

import csv
import json
import math
import os
import re
import sys

import numpy as np
import scipy.io

EIG_TOL = 1e-9


def load(path):
    m = scipy.io.loadmat(path, squeeze_me=False, struct_as_record=True, chars_as_strings=True)
    return {k: v for k, v in m.items() if not k.startswith("__")}


def plain(v):
    """A loadmat value as Python: dict (struct), list (cell), str, or ndarray."""
    if isinstance(v, np.ndarray) and v.dtype.names is not None:
        if v.shape != (1, 1):
            raise ValueError("struct of shape %s, expected 1x1" % (v.shape,))
        rec = v[0, 0]
        return {name: plain(rec[name]) for name in v.dtype.names}
    if isinstance(v, np.ndarray) and v.dtype == object:
        if v.ndim != 2 or v.shape[0] != 1 and v.size > 0:
            raise ValueError("cell of shape %s, expected 1xk" % (v.shape,))
        return [plain(e) for e in v.ravel()]
    if isinstance(v, np.ndarray) and v.dtype.kind == "U":
        return "" if v.size == 0 else str(v.ravel()[0]) if v.size == 1 else "".join(v.ravel())
    return v


def same_double(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


class Comparison:
    def __init__(self):
        self.problems = []

    def fail(self, path, message):
        self.problems.append("%s: %s" % (path, message))

    def number(self, path, expected, got):
        if not isinstance(got, np.ndarray) or got.dtype.kind != "f" or got.shape != (1, 1):
            return self.fail(path, "expected a 1x1 double, got %s" % describe(got))
        if not same_double(float(expected), float(got[0, 0])):
            self.fail(path, "expected %r, got %r" % (expected, float(got[0, 0])))

    def logical(self, path, expected, got):
        if not isinstance(got, np.ndarray) or got.shape != (1, 1) or got.dtype.kind not in "ub":
            return self.fail(path, "expected a 1x1 logical, got %s" % describe(got))
        if bool(got[0, 0]) != expected:
            self.fail(path, "expected %r, got %r" % (expected, bool(got[0, 0])))

    def string(self, path, expected, got):
        if not isinstance(got, str):
            return self.fail(path, "expected a string, got %s" % describe(got))
        if got != expected:
            self.fail(path, "expected %r, got %r" % (expected, got))

    def array(self, path, expected, got):
        """expected: ndarray (float or complex) of the shape the MAT file must have."""
        if not isinstance(got, np.ndarray) or got.dtype.kind not in "fc":
            return self.fail(path, "expected a %s array, got %s" % (expected.shape, describe(got)))
        if got.shape != expected.shape and not (expected.size == 0 and got.size == 0):
            return self.fail(path, "expected shape %s, got %s" % (expected.shape, got.shape))
        if (expected.dtype.kind == "c") != (got.dtype.kind == "c"):
            return self.fail(path, "expected %s, got %s" % (expected.dtype, got.dtype))
        e, g = expected.ravel(order="F"), got.ravel(order="F")
        for i in range(e.size):
            if e.dtype.kind == "c":
                ok = same_double(e[i].real, g[i].real) and same_double(e[i].imag, g[i].imag)
            else:
                ok = same_double(float(e[i]), float(g[i]))
            if not ok:
                return self.fail(path, "entry %d (column-major): expected %r, got %r" % (i, e[i], g[i]))

    def null(self, path, got):
        """A JSON null: [] (an absent matrix) or NaN (a non-finite number)."""
        if isinstance(got, np.ndarray) and got.dtype.kind == "f" and (
                got.size == 0 or (got.shape == (1, 1) and math.isnan(got[0, 0]))):
            return
        self.fail(path, "expected [] or NaN for a JSON null, got %s" % describe(got))

    def value(self, path, expected, got):
        """A JSON value against its MAT counterpart (docs/gains_format.md, "MAT files")."""
        if expected is None:
            self.null(path, got)
        elif isinstance(expected, bool):
            self.logical(path, expected, got)
        elif isinstance(expected, (int, float)):
            self.number(path, expected, got)
        elif isinstance(expected, str):
            self.string(path, expected, got)
        elif isinstance(expected, dict):
            self.struct(path, expected, got)
        elif isinstance(expected, list):
            if expected and all(isinstance(e, dict) and set(e) == {"re", "im"} for e in expected):
                want = np.array([[complex(e["re"], e["im"])] for e in expected])
            elif expected and all(isinstance(e, list) for e in expected):
                want = np.array(expected, dtype=float)  # a matrix: rows
            elif all(isinstance(e, (int, float)) and not isinstance(e, bool) for e in expected):
                want = np.array(expected, dtype=float).reshape(len(expected), 1)  # a vector: a column
            else:
                return self.fail(path, "no MAT form for this JSON array")
            self.array(path, want, got)
        else:
            self.fail(path, "no MAT form for JSON %r" % (expected,))

    def struct(self, path, expected, got):
        if not isinstance(got, dict):
            return self.fail(path, "expected a struct, got %s" % describe(got))
        names = list(expected)
        if path.endswith("/margins") and "blocks" in expected:
            names = [n for n in names if n != "blocks"] + ["block_names", "blocks"]
        self.fields(path, names, got)
        for key, want in expected.items():
            if key not in got:
                continue
            if path.endswith("/margins") and key == "blocks":
                self.blocks(path, want, got)
            else:
                self.value(path + "/" + key, want, got[key])

    def blocks(self, path, expected, got):
        """certificate.margins.blocks: a JSON object of name → margin is
        block_names (a cell) + blocks (a column), the same pairs."""
        names, values = got.get("block_names"), got.get("blocks")
        if not isinstance(names, list) or sorted(names) != sorted(expected) or len(set(names)) != len(names):
            return self.fail(path + "/block_names", "expected %r, got %r" % (sorted(expected), names))
        want = np.array([[math.nan if expected[n] is None else expected[n]] for n in names], dtype=float)
        self.array(path + "/blocks", want.reshape(len(names), 1), values)

    def fields(self, path, expected_names, got):
        missing = [n for n in expected_names if n not in got]
        extra = [n for n in got if n not in expected_names]
        if missing:
            self.fail(path or "/", "missing in the MAT file: %s" % ", ".join(missing))
        if extra:
            self.fail(path or "/", "in the MAT file but not expected: %s" % ", ".join(extra))


def describe(v):
    if isinstance(v, np.ndarray):
        return "%s array of shape %s" % (v.dtype, v.shape)
    return type(v).__name__


def sorted_eigenvalues(values):
    return sorted((complex(v) for v in values), key=lambda z: (z.real, z.imag))


def eigenvalues_close(a, b):
    a, b = sorted_eigenvalues(a), sorted_eigenvalues(b)
    scale = max([1.0] + [abs(z) for z in a])
    return len(a) == len(b) and all(abs(x - y) <= EIG_TOL * scale for x, y in zip(a, b))


def compare_gains(json_path, mat_path, inspect_path):
    c = Comparison()
    with open(json_path, encoding="utf-8") as f:
        gains_json = json.load(f)
    with open(inspect_path, encoding="utf-8") as f:
        inspect = json.load(f)
    mat = {k: plain(v) for k, v in load(mat_path).items()}
    kind = gains_json.get("controller_kind")
    chapter6 = kind == "lqr_zbf_qp"

    # The names the doc gives: the header, the structs, the gains at the top
    # level, the graph; Chapter 6 adds P (= certificate.P) and b.
    expected = {}
    for key, value in gains_json.items():
        if key == "digest":
            continue  # the JSON file's own hash: not in the MAT file (docs/gains_format.md)
        if key == "gains":
            for g, v in value.items():
                expected[g] = ("/gains/" + g, v)
        else:
            expected[key] = ("/" + key, value)
    graph_names = ["L", "L_eigenvalues"] + (["P", "b"] if chapter6 else [])
    c.fields("", list(expected) + graph_names, mat)
    for name, (json_path_of, value) in expected.items():
        if name not in mat:
            continue
        if name == "provenance":
            # Two runs of `design`: the same provenance but the time of writing.
            value = dict(value)
            stamp = mat["provenance"].get("created_utc") if isinstance(mat["provenance"], dict) else None
            if not isinstance(stamp, str) or not re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", stamp):
                c.fail("/provenance/created_utc", "expected an ISO 8601 UTC time, got %r" % (stamp,))
            else:
                value["created_utc"] = stamp
        c.value(json_path_of, value, mat[name])

    # The graph, against `concord inspect --json` and numpy.
    n = gains_json["problem"]["num_agents"]
    L = mat.get("L")
    if not isinstance(L, np.ndarray) or L.shape != (n, n) or L.dtype.kind != "f":
        c.fail("L", "expected an %dx%d double matrix, got %s" % (n, n, describe(L)))
        return c.problems
    if np.max(np.abs(L.sum(axis=1))) > 1e-12 * max(1.0, np.max(np.abs(L))):
        c.fail("L", "rows do not sum to 0: %r" % (L.sum(axis=1),))
    off = L - np.diag(np.diag(L))
    if np.any(off > 0):
        c.fail("L", "a positive off-diagonal entry")
    directed = inspect["directed"]
    entries = int(np.count_nonzero(off))
    if entries != (1 if directed else 2) * inspect["edges"]:
        c.fail("L", "%d off-diagonal entries for %d %s edges" % (entries, inspect["edges"],
                                                                "directed" if directed else "undirected"))
    if not directed and not np.array_equal(L, L.T):
        c.fail("L", "not symmetric for an undirected graph")
    # inspect prints |x| < 1e-12 max|λ| as 0: the same eigenvalues to 1e-9.
    inspected = [complex(re_, im_) for re_, im_ in inspect["laplacian_eigenvalues"]]
    ev = mat.get("L_eigenvalues")
    if not isinstance(ev, np.ndarray) or ev.shape != (n, 1) or ev.dtype.kind != ("c" if directed else "f"):
        c.fail("L_eigenvalues", "expected an %dx1 %s vector, got %s" % (n, "complex" if directed else "double",
                                                                        describe(ev)))
    else:
        if list(ev.ravel()) != sorted_eigenvalues(ev.ravel()):
            c.fail("L_eigenvalues", "not sorted by real part, then imaginary part: %r" % (ev.ravel(),))
        if not eigenvalues_close(ev.ravel(), inspected):
            c.fail("L_eigenvalues", "not concord inspect's: %r vs %r" % (ev.ravel(), inspected))
        if not eigenvalues_close(ev.ravel(), np.linalg.eigvals(L)):
            c.fail("L_eigenvalues", "not the eigenvalues numpy computes for L: %r vs %r" %
                   (ev.ravel(), np.linalg.eigvals(L)))
    if chapter6:
        c.value("/certificate/P (MAT P)", gains_json["certificate"]["P"], mat.get("P"))
        b = mat.get("b")
        if not isinstance(b, np.ndarray) or b.shape != (n, 1):
            c.fail("b", "expected an %dx1 vector, got %s" % (n, describe(b)))
        else:
            pinned = [complex(e["re"], e["im"]) for e in gains_json["certificate"]["eigenvalues_L_plus_B"]]
            if not eigenvalues_close(np.linalg.eigvals(L + np.diag(b.ravel())), pinned):
                c.fail("b", "eig(L + diag(b)) is not the certificate's eigenvalues_L_plus_B")
            inspected_pinned = [complex(r, i) for r, i in inspect["pinned_laplacian_eigenvalues"]]
            if not eigenvalues_close(pinned, inspected_pinned):
                c.fail("b", "the certificate's eigenvalues_L_plus_B are not concord inspect's")
    else:
        nonzero = [z for z in np.linalg.eigvals(L) if abs(z) > 1e-9 * max(1.0, np.max(np.abs(L)))]
        for lam in gains_json["certificate"]["laplacian_eigenvalues"]:
            if not any(abs(lam - z) <= EIG_TOL * max(1.0, abs(lam)) for z in nonzero):
                c.fail("/certificate/laplacian_eigenvalues", "%r is no non-zero eigenvalue of L" % (lam,))
    return c.problems


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]], dtype=float).reshape(len(rows) - 1,
                                                                                             len(rows[0]))


def compare_series(csv_dir, mat_dir):
    c = Comparison()
    with open(os.path.join(csv_dir, "summary.json"), encoding="utf-8") as f:
        csv_files = json.load(f)["files"]
    with open(os.path.join(mat_dir, "summary.json"), encoding="utf-8") as f:
        mat_files = json.load(f)["files"]
    want_files = [f[:-4] + ".mat" if f.endswith(".csv") else f for f in csv_files]
    if mat_files != want_files:
        c.fail("summary.json files", "expected %r, got %r" % (want_files, mat_files))
    for f in os.listdir(mat_dir):
        if f.endswith(".csv"):
            c.fail(f, "a CSV file in the MAT results folder")
    series = [f[:-4] for f in csv_files if f.endswith(".csv")]
    if not series:
        c.fail(csv_dir, "no CSV series to compare")
    for name in series:
        path = os.path.join(mat_dir, name + ".mat")
        if not os.path.exists(path):
            c.fail(name + ".mat", "missing")
            continue
        header, table = read_csv(os.path.join(csv_dir, name + ".csv"))
        mat = {k: plain(v) for k, v in load(path).items()}
        c.fields(name + ".mat", ["t", name, "columns"], mat)
        if "t" in mat:
            c.array(name + ".mat t", table[:, :1], mat["t"])
        if name in mat:
            c.array(name + ".mat " + name, table[:, 1:], mat[name])
        if "columns" in mat and mat["columns"] != header[1:]:
            c.fail(name + ".mat columns", "expected %r, got %r" % (header[1:], mat["columns"]))
    return c.problems


def dump(path):
    def kind(v):
        if isinstance(v, dict):
            return {"kind": "struct", "fields": {k: kind(x) for k, x in v.items()}}
        if isinstance(v, list):
            return {"kind": "cell", "value": [kind(x) for x in v]}
        if isinstance(v, str):
            return {"kind": "char", "value": v}
        if v.dtype.kind == "c":
            return {"kind": "complex", "shape": list(v.shape),
                    "re": v.real.ravel(order="F").tolist(), "im": v.imag.ravel(order="F").tolist()}
        if v.dtype.kind in "uib":  # a logical reads as uint8
            return {"kind": str(v.dtype), "shape": list(v.shape), "value": [int(x) for x in v.ravel(order="F")]}
        return {"kind": str(v.dtype), "shape": list(v.shape),
                "value": [x if math.isfinite(x) else repr(x) for x in v.ravel(order="F").tolist()]}

    return {k: kind(plain(v)) for k, v in load(path).items()}


def main(argv):
    if len(argv) == 5 and argv[1] == "gains":
        problems = compare_gains(argv[2], argv[3], argv[4])
    elif len(argv) == 4 and argv[1] == "series":
        problems = compare_series(argv[2], argv[3])
    elif len(argv) == 3 and argv[1] == "dump":
        print(json.dumps(dump(argv[2]), ensure_ascii=False))
        return 0
    else:
        sys.stderr.write(__doc__)
        return 2
    for p in problems:
        print(p)
    if not problems:
        print("ok: every field matches")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
