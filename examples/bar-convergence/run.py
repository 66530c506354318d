#!/usr/bin/python3
"""Sweeps element size and order for every bar model and writes the error
against run time.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--quick]

Each case runs `kolsky bar-convergence.prm --set Bar/Model=... --set
Bar/Element size=... --set Bar/Element order=...`; the gauge error is the
scene's own comparison with the theory of the model (d'Alembert, Rayleigh-Lamb
plane stress, Pochhammer-Chree). Writes FOLDER/convergence.csv,
FOLDER/convergence.md and FOLDER/convergence.png.
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import find_kolsky, pyplot  # noqa: E402

SWEEP = {
    'fem1d': {1: [10e-3, 5e-3, 2.5e-3, 1.25e-3], 2: [20e-3, 10e-3, 5e-3, 2.5e-3], 4: [40e-3, 20e-3, 10e-3]},
    'fem2d': {1: [6.25e-3, 3.125e-3], 2: [12.5e-3, 6.25e-3], 4: [25e-3, 12.5e-3]},
    'axisymmetric': {1: [6.25e-3, 3.125e-3], 2: [12.5e-3, 6.25e-3], 4: [25e-3, 12.5e-3]},
}


def run_case(kolsky, out, model, h, p):
    folder = os.path.join(out, 'runs', '%s_p%d_h%g' % (model, p, h))
    command = [kolsky, os.path.join(HERE, 'bar-convergence.prm'),
               '--set', 'Output/Folder=' + folder,
               '--set', 'Bar/Model=' + model,
               '--set', 'Bar/Element size=%g' % h,
               '--set', 'Bar/Element order=%d' % p]
    if model == 'fem2d':
        command += ['--set', 'Bar/Cross section=strip', '--set', 'Bar/Thickness=0.015']
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit('run.py: %s failed:\n%s%s' % (' '.join(command), result.stdout, result.stderr))
    with open(os.path.join(folder, 'summary.json')) as f:
        s = json.load(f)
    g = s['gauge']['A']
    return {'model': model, 'h': h, 'p': p, 'dofs': s['dofs'], 'dt': s['dt_s'], 'steps': s['steps'],
            'wall': s['wall_seconds'], 'l2': g['rel_l2_error_vs_model_theory'],
            'peak': g['peak_error_vs_model_theory'], 'arrival': g['arrival_time_error_s'],
            'l2_1d': g['rel_l2_error_vs_1d_theory']}


def rates(rows):
    """Observed order log(e1/e2)/log(h1/h2) between successive sizes of one (model, p)."""
    out = {}
    for r in rows:
        out.setdefault((r['model'], r['p']), []).append(r)
    result = {}
    for key, rs in out.items():
        rs.sort(key=lambda r: -r['h'])
        result[key] = [math.log(a['l2'] / b['l2']) / math.log(a['h'] / b['h'])
                       for a, b in zip(rs, rs[1:]) if a['l2'] > 0 and b['l2'] > 0]
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=os.path.join(HERE, 'output'))
    ap.add_argument('--quick', action='store_true', help='two sizes per case only')
    args = ap.parse_args()
    kolsky = find_kolsky(args.kolsky)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for model, orders in SWEEP.items():
        for p, sizes in orders.items():
            for h in (sizes[:2] if args.quick else sizes):
                r = run_case(kolsky, args.out, model, h, p)
                rows.append(r)
                print('%-12s p=%d h=%-8g dofs=%-7d steps=%-5d wall=%7.2f s  L2=%.3e' %
                      (model, p, h, r['dofs'], r['steps'], r['wall'], r['l2']), flush=True)
    order = rates(rows)

    header = ['model', 'h_m', 'p', 'dofs', 'dt_s', 'steps', 'wall_s', 'rel_l2_error', 'peak_error',
              'arrival_time_error_s', 'rel_l2_error_vs_1d_theory']
    with open(os.path.join(args.out, 'convergence.csv'), 'w') as f:
        f.write(','.join(header) + '\n')
        for r in rows:
            f.write('%s,%g,%d,%d,%.4e,%d,%.3f,%.4e,%.4e,%.3e,%.4e\n' % (
                r['model'], r['h'], r['p'], r['dofs'], r['dt'], r['steps'], r['wall'], r['l2'],
                r['peak'], r['arrival'], r['l2_1d']))
    with open(os.path.join(args.out, 'convergence.md'), 'w') as f:
        f.write('| model | h [mm] | p | dofs | dt [s] | steps | wall [s] | rel. L2 error | peak error | '
                'arrival error [s] | rel. L2 vs 1D theory |\n')
        f.write('|---|---|---|---|---|---|---|---|---|---|---|\n')
        for r in rows:
            f.write('| %s | %g | %d | %d | %.3e | %d | %.2f | %.2e | %.2e | %.1e | %.2e |\n' % (
                r['model'], r['h'] * 1e3, r['p'], r['dofs'], r['dt'], r['steps'], r['wall'], r['l2'],
                r['peak'], r['arrival'], r['l2_1d']))
        f.write('\nObserved orders in h (successive halvings, rel. L2 error):\n\n')
        for (model, p), rs in sorted(order.items()):
            f.write('- %s p=%d: %s\n' % (model, p, ', '.join('%.2f' % x for x in rs)))
    plt = pyplot()
    if plt is None:
        return 0
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    markers = {'fem1d': 'o', 'fem2d': 's', 'axisymmetric': '^'}
    for (model, p) in sorted({(r['model'], r['p']) for r in rows}):
        rs = sorted([r for r in rows if r['model'] == model and r['p'] == p], key=lambda r: -r['h'])
        rate = order.get((model, p), [])
        label = '%s p=%d (order %s)' % (model, p, '/'.join('%.1f' % x for x in rate) or '-')
        ax.loglog([r['wall'] for r in rs], [r['l2'] for r in rs], marker=markers[model], label=label)
    ax.set_xlabel('wall time [s]')
    ax.set_ylabel('relative L2 error of gauge strain vs model theory')
    ax.set_title('FEM bars: error against run time (0.75 m steel bar, 40 us half-sine)')
    ax.grid(True, which='both', alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'convergence.png'), dpi=120)
    print('wrote', os.path.join(args.out, 'convergence.md'), 'and convergence.png')
    return 0


if __name__ == '__main__':
    sys.exit(main())
