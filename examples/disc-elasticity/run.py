#!/usr/bin/python3
"""The granite's elastic constants against its grain-boundary moduli.

For each intergranular (IG) bond and linear modulus, made unbreakable:
- the block of params/uniaxial-granite-static.prm in uniaxial compression,
  the test the paper calibrated E and nu against: its gauges in the block's
  uniform middle give E and nu directly (summary keys specimen_gauges.SGk.*);
- the main job's disc (params/shpb-granite-test1.prm), plain, between the
  bars: its gauges are fitted to the static point-load solution, eps_yy =
  (p + nu q) sigma_t / E and eps_xx = -(q + nu p) sigma_t / E (p = 1, q = 3 at
  the centre). Three more gauges, off the centre, see other stress states.
The two are the same material measured two ways. The paper calibrated its
micro-parameters to E = 42.3 GPa and nu = 0.21.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--moduli 10e9,16e9,...] [--report-only]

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
BLOCK = os.path.join(HERE, '../../params/uniaxial-granite-static.prm')
UNBREAKABLE = ['Minerals/Tensile strengths=1e12, 1e12, 1e12, 1e12', 'Minerals/Cohesions=1e12, 1e12, 1e12, 1e12',
               'Intergranular/Tensile strength=1e12', 'Intergranular/Cohesion=1e12']
# The block is loaded to about 50 MPa in 150 us, some 12 P-wave transits of its length.
BLOCK_SETS = ['Integration/Maximum time=150e-6']
DISC_SETS = ['Pulse/Amplitude=40e6',
             # The plain disc the point-load solution describes (the main job flattens it).
             'Specimen source/Flattening angle=0',
             # Gauges of 6 mm radius hold about 120 grains; a 2 mm one (the main job's) holds about 13 and
             # reads the local minerals more. Four places, four stress states.
             'Gauges/Specimen gauge positions=0, 0.0125, -0.0125, 0.004', 'Gauges/Specimen gauge radius=6e-3']


def disc_loading(modulus):
    """A soft disc needs a slower ramp to reach equilibrium: a load crosses the
    0.2 GPa disc in about 60 us, so its ramp is 500 us long. The stiffer discs
    take 200 us: over a 100 us ramp the plain disc's two faces carry forces
    within 5 % of each other at only 4 samples, too few for a fit; over 200 us
    at 25 (IG moduli of 10 GPa)."""
    if modulus < 1e9:
        return ['Pulse/Rise=500e-6', 'Integration/Specimen time=450e-6']
    return ['Pulse/Rise=200e-6', 'Integration/Specimen time=260e-6']


def gauges(summary):
    g = summary['specimen_gauges']  # SG1, SG2, ... and, when the run warns, 'warning'
    return [g[k] for k in sorted((k for k in g if k.startswith('SG')), key=lambda k: int(k[2:]))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=os.path.join(HERE, 'output'))
    ap.add_argument('--moduli', default='8.5e9,9e9,10e9,15e9,30e9')
    ap.add_argument('--report-only', action='store_true')
    args = ap.parse_args()
    try:
        moduli = [float(m) for m in args.moduli.split(',') if m]
    except ValueError:
        sys.exit('run.py: --moduli: expected comma-separated moduli in Pa, e.g. 10e9,30e9')
    kolsky = None if args.report_only else find_kolsky(args.kolsky)
    rows = []
    for m in moduli:
        summaries = {}
        for name, prm, sets in (('block', BLOCK, BLOCK_SETS), ('disc', MAIN_JOB, DISC_SETS + disc_loading(m))):
            folder = os.path.join(args.out, 'runs', '%s_ig_%g' % (name, m))
            if kolsky:
                all_sets = UNBREAKABLE + sets + ['Intergranular/Linear modulus=%g' % m,
                                                 'Intergranular/Bond modulus=%g' % m, 'Output/Folder=' + folder]
                cmd = [kolsky, prm] + [a for s in all_sets for a in ('--set', s)]
                print('run.py: ' + ' '.join(cmd), flush=True)
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(folder, 'summary.json')) as f:
                summaries[name] = json.load(f)
        block, disc = gauges(summaries['block']), gauges(summaries['disc'])
        block_e = [g['elastic_modulus_Pa'] / 1e9 for g in block if 'elastic_modulus_Pa' in g]
        disc_e = [g['elastic_modulus_Pa'] / 1e9 for g in disc if 'elastic_modulus_Pa' in g]
        rows.append({'ig_modulus_GPa': m / 1e9,
                     'block_E_GPa': ' / '.join('%.1f' % e for e in block_e),
                     'block_mean_E_GPa': sum(block_e) / len(block_e) if block_e else float('nan'),
                     'block_nu': block[0].get('poisson_ratio', float('nan')),
                     'block_samples': block[0].get('elastic_fit_samples', 0),
                     'disc_E_GPa': ' / '.join('%.1f' % e for e in disc_e),
                     'disc_nu_SG1': disc[0].get('poisson_ratio', float('nan')),
                     'disc_samples': disc[0].get('elastic_fit_samples', 0)})
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'elasticity.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(args.out, 'elasticity.md'), 'w') as f:
        f.write('| IG moduli [GPa] | block E, SG1-SG3 [GPa] | block mean E [GPa] | block nu | samples '
                '| plain disc E, SG1-SG4 [GPa] | disc nu, SG1 | samples |\n|---|---|---|---|---|---|---|---|\n')
        for r in rows:
            f.write('| %g | %s | %.1f | %.2f | %d | %s | %.2f | %d |\n' % (
                r['ig_modulus_GPa'], r['block_E_GPa'], r['block_mean_E_GPa'], r['block_nu'], r['block_samples'],
                r['disc_E_GPa'], r['disc_nu_SG1'], r['disc_samples']))
        f.write('| paper (granite) | | 42.3 | 0.21 | | | | |\n')
    print(open(os.path.join(args.out, 'elasticity.md')).read())


if __name__ == '__main__':
    main()
