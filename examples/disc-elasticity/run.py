#!/usr/bin/python3
"""The granite disc's elastic constants against its grain-boundary moduli.

Runs the main job's disc (params/shpb-granite-test1.prm), plain and made unbreakable,
for several intergranular (IG) bond and linear moduli, and reads E and nu
from the centre gauge SG1: the loading in equilibrium is fitted to the static
disc solution, eps_yy = (p + nu q) sigma_t / E and eps_xx = -(q + nu p)
sigma_t / E, p and q the gauge circle's mean stresses of the point-load
solution (1 and 3 for a small gauge at the centre; summary keys
specimen.elastic_modulus_Pa, specimen.poisson_ratio). Three more gauges, off
the centre, measure the same E under other stress states: their spread is
the check.
The paper calibrated its micro-parameters to E = 42.3 GPa and nu = 0.21.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--moduli 0.2e9,5e9,...] [--report-only]

Writes FOLDER/elasticity.md and FOLDER/elasticity.csv.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import find_kolsky  # noqa: E402
MAIN_JOB = os.path.join(HERE, '../../params/shpb-granite-test1.prm')
UNBREAKABLE = ['Minerals/Tensile strengths=1e12, 1e12, 1e12, 1e12', 'Minerals/Cohesions=1e12, 1e12, 1e12, 1e12',
               'Intergranular/Tensile strength=1e12', 'Intergranular/Cohesion=1e12', 'Pulse/Amplitude=40e6',
               # The plain disc the point-load solution describes (the main job flattens it).
               'Specimen source/Flattening angle=0',
               # Gauges of 6 mm radius hold about 120 grains; a 2 mm one (the main job's) holds about 13 and
               # reads the local minerals more. Four places, four stress states.
               'Gauges/Specimen gauge positions=0, 0.0125, -0.0125, 0.004', 'Gauges/Specimen gauge radius=6e-3']


def loading(modulus):
    """A soft disc needs a slower ramp to reach equilibrium: a load crosses the
    0.2 GPa disc in about 60 us, so its ramp is 500 us long. The stiffer discs
    take 200 us: over a 100 us ramp the plain disc's two faces carried forces
    within 5 % of each other at only 4 samples, too few for a fit; over 200 us
    at 25 (IG moduli of 10 GPa)."""
    if modulus < 1e9:
        return ['Pulse/Rise=500e-6', 'Integration/Specimen time=450e-6']
    return ['Pulse/Rise=200e-6', 'Integration/Specimen time=260e-6']


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=os.path.join(HERE, 'output'))
    ap.add_argument('--moduli', default='0.2e9,10e9,16e9,20e9')
    ap.add_argument('--report-only', action='store_true')
    args = ap.parse_args()
    try:
        moduli = [float(m) for m in args.moduli.split(',') if m]
    except ValueError:
        sys.exit('run.py: --moduli: expected comma-separated moduli in Pa, e.g. 0.2e9,5e9')
    kolsky = None if args.report_only else find_kolsky(args.kolsky)
    rows = []
    for m in moduli:
        folder = os.path.join(args.out, 'runs', 'ig_%g' % m)
        if kolsky:
            sets = UNBREAKABLE + loading(m) + ['Intergranular/Linear modulus=%g' % m,
                                               'Intergranular/Bond modulus=%g' % m, 'Output/Folder=' + folder]
            cmd = [kolsky, MAIN_JOB] + [a for s in sets for a in ('--set', s)]
            print('run.py: ' + ' '.join(cmd), flush=True)
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(folder, 'summary.json')) as f:
            s = json.load(f)
        sg1 = s['specimen_gauges']['SG1']
        others = [g.get('elastic_modulus_Pa') for g in s['specimen_gauges'].values() if 'elastic_modulus_Pa' in g]
        rows.append({'ig_modulus_GPa': m / 1e9, 'E_GPa': sg1.get('elastic_modulus_Pa', float('nan')) / 1e9,
                     'E_all_gauges_GPa': ' / '.join('%.1f' % (e / 1e9) for e in others),
                     'nu': sg1.get('poisson_ratio', float('nan')), 'samples': sg1.get('elastic_fit_samples', 0),
                     'fit_rms': sg1.get('elastic_fit_relative_rms', float('nan')),
                     'note': sg1.get('elastic_fit', '')})
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'elasticity.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(args.out, 'elasticity.md'), 'w') as f:
        f.write('| IG moduli [GPa] | disc E, SG1 [GPa] | disc nu, SG1 | E of SG1-SG4 [GPa] | samples in equilibrium | fit rms |\n'
                '|---|---|---|---|---|---|\n')
        for r in rows:
            f.write('| %g | %.1f | %.2f | %s | %d | %.3f |\n' % (r['ig_modulus_GPa'], r['E_GPa'], r['nu'],
                                                                 r['E_all_gauges_GPa'], r['samples'], r['fit_rms']))
        f.write('| paper (granite) | 42.3 | 0.21 | | | |\n')
    print(open(os.path.join(args.out, 'elasticity.md')).read())


if __name__ == '__main__':
    main()
