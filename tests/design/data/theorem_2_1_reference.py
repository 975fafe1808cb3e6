#!/usr/bin/python3
"""Independent reference for LMI (2.19) of Theorem 2.1 (thesis Section 2.4 data).

Builds (2.19) for lambda in {1, 4} with common variables directly from the
printed block matrix (numpy only, no Concord code), writes it in SDPA sparse
format and solves it with CSDP (/usr/bin/csdp, Debian package coinor-csdp).
Variables: Pt, Qt, Rt, Zt, Psit (symmetric 2x2, each >= 0), F (1x2), g = gamma^2.
Objective: minimise g. Choices (docs/thesis_notes.md): A as printed in
(2.31), D = [0.05; 0.09], M = (B^T B)^-1 B^T, Dt = (I - B M) D.
The LMI blocks are imposed non-strictly (-Phi >= 0): the infimum of gamma.

Usage: theorem_2_1_reference.py [epsilon] [tau_M]   (defaults 0 and 0.5)
Prints: epsilon tau_M gamma2 gamma csdp_status
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

A = np.array([[-0.91, 0.65], [0.0, -0.73]])
Ad = np.array([[0.0, 0.0], [0.1, 0.06]])
B = np.array([[0.0], [0.12]])
D = np.array([[0.05], [0.09]])
M = np.linalg.solve(B.T @ B, B.T)
Dt = (np.eye(2) - B @ M) @ D
LAMBDAS = [1.0, 4.0]
n, m, p = 2, 1, 1

# scalar unknowns: 5 symmetric 2x2 (3 each), F (2), g (1)
SYM = ["Pt", "Qt", "Rt", "Zt", "Psit"]
NVAR = 3 * len(SYM) + n * m + 1


def unpack(y):
    v = {}
    k = 0
    for name in SYM:
        a, b, c = y[k:k + 3]
        v[name] = np.array([[a, b], [b, c]])
        k += 3
    v["F"] = y[k:k + n * m].reshape((m, n), order="F")
    k += n * m
    v["g"] = y[k]
    return v


def phi(v, lam, eps, tau):
    """Phi~ of (2.19) (to be <= 0)."""
    Pt, Qt, Rt, Zt, Psit, F, g = (v[s] for s in ["Pt", "Qt", "Rt", "Zt", "Psit", "F", "g"])
    Z2 = np.zeros((n, n))
    Y11 = -Pt + Qt + Rt - Zt + eps * Psit
    Y22 = -Qt - 2 * Zt
    Y33 = -Zt - Rt
    Y44 = -Psit
    c7 = Pt @ A.T - lam * F.T @ B.T
    c8 = c7 - Pt
    sizes = [n, n, n, n, p, n, n, n]
    off = np.cumsum([0] + sizes)
    T = np.zeros((off[-1], off[-1]))

    def put(i, j, blk):
        T[off[i]:off[i + 1], off[j]:off[j + 1]] = blk
        if i != j:
            T[off[j]:off[j + 1], off[i]:off[i + 1]] = blk.T

    put(0, 0, Y11); put(0, 1, Zt); put(0, 5, Pt); put(0, 6, c7); put(0, 7, c8)
    put(1, 1, Y22); put(1, 2, Zt); put(1, 6, Pt @ Ad.T); put(1, 7, Pt @ Ad.T)
    put(2, 2, Y33)
    put(3, 3, Y44); put(3, 6, lam * F.T @ B.T); put(3, 7, lam * F.T @ B.T)
    put(4, 4, -g * np.eye(p)); put(4, 6, Dt.T); put(4, 7, Dt.T)
    put(5, 5, -np.eye(n))
    put(6, 6, -Pt)
    put(7, 7, (Zt - 2 * Pt) / tau ** 2)
    _ = Z2
    return T


def blocks(y, eps, tau):
    """All constraint blocks G_b(y) >= 0."""
    v = unpack(y)
    out = [-phi(v, lam, eps, tau) for lam in LAMBDAS]
    out += [v[s] for s in SYM]
    return out


def write_sdpa(path, eps, tau):
    zero = np.zeros(NVAR)
    G0 = blocks(zero, eps, tau)
    sizes = [b.shape[0] for b in G0]
    c = np.zeros(NVAR)
    c[-1] = 1.0
    with open(path, "w") as f:
        f.write('"LMI (2.19), Section 2.4 data, eps=%g tau_M=%g\n' % (eps, tau))
        f.write("%d\n%d\n%s\n" % (NVAR, len(sizes), " ".join(str(s) for s in sizes)))
        f.write(" ".join("%.17g" % x for x in c) + "\n")
        # F(y) = sum y_i F_i - F_0 = G(y):  F_0 = -G(0), F_i = G(e_i) - G(0)
        for k in range(NVAR + 1):
            if k == 0:
                mats = [-b for b in G0]
            else:
                e = np.zeros(NVAR)
                e[k - 1] = 1.0
                mats = [b1 - b0 for b1, b0 in zip(blocks(e, eps, tau), G0)]
            for bi, Mk in enumerate(mats):
                for i in range(Mk.shape[0]):
                    for j in range(i, Mk.shape[0]):
                        if Mk[i, j] != 0.0:
                            f.write("%d %d %d %d %.17g\n" % (k, bi + 1, i + 1, j + 1, Mk[i, j]))


def main():
    eps = float(sys.argv[1]) if len(sys.argv) > 1 else 0.0
    tau = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
    d = tempfile.mkdtemp()
    prob = os.path.join(d, "p.dat-s")
    sol = os.path.join(d, "p.sol")
    write_sdpa(prob, eps, tau)
    r = subprocess.run(["csdp", prob, sol], capture_output=True, text=True)
    # CSDP prints "Primal objective value: ..." (objective of its max problem
    # = -(our min) ) and "Dual objective value: ..." = c^T y of our problem.
    dual = None
    for line in r.stdout.splitlines():
        if line.startswith("Dual objective value"):
            dual = float(line.split(":")[1])
    status = r.returncode
    print("%g %g %.10g %.10g %d" % (eps, tau, dual, np.sqrt(dual) if dual is not None and dual > 0 else float("nan"), status))
    if len(sys.argv) > 3:
        os.replace(prob, sys.argv[3])


if __name__ == "__main__":
    main()
