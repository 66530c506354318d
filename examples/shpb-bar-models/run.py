#!/usr/bin/python3
"""The paper's Test 1 with each bar model: the same disc, seed, pulse and
gauges between particle bars (the paper's own, params/shpb-granite-test1-particle-bars.prm)
and between FE bars of the strip cross-section (fem1d, fem2d), the round
axisymmetric bar, and the particle bars' compressive twin (fem1d of the
particle bars' 420 GPa), with the main job (fem1d, round) for reference.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--cases a,b,...] [--threads N]
                               [--report-only]

Writes FOLDER/bar-models.md (the table, with the differences from the
particle-bar row and the cost ratios), FOLDER/bar-models.csv and
FOLDER/faces.png (the faces' own stress of every case). --report-only
rebuilds the report from runs already in FOLDER/runs.
"""
import argparse
import csv
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import find_kolsky, pyplot, run_kolsky  # noqa: E402
PARAMS = os.path.join(HERE, '../../params')
FE_JOB = os.path.join(PARAMS, 'shpb-granite-test1.prm')
PARTICLE_JOB = os.path.join(PARAMS, 'shpb-granite-test1-particle-bars.prm')
DISC_DIAMETER, DISC_THICKNESS = 0.05, 0.015  # m, the Test 1 disc of both parameter files


def both(entry):
    return ['Incident bar/' + entry, 'Transmitted bar/' + entry]


STRIP = both('Cross section=strip')
# name -> (what it is, parameter file, --set overrides)
CASES = {
    'particles': ('the paper\'s particle bars (Table 2: 0.1 mm disks, E_c = Ebar_c = 210 GPa; 420 GPa and '
                  '7338 m/s in compression, 210 GPa and 5189 m/s in tension), strip', PARTICLE_JOB, []),
    'particles-linear': ('the particle bars with bonds alone (Contact modulus = 0): 210 GPa and 5189 m/s both ways, '
                         'a linear bar', PARTICLE_JOB, both('Contact modulus=0')),
    'fem1d-strip': ('fem1d, steel 210 GPa, strip (A = d t)', FE_JOB, STRIP),
    'fem2d-strip': ('fem2d plane-stress strip, steel 210 GPa, nu 0.3, its faces flexible walls through their nodes',
                    FE_JOB, STRIP + both('Model=fem2d')),
    'axisymmetric': ('axisymmetric round bar, steel 210 GPa, nu 0.3 (A = pi d^2/4: no strip form)', FE_JOB,
                     both('Model=axisymmetric')),
    'fem1d-420GPa-strip': ('fem1d of the particle bars\' compressive modulus (420 GPa, 7800 kg/m^3, 7338 m/s), '
                           'strip: the particle bars with a flat face', FE_JOB,
                           STRIP + both("Young's modulus=420e9")),
    'fem1d-round': ('the main job: fem1d, steel, round (A = pi d^2/4)', FE_JOB, []),
}

COLUMNS = [
    ('peak stress [MPa]', lambda s: s['dynamic_tensile_strength_Pa'] / 1e6),
    ('time of peak [us]', lambda s: s['time_of_peak_s'] * 1e6),
    ('faces\' peak [MPa]', lambda s: s['interface']['peak_tensile_stress_Pa'] / 1e6),
    ('faces\' time [us]', lambda s: s['interface']['time_of_peak_s'] * 1e6),
    ('one-wave peak [MPa]', lambda s: s['three_wave']['one_wave_peak_stress_Pa'] / 1e6),
    ('stress rate secant [GPa/s]', lambda s: s['stress_rate_secant_Pa_per_s'] / 1e9),
    ('strain rate secant [1/s]', lambda s: s['strain_rate_secant_per_s']),
    ('stress rate fit [GPa/s]', lambda s: s['stress_rate_Pa_per_s'] / 1e9),
    ('strain rate fit [1/s]', lambda s: s['strain_rate_per_s']),
    ('xi window [us]', lambda s: window(s['equilibrium_window_xi_s'])),
    ('cracks', lambda s: s['cracks']['total']),
    ('IG tension', lambda s: share(s, 'ig_tension')),
    ('IG shear', lambda s: share(s, 'ig_shear')),
    ('TG tension', lambda s: share(s, 'tg_tension')),
    ('TG shear', lambda s: share(s, 'tg_shear')),
    ('fragments', lambda s: s['fragments']['count']),
    ('input work [J]', lambda s: s['energy']['input_work_J']),
    ('kinetic [J]', lambda s: s['energy']['kinetic_J']),
    ('broken bonds [J]', lambda s: s['energy']['broken_bond_energy_J']),
    ('slip [J]', lambda s: s['energy']['slip_work_J']),
    ('energy residual / input', lambda s: s['energy']['residual_J'] / s['energy']['input_work_J']),
    ('bar unknowns', lambda s: s['bars']['incident']['dofs'] + s['bars']['transmitted']['dofs']),
    ('wall [s]', lambda s: s['run']['wall_time_s']),
    ('bars [s]', lambda s: s['wall_time_s']['bars']),
    ('DEM [s]', lambda s: s['wall_time_s']['dem']),
]


def window(w):
    if w[0] is None or w[1] is None:
        return 'none'
    return '%.1f-%.1f' % (w[0] * 1e6, w[1] * 1e6)


def share(s, kind):
    return int(round(s['cracks'][kind + '_share'] * s['cracks']['total']))


def fmt(v):
    if isinstance(v, str):
        return v
    if isinstance(v, int):
        return '{:,}'.format(v)
    return '%.4g' % v


def report(out, cases, summaries):
    rows = []
    for name in cases:
        s = summaries[name]
        rows.append([name] + [c[1](s) for c in COLUMNS])
    with open(os.path.join(out, 'bar-models.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['case'] + [c[0] for c in COLUMNS])
        w.writerows(rows)
    lines = ['| case | ' + ' | '.join(c[0] for c in COLUMNS) + ' |', '|---' * (len(COLUMNS) + 1) + '|']
    for r in rows:
        lines.append('| ' + ' | '.join(fmt(v) for v in r) + ' |')
    if 'particles' in summaries:
        p = summaries['particles']
        lines += ['', 'Differences from the particle-bar row (relative, and the wall-time ratio particles / case):',
                  '', '| case | peak stress | faces\' peak | one-wave peak | time of peak [us] | cracks | '
                  'fragments | input work | wall ratio |', '|---|---|---|---|---|---|---|---|---|']
        for name in cases:
            if name == 'particles':
                continue
            s = summaries[name]

            def rel(get):
                return '%+.1f %%' % (100 * (get(s) / get(p) - 1))
            lines.append('| %s | %s | %s | %s | %+.1f | %s | %s | %s | %.1f |' % (
                name, rel(COLUMNS[0][1]), rel(COLUMNS[2][1]), rel(COLUMNS[4][1]),
                COLUMNS[1][1](s) - COLUMNS[1][1](p), rel(COLUMNS[10][1]), rel(COLUMNS[15][1]),
                rel(COLUMNS[16][1]), p['run']['wall_time_s'] / s['run']['wall_time_s']))
    lines += ['', 'Cases:', '']
    for name in cases:
        lines.append('- `%s`: %s' % (name, CASES[name][0]))
    with open(os.path.join(out, 'bar-models.md'), 'w') as f:
        f.write('\n'.join(lines) + '\n')
    print('\n'.join(lines))
    plot(out, cases)


def plot(out, cases):
    plt = pyplot()
    if plt is None:
        return
    import h5py
    import numpy as np
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name in cases:
        with h5py.File(os.path.join(out, 'runs', name, 'run.h5'), 'r') as f:
            d = f['series/dem']
            t = d['time_from_arrival'][:]
            force = d['force_incident_face'][:] + d['force_transmitted_face'][:]
        ax.plot(t * 1e6, force / (np.pi * DISC_DIAMETER * DISC_THICKNESS) / 1e6, label=name)
    ax.axhline(29.5, color='k', ls=':', lw=0.8, label='paper 29.5 MPa')
    ax.set_ylim(-1, 35)  # a run that blows up leaves the axis
    ax.set_xlabel('time from the incident front at the face [us]')
    ax.set_ylabel('faces\' stress (F_in + F_out) / (pi D t) [MPa]')
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'faces.png'), dpi=120)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=HERE)
    ap.add_argument('--cases', default=','.join(CASES))
    ap.add_argument('--threads', type=int, default=0)
    ap.add_argument('--report-only', action='store_true')
    a = ap.parse_args()
    cases = a.cases.split(',')
    for c in cases:
        if c not in CASES:
            sys.exit('run.py: no case %r; the cases: %s' % (c, ', '.join(CASES)))
    summaries = {}
    for name in cases:
        folder = os.path.join(a.out, 'runs', name)
        if not a.report_only:
            _, prm, overrides = CASES[name]
            run_kolsky(find_kolsky(a.kolsky), prm, folder, overrides + ['Output/If folder holds a run=replace'],
                       a.threads)
        with open(os.path.join(folder, 'summary.json')) as f:
            summaries[name] = json.load(f)
    report(a.out, cases, summaries)


if __name__ == '__main__':
    main()
