#!/usr/bin/python3
"""cvxopt's solvers.qp on QPs exported in MMQP-text v1 (tests/data/README.md).

Usage: qp_cvxopt.py [--tight] FILE.qp ...
Prints one line per file: name, status, objective, wall time of solvers.qp (s,
median of `repeat` runs for small problems), iterations, max violation.
Default tolerances are cvxopt's (abstol 1e-7, reltol 1e-6, feastol 1e-7);
--tight uses abstol 1e-10, reltol 1e-9, feastol 1e-10.
"""
import sys, time, math
from cvxopt import matrix, spmatrix, solvers

def read(path):
    lines = [l for l in open(path) if l.strip() and not l.startswith('#')]
    k = 0; sec = {}
    while k < len(lines):
        t = lines[k].split(); key = t[0]
        if key in ('n', 'm'):
            sec[key] = int(t[1]); k += 1; continue
        if key == 'r':
            sec[key] = float(t[1]); k += 1; continue
        c = int(t[1]); sec[key] = [l.split() for l in lines[k + 1:k + 1 + c]]; k += 1 + c
    return sec

def build(sec):
    n, m = sec['n'], sec['m']
    I, J, V = [], [], []
    for i, j, v in sec['P']:
        i, j, v = int(i), int(j), float(v)
        I.append(i); J.append(j); V.append(v)
        if i != j:
            I.append(j); J.append(i); V.append(v)
    P = spmatrix(V, I, J, (n, n))
    q = matrix([float(x[0]) for x in sec['q']])
    rows = [[] for _ in range(m)]
    for i, j, v in sec['A']:
        rows[int(i)].append((int(j), float(v)))
    l = [float(x[0]) for x in sec['l']]; u = [float(x[0]) for x in sec['u']]
    GI, GJ, GV, h, AI, AJ, AV, b = [], [], [], [], [], [], [], []
    g = e = 0
    for i in range(m):
        if l[i] == u[i]:
            for j, v in rows[i]: AI.append(e); AJ.append(j); AV.append(v)
            b.append(u[i]); e += 1; continue
        if math.isfinite(u[i]):
            for j, v in rows[i]: GI.append(g); GJ.append(j); GV.append(v)
            h.append(u[i]); g += 1
        if math.isfinite(l[i]):
            for j, v in rows[i]: GI.append(g); GJ.append(j); GV.append(-v)
            h.append(-l[i]); g += 1
    G = spmatrix(GV, GI, GJ, (g, n)); h = matrix(h, (g, 1))
    if e:
        A = spmatrix(AV, AI, AJ, (e, n)); b = matrix(b, (e, 1))
    else:
        A = None; b = None
    return P, q, G, h, A, b, sec.get('r', 0.0), rows, l, u

def main():
    args = sys.argv[1:]
    tight = '--tight' in args
    files = [a for a in args if not a.startswith('--')]
    solvers.options['show_progress'] = False
    if tight:
        solvers.options.update({'abstol': 1e-10, 'reltol': 1e-9, 'feastol': 1e-10})
    for f in files:
        P, q, G, h, A, b, r, rows, l, u = build(read(f))
        times = []
        reps = 1
        while True:
            t0 = time.perf_counter()
            sol = solvers.qp(P, q, G, h, A, b) if A is not None else solvers.qp(P, q, G, h)
            times.append(time.perf_counter() - t0)
            if sum(times) > 0.2 or len(times) >= 50:
                break
        times.sort()
        x = sol['x']
        obj = sol['primal objective'] + r if sol['primal objective'] is not None else float('nan')
        viol = 0.0
        for i, row in enumerate(rows):
            ax = sum(v * x[j] for j, v in row)
            viol = max(viol, l[i] - ax, ax - u[i])
        print('%s %s %.12e %.6e %d %.3e' % (f.split('/')[-1], sol['status'].replace(' ', '_'), obj,
                                           times[len(times) // 2], sol['iterations'], viol))
        sys.stdout.flush()

if __name__ == '__main__':
    main()
