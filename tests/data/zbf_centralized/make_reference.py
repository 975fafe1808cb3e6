#!/usr/bin/python3
"""Reference solutions of the committed centralized ZBF-QP scenes.

The scenes (*.qp, MMQP-text v1, tests/data/README.md) are the centralized
ZBF-QP (6.19)-(6.21) of the benchmark scene (bench/zbf_bench_scene.h) at
step 0 and step 10, written by

    build/bench_qp_centralized 10 40 100 --steps 10 --no-cvxopt \
        --export-dir tests/data/zbf_centralized

(a build with -DCONCORD_BUILD_BENCH=ON). This script solves each with
cvxopt's solvers.qp (Debian python3-cvxopt) at tight tolerances and writes
reference.tsv (one row per scene) and <scene>.x (the solution, one value per
line, 17 significant digits). The reader of the MMQP files is the
benchmarks' (bench/qp_cvxopt.py), so the format has one Python reader.

Usage: /usr/bin/python3 tests/data/zbf_centralized/make_reference.py
"""
import glob
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', '..', '..', 'bench'))
import cvxopt  # noqa: E402
from cvxopt import solvers  # noqa: E402
from qp_cvxopt import build, read  # noqa: E402

TOL = {'abstol': 1e-11, 'reltol': 1e-10, 'feastol': 1e-11, 'maxiters': 200}


def main():
    solvers.options['show_progress'] = False
    solvers.options.update(TOL)
    out = ['# scene\tstatus\titerations\tobjective\tmax_violation\tgap\t'
           'source: cvxopt %s solvers.qp, abstol %g reltol %g feastol %g' %
           (cvxopt.__version__, TOL['abstol'], TOL['reltol'], TOL['feastol'])]
    for path in sorted(glob.glob(os.path.join(here, '*.qp'))):
        name = os.path.basename(path)[:-3]
        P, q, G, h, A, b, r, rows, l, u = build(read(path))
        sol = solvers.qp(P, q, G, h, A, b) if A is not None else solvers.qp(P, q, G, h)
        x = sol['x']
        viol = 0.0
        for i, row in enumerate(rows):
            ax = sum(v * x[j] for j, v in row)
            viol = max(viol, l[i] - ax, ax - u[i])
        obj = sol['primal objective'] + r
        out.append('%s\t%s\t%d\t%.17g\t%.3e\t%.3e' % (name, sol['status'].replace(' ', '_'),
                                                     sol['iterations'], obj, viol, sol['gap']))
        with open(os.path.join(here, name + '.x'), 'w') as f:
            f.write(''.join('%.17g\n' % v for v in x))
    with open(os.path.join(here, 'reference.tsv'), 'w') as f:
        f.write('\n'.join(out) + '\n')


if __name__ == '__main__':
    main()
