#!/usr/bin/python3
"""CAREX 2.2 (cond(R) = 4e8): the relative residual ||Res(X)||_F / ||X||_F of
scipy's X and (optionally) Concord's X, both evaluated the same way: exactly,
in rational arithmetic (fractions.Fraction) on the binary values of the data
and of X, so that no evaluation rounding enters. Also prints the double
evaluation that reference_solver_runs.tsv used for scipy (numpy, solve(R, .)).

Usage: carex_2_2_exact_residual.py DATA_DIR/riccati/carex_2.2.json [CONCORD.json]
CONCORD.json: the output of `concord riccati carex_2.2.json --json`.

Recorded (/usr/bin/python3, python3-scipy 1.10.1, this machine):
  scipy   X: exact 6.175e-10, double evaluation 4.817e-10
  Concord X: exact 7.082e-13 (Concord's long-double figure: 4.1e-13)
"""
import json
import sys
from fractions import Fraction

import numpy as np
import scipy.linalg as sl


def exact(M):
    return [[Fraction(float(v)) for v in row] for row in np.atleast_2d(M)]


def mul(X, Y):
    return [[sum(X[i][k] * Y[k][j] for k in range(len(Y))) for j in range(len(Y[0]))] for i in range(len(X))]


def transpose(X):
    return [list(r) for r in zip(*X)]


def inverse2(M):
    (a, b), (c, d) = M
    det = a * d - b * c
    return [[d / det, -b / det], [-c / det, a / det]]


def fro(M):
    return float(sum(v * v for r in M for v in r)) ** 0.5


def exact_rel_residual(A, B, Q, R, X):
    A, B, Q, R, Xe = exact(A), exact(B), exact(Q), exact(R), exact(X)
    M = mul(Xe, B)
    AtX = mul(transpose(A), Xe)
    MK = mul(mul(M, inverse2(R)), transpose(M))
    res = [[AtX[i][j] + AtX[j][i] - MK[i][j] + Q[i][j] for j in range(2)] for i in range(2)]
    return fro(res) / fro(Xe)


def double_rel_residual(A, B, Q, R, X):
    M = X @ B
    res = A.T @ X + X @ A - M @ np.linalg.solve(R, M.T) + Q
    return np.linalg.norm(res) / np.linalg.norm(X)


def main():
    d = json.load(open(sys.argv[1]))
    A, B, Q, R = (np.array(d[k], dtype=float) for k in "ABQR")
    X = sl.solve_continuous_are(A, B, Q, R)
    print("scipy   X: exact %.3e, double evaluation %.3e" %
          (exact_rel_residual(A, B, Q, R, X), double_rel_residual(A, B, Q, R, X)))
    if len(sys.argv) > 2:
        c = json.load(open(sys.argv[2]))
        Xc = np.array(c["X"], dtype=float)
        print("Concord X: exact %.3e (Concord's own figure: %.3g)" % (exact_rel_residual(A, B, Q, R, Xc),
                                                                      c["rel_residual"]))


if __name__ == "__main__":
    main()
