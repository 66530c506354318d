#!/usr/bin/python3
"""Wave fidelity of the bar models: gauge error against run time, each
signal against the converged solution of its own physics and against the
converged round bar.

usage: /usr/bin/python3 run.py --kolsky PATH [--out DIR] [--quick] [--fresh]

Every case is `kolsky wave-fidelity.prm --set ...` (one thread): a 0.75 m
bar of 50 mm, gauges on the axis at 0.25 m (A) and 0.5 m (B), the Test 1
pulse or a 40 us half-sine of 215 MPa. The gauge signal is the axial stress
at B (Pa, tension positive), read from the run's run.h5. The references:

- rod: d'Alembert's solution of the run's own material (the scene's
  rod_theory column times the compressive modulus); for fem1d, and for the
  particle bars, whose compressive pulse is carried by the continuum of
  E = 420 GPa, nu = 0, rho = 7800 kg/m^3 (the "twin");
- strip: fem2d (steel, nu 0.3) at p = 4, refined in h until the signal changes
  by less than 1e-4 between the last two levels;
- round: the same for axisymmetric, the round steel bar a lab gauge sits on;
- twin: fem2d of the twin, refined the same way, which shows that the twin's
  converged solution is d'Alembert's at 420 GPa.

Writes DIR/wave-fidelity.json (every case and number), DIR/wave-fidelity.md
(the tables) and DIR/wave-fidelity.png (error against wall time).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import find_kolsky, pyplot  # noqa: E402

PRM = os.path.join(HERE, 'wave-fidelity.prm')
X_A, X_B = 0.25, 0.5          # gauge positions, m (as in wave-fidelity.prm)
STEEL = {'E': 210e9, 'nu': 0.3, 'rho': 7800.0}
TWIN = {'E': 420e9, 'nu': 0.0, 'rho': 7800.0}      # the particle bar's compressive continuum
STEEL_420 = {'E': 420e9, 'nu': 0.3, 'rho': 7800.0}  # its modulus with steel's Poisson ratio

PULSES = {
    'test1': {'label': 'Test 1 pulse (smooth ramp 215 MPa, 40/40/100 us)',
              'sets': ['Pulse/Shape=smooth ramp', 'Run/End time=3.2e-4']},
    'half-sine': {'label': '40 us half-sine, 215 MPa',
                  'sets': ['Pulse/Shape=half-sine', 'Pulse/Duration=40e-6', 'Run/End time=2.0e-4']},
}

# family: (model, material, (p, [h...]) sweeps); the reference levels of the
# 2D families are p = 4 at REF_LEVELS
FULL = {
    'fem1d': ('fem1d', STEEL, [(1, [10e-3, 5e-3, 2.5e-3, 1.25e-3]),
                               (2, [20e-3, 10e-3, 5e-3, 2.5e-3, 1.25e-3, 0.625e-3]),
                               (4, [40e-3, 20e-3, 10e-3, 5e-3, 2.5e-3])]),
    'fem2d': ('fem2d', STEEL, [(1, [6.25e-3, 3.125e-3, 1.5625e-3]), (2, [12.5e-3, 6.25e-3, 3.125e-3]),
                               (4, [25e-3, 12.5e-3, 6.25e-3, 3.125e-3])]),
    'axisymmetric': ('axisymmetric', STEEL, [(1, [6.25e-3, 3.125e-3, 1.5625e-3]),
                                             (2, [12.5e-3, 6.25e-3, 3.125e-3]),
                                             (4, [25e-3, 12.5e-3, 6.25e-3, 3.125e-3, 1.5625e-3])]),
    'fem2d twin': ('fem2d', TWIN, [(4, [25e-3, 12.5e-3, 6.25e-3, 3.125e-3])]),
    'fem2d 420 GPa nu 0.3': ('fem2d', STEEL_420, [(4, [6.25e-3])]),
    'particles': ('particles', None, [(0, [4e-4, 2e-4, 1e-4])]),
}
QUICK = {
    'fem1d': ('fem1d', STEEL, [(2, [10e-3, 5e-3, 2.5e-3])]),
    'fem2d': ('fem2d', STEEL, [(4, [25e-3, 12.5e-3, 6.25e-3])]),
    'axisymmetric': ('axisymmetric', STEEL, [(4, [25e-3, 12.5e-3, 6.25e-3])]),
    'fem2d twin': ('fem2d', TWIN, [(4, [25e-3, 12.5e-3])]),
    'fem2d 420 GPa nu 0.3': ('fem2d', STEEL_420, [(4, [12.5e-3])]),
    'particles': ('particles', None, [(0, [4e-4])]),
}
# The half-sine's 2D references, refined in dt and h separately: (h, dt)
# levels of p = 4 (dt None: the stable step) and the pairs whose changes the
# reference table shows; the last pair's finer level is the reference. A
# first-order error in both h and dt (the half-sine's slope jumps) keeps the
# point gauge's change above 1e-4 at any affordable level; the band-limited
# gauge (below) converges.
REF_SWEEPS = {
    'half-sine': {
        'strip': ('fem2d', STEEL, [((6.25e-3, None), (6.25e-3, 64e-9)), ((6.25e-3, 64e-9), (6.25e-3, 32e-9)),
                                   ((6.25e-3, 32e-9), (6.25e-3, 16e-9)), ((6.25e-3, 16e-9), (6.25e-3, 8e-9)),
                                   ((6.25e-3, 8e-9), (6.25e-3, 4e-9)), ((3.125e-3, 16e-9), (3.125e-3, 8e-9)),
                                   ((6.25e-3, 8e-9), (3.125e-3, 8e-9))]),
        'round': ('axisymmetric', STEEL, [((1.5625e-3, None), (1.5625e-3, 13e-9)),
                                          ((6.25e-3, 13e-9), (3.125e-3, 13e-9)),
                                          ((3.125e-3, 13e-9), (1.5625e-3, 13e-9)),
                                          ((1.5625e-3, 13e-9), (0.78125e-3, 13e-9)),
                                          ((0.78125e-3, 13e-9), (0.78125e-3, 6.5e-9)),
                                          ((1.5625e-3, 13e-9), (0.78125e-3, 6.5e-9)),
                                          ((0.78125e-3, 6.5e-9), (0.390625e-3, 6.5e-9))]),
    },
}
# the band-limited gauge: the stress at B on a common grid of BAND_GRID,
# convolved with a Gaussian of standard deviation BAND_SIGMA (-3 dB at
# 0.1325 / BAND_SIGMA = 132 kHz, ten times the half-sine's 12.5 kHz), compared
# on [0, end - 4 sigma]
BAND_SIGMA = 1e-6
BAND_GRID = 5e-9
# the measure each pulse's references converge in, and its cost comparison uses
MEASURE = {'test1': 'point', 'half-sine': 'band'}

# the reference each family is measured against, besides the round bar
OWN_REFERENCE = {'fem1d': 'rod', 'fem2d': 'strip', 'axisymmetric': 'round', 'fem2d twin': 'rod',
                 'fem2d 420 GPa nu 0.3': 'twin rod', 'particles': 'rod'}
REFERENCE_LABEL = {'fem1d': "d'Alembert", 'fem2d': 'strip ref.', 'axisymmetric': 'round ref.',
                   'fem2d twin': "d'Alembert 420 GPa", 'fem2d 420 GPa nu 0.3': "twin (d'Alembert 420 GPa)",
                   'particles': "twin (d'Alembert 420 GPa)"}


def settings(command):
    """A run's settings: its command without the executable, the parameter
    file's path and the output folder, which name where, not what, it runs."""
    out, rest = [], command[2:]
    i = 0
    while i < len(rest):
        if rest[i] == '--set' and rest[i + 1].startswith('Output/Folder='):
            i += 2
            continue
        out.append(rest[i])
        i += 1
    return out


def run_case(kolsky, out, pulse, family, model, material, p, h, fresh=False, dt=None):
    """Runs one case, or reads the run already in `out` that the same
    settings made (unless `fresh`), and returns its signals and costs. `dt`
    is a fixed step below the stable one (None: the stable step)."""
    tag = '%s_%s_p%d_h%g' % (pulse, family.replace(' ', '-'), p, h) + ('' if dt is None else '_dt%g' % dt)
    folder = os.path.join(out, 'runs', tag)
    command = [kolsky, PRM, '--quiet', '--set', 'Output/Folder=' + folder, '--set', 'Threads=1',
               '--set', 'Bar/Model=' + model] + sum((['--set', s] for s in PULSES[pulse]['sets']), [])
    if model == 'particles':
        command += ['--set', 'Bar/Particle radius=%g' % h]
    else:
        command += ['--set', 'Bar/Element order=%d' % p, '--set', 'Bar/Element size=%g' % h,
                    '--set', "Bar/Young's modulus=%g" % material['E'],
                    '--set', 'Bar/Poisson ratio=%g' % material['nu'], '--set', 'Bar/Density=%g' % material['rho']]
    if model == 'axisymmetric':
        command += ['--set', 'Bar/Cross section=round']
    if dt is not None:
        command += ['--set', 'Run/Time step=%g' % dt]
    costs_file = os.path.join(out, 'runs', tag + '.costs.json')
    costs = None
    if not fresh and os.path.exists(costs_file) and os.path.exists(os.path.join(folder, 'summary.json')):
        with open(costs_file) as f:
            costs = json.load(f)
        if settings(costs['command']) != settings(command):
            costs = None
    if costs is None:
        start = time.monotonic()
        with open(os.path.join(out, 'runs', tag + '.log'), 'w') as log:
            proc = subprocess.Popen(['nice', '-n', '5'] + command, stdout=log, stderr=log)
            _, status, usage = os.wait4(proc.pid, 0)
        costs = {'command': command, 'process_wall': time.monotonic() - start,
                 'process_cpu': usage.ru_utime + usage.ru_stime, 'max_rss_MB': usage.ru_maxrss / 1024.0}
        code = os.waitstatus_to_exitcode(status)
        if code != 0:
            with open(os.path.join(out, 'runs', tag + '.log')) as f:
                sys.exit('run.py: %s failed (exit %d):\n%s' % (' '.join(command), code, f.read()))
        with open(costs_file, 'w') as f:
            json.dump(costs, f)
    else:
        costs['reused'] = True
    with open(os.path.join(folder, 'summary.json')) as f:
        s = json.load(f)
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        def gauge(name):
            g = f['series/gauge_' + name]
            return np.array(g['time']), np.array(g['stress']), np.array(g['rod_theory_strain'])
        tA, sA, rA = gauge('A')
        tB, sB, rB = gauge('B')
    E = s['bar']['youngs_modulus_compression_Pa'] if model == 'particles' else material['E']
    return {'pulse': pulse, 'family': family, 'model': model, 'p': p, 'h': h,
            'radius': s['bar'].get('particle_radius_m'), 'unknowns': s['dofs'], 'dt': s['dt_s'],
            'stable_dt': s['stable_dt_s'], 'fixed_dt': dt is not None,
            'steps': s['steps'], 'wall': s['wall_seconds'], 'process_wall': costs['process_wall'],
            'reused': costs.get('reused', False),
            'max_rss_MB': costs['max_rss_MB'], 'bar_memory_MB': s['bar'].get('memory_bytes', 0) / 1e6,
            'signal': {'A': (tA, sA), 'B': (tB, sB)}, 'rod': {'A': (tA, E * rA), 'B': (tB, E * rB)}}


def half_peak_time(t, s):
    """First time |s| reaches half its peak, interpolated between samples."""
    a = np.abs(s)
    i = int(np.argmax(a >= 0.5 * a.max()))
    if i == 0:
        return t[0]
    return t[i - 1] + (t[i] - t[i - 1]) * (0.5 * a.max() - a[i - 1]) / (a[i] - a[i - 1])


def compare(signal, reference):
    """The errors of a pair of gauge signals {A, B} against a reference pair,
    the reference evaluated at the signal's samples (on [0, end])."""
    t, s = signal['B']
    tr, sr = reference['B']
    r = np.interp(t, tr, sr)
    l2 = math.sqrt(np.sum((s - r) ** 2) / np.sum(r ** 2))
    peak = (np.abs(s).max() - np.abs(r).max()) / np.abs(r).max()
    arrival = half_peak_time(t, s) - half_peak_time(t, r)

    def speed(pair):
        return (X_B - X_A) / (half_peak_time(*pair['B']) - half_peak_time(*pair['A']))
    return {'l2': l2, 'peak': peak, 'arrival': arrival, 'speed': speed(signal) / speed(reference) - 1.0,
            'c': speed(signal)}


def band_limited(pair, t_end):
    """The signal (t, s) on the common grid [0, t_end], through the Gaussian
    filter (zero before the record, the last value after it)."""
    t, s = pair
    grid = np.arange(0.0, t_end + 0.5 * BAND_GRID, BAND_GRID)
    y = np.interp(grid, t, s, left=0.0)
    n = int(math.ceil(4.0 * BAND_SIGMA / BAND_GRID))
    k = np.exp(-0.5 * (np.arange(-n, n + 1) * BAND_GRID / BAND_SIGMA) ** 2)
    k /= k.sum()
    return grid, np.convolve(np.concatenate([np.zeros(n), y, np.full(n, y[-1])]), k, mode='valid')


def compare_band(signal, reference):
    """Relative L2 of the band-limited stress at B against the reference's,
    both on the common grid, over [0, end - 4 sigma]."""
    t_end = min(signal['B'][0][-1], reference['B'][0][-1])
    grid, s = band_limited(signal['B'], t_end)
    _, r = band_limited(reference['B'], t_end)
    m = grid <= t_end - 4.0 * BAND_SIGMA
    return math.sqrt(np.sum((s[m] - r[m]) ** 2) / np.sum(r[m] ** 2))


def orders(rows, key):
    """Observed orders log(e1/e2)/log(h1/h2) between successive sizes."""
    out = {}
    for r in rows:
        if r.get(key) is not None:
            out.setdefault((r['pulse'], r['family'], r['p']), []).append(r)
    result = {}
    for k, rs in out.items():
        rs.sort(key=lambda r: -r['h'])
        result[k] = [math.log(a[key] / b[key]) / math.log(a['h'] / b['h'])
                     for a, b in zip(rs, rs[1:]) if a[key] > 0 and b[key] > 0]
    return result


def resolution(r):
    if r['model'] == 'particles':
        return 'r = %.4g mm' % (r['radius'] * 1e3)
    dt = ''
    if r.get('fixed_dt'):
        dt = ', dt = %g ns' % (r['dt'] * 1e9)
    elif r['family'].endswith('-ref'):
        dt = ', dt = %.3g ns (stable)' % (r['dt'] * 1e9)
    return 'p = %d, h = %g mm' % (r['p'], r['h'] * 1e3) + dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=os.path.join(HERE, 'output'))
    ap.add_argument('--quick', action='store_true', help='the Test 1 pulse and a few coarse cases only')
    ap.add_argument('--fresh', action='store_true',
                    help='run every case again (by default a run already in DIR/runs that the same settings made '
                         'is read, not run again; after a change of the executable or of wave-fidelity.prm, use '
                         '--fresh)')
    ap.add_argument('--reuse', action='store_true', help=argparse.SUPPRESS)  # the default now
    args = ap.parse_args()
    kolsky = find_kolsky(args.kolsky)
    os.makedirs(os.path.join(args.out, 'runs'), exist_ok=True)
    sweep = QUICK if args.quick else FULL
    pulses = ['test1'] if args.quick else ['test1', 'half-sine']

    def report(r):
        print('%-9s %-21s %-34s unknowns %-8d wall %7.2f s  rss %5.0f MB%s' %
              (r['pulse'], r['family'], resolution(r), r['unknowns'], r['wall'], r['max_rss_MB'],
               ' (reused)' if r['reused'] else ''), flush=True)

    runs = []
    for pulse in pulses:
        for family, (model, material, sizes) in sweep.items():
            for p, hs in sizes:
                for h in hs:
                    r = run_case(kolsky, args.out, pulse, family, model, material, p, h, args.fresh)
                    runs.append(r)
                    report(r)
    # the half-sine's references, refined in dt and h separately
    sweep_runs = {}
    for pulse in pulses:
        for name, (model, material, pairs) in REF_SWEEPS.get(pulse, {}).items():
            for level in [lv for pair in pairs for lv in pair]:
                if (pulse, name, level) not in sweep_runs:
                    r = run_case(kolsky, args.out, pulse, name + '-ref', model, material, 4, level[0], args.fresh,
                                 level[1])
                    sweep_runs[(pulse, name, level)] = r
                    report(r)

    # references: the finest p = 4 level of each 2D family (or the finest
    # level of its sweep), and the changes between its successive levels
    refs, ref_levels = {}, []
    band_cache = {}

    def band(a, b):
        key = (id(a), id(b))
        if key not in band_cache:
            band_cache[key] = compare_band(a, b)
        return band_cache[key]

    def level_row(pulse, name, a, b, to=None):
        return {'pulse': pulse, 'reference': name, 'from': resolution(a), 'to': to or resolution(b),
                'unknowns': b['unknowns'], 'wall': b['wall'], 'dt': b['dt'],
                'change': compare(a['signal'], b['signal'])['l2'], 'change_band': band(a['signal'], b['signal'])}

    for pulse in pulses:
        for family, name in (('fem2d', 'strip'), ('axisymmetric', 'round'), ('fem2d twin', 'twin')):
            levels = sorted([r for r in runs if r['pulse'] == pulse and r['family'] == family and r['p'] == 4],
                            key=lambda r: -r['h'])
            if name in REF_SWEEPS.get(pulse, {}):
                pairs = REF_SWEEPS[pulse][name][2]
                for fa, fb in pairs:
                    ref_levels.append(level_row(pulse, name, sweep_runs[(pulse, name, fa)],
                                                sweep_runs[(pulse, name, fb)]))
                refs[(pulse, name)] = sweep_runs[(pulse, name, pairs[-1][1])]
                continue
            refs[(pulse, name)] = levels[-1]
            for a, b in zip(levels, levels[1:]):
                ref_levels.append(level_row(pulse, name, a, b))
            if family == 'fem2d twin':
                for b in levels:
                    ref_levels.append({'pulse': pulse, 'reference': 'twin against rod (420 GPa)',
                                       'from': resolution(b), 'to': "d'Alembert", 'unknowns': b['unknowns'],
                                       'wall': b['wall'], 'dt': b['dt'], 'change': compare(b['signal'], b['rod'])['l2'],
                                       'change_band': band(b['signal'], b['rod'])})
                for r in [r for r in runs if r['pulse'] == pulse and r['model'] == 'particles']:
                    ref_levels.append({'pulse': pulse, 'reference': 'particles against the twin (fem2d)',
                                       'from': resolution(r), 'to': resolution(levels[-1]),
                                       'unknowns': r['unknowns'], 'wall': r['wall'], 'dt': r['dt'],
                                       'change': compare(r['signal'], levels[-1]['signal'])['l2'],
                                       'change_band': band(r['signal'], levels[-1]['signal'])})

    rows = []
    for r in runs:
        own = OWN_REFERENCE[r['family']]
        is_ref = any(r is refs[(r['pulse'], n)] for n in ('strip', 'round', 'twin'))
        if own == 'rod':
            ref_signal = r['rod']
        elif own == 'twin rod':
            ref_signal = refs[(r['pulse'], 'twin')]['rod']
        else:
            ref = refs[(r['pulse'], own)]
            ref_signal = None if ref is r else ref['signal']
        e = compare(r['signal'], ref_signal) if ref_signal is not None else None
        round_ref = refs[(r['pulse'], 'round')]
        lab = compare(r['signal'], round_ref['signal']) if r is not round_ref else None
        row = {k: r[k] for k in ('pulse', 'family', 'model', 'p', 'h', 'radius', 'unknowns', 'dt', 'steps', 'wall',
                                 'process_wall', 'max_rss_MB', 'bar_memory_MB')}
        row.update({'resolution': resolution(r), 'reference': own, 'is_reference': is_ref})
        if e:
            row.update({'l2': e['l2'], 'peak': e['peak'], 'arrival': e['arrival'], 'speed': e['speed'],
                        'c': e['c'], 'l2_band': band(r['signal'], ref_signal)})
        if lab:
            row.update({'l2_round': lab['l2'], 'peak_round': lab['peak'], 'arrival_round': lab['arrival'],
                        'speed_round': lab['speed'], 'l2_band_round': band(r['signal'], round_ref['signal'])})
        row['error'] = row.get('l2_band' if MEASURE[r['pulse']] == 'band' else 'l2')
        rows.append(row)
    rate = orders([r for r in rows if r.get('error') is not None], 'error')

    # cost at equal gauge error: the cheapest run of each FE family whose
    # error against its own physics (in the pulse's measure) is at most the
    # particle bar's (only families whose reference is exact or converged to
    # 1e-4 in that measure)
    converged_last = {}
    for l in ref_levels:
        if l['reference'] in ('strip', 'round', 'twin'):
            change = l['change_band'] if MEASURE[l['pulse']] == 'band' else l['change']
            converged_last[(l['pulse'], l['reference'])] = change < 1e-4
    equal = []
    for pulse in pulses:
        for pr in [r for r in rows if r['pulse'] == pulse and r['model'] == 'particles']:
            for family in ('fem1d', 'fem2d', 'axisymmetric', 'fem2d twin'):
                own = OWN_REFERENCE[family]
                if own != 'rod' and not converged_last.get((pulse, own), False):
                    continue
                ok = [r for r in rows if r['pulse'] == pulse and r['family'] == family and r.get('error') is not None
                      and r['error'] <= pr['error']]
                best = min(ok, key=lambda r: r['wall']) if ok else None
                equal.append({'pulse': pulse, 'measure': MEASURE[pulse], 'particles': pr['resolution'],
                              'particle_l2': pr['error'], 'particle_wall': pr['wall'], 'family': family,
                              'fe': best['resolution'] if best else None, 'fe_l2': best['error'] if best else None,
                              'fe_wall': best['wall'] if best else None,
                              'ratio': pr['wall'] / best['wall'] if best else None})
    all_runs = runs + list(sweep_runs.values())
    study_wall = sum(r['process_wall'] for r in all_runs)
    sweep_wall = sum(r['process_wall'] for r in sweep_runs.values())

    with open(os.path.join(args.out, 'wave-fidelity.json'), 'w') as f:
        json.dump({'quick': args.quick, 'study_wall_s': study_wall, 'reference_sweep_wall_s': sweep_wall,
                   'runs': len(all_runs), 'reused_runs': sum(r['reused'] for r in all_runs),
                   'band_sigma_s': BAND_SIGMA, 'measure': MEASURE, 'rows': rows, 'reference_levels': ref_levels,
                   'orders': [{'pulse': k[0], 'family': k[1], 'p': k[2], 'orders': v} for k, v in rate.items()],
                   'equal_error': equal}, f, indent=1)
    write_tables(args.out, pulses, rows, ref_levels, rate, equal, study_wall, sweep_wall)
    plot(args.out, pulses, rows, rate, converged_last)
    print('run.py: the runs took %.0f s (%d of %d reused); wrote %s' % (
        study_wall, sum(r['reused'] for r in all_runs), len(all_runs), os.path.join(args.out, 'wave-fidelity.md')))
    return 0


def fmt(v, spec):
    return '-' if v is None else spec % v


def write_tables(out, pulses, rows, ref_levels, rate, equal, study_wall, sweep_wall):
    with open(os.path.join(out, 'wave-fidelity.md'), 'w') as f:
        f.write('The runs take %.0f s, of which %.0f s are the half-sine\'s reference sweeps (the sum of their '
                'processes\' wall times; %s).\n\n' % (study_wall, sweep_wall,
                                                      ', '.join(PULSES[p]['label'] for p in pulses)))
        f.write('### Converged references (p = 4; relative L2 change of the stress at B between levels: the point '
                'gauge, and band-limited by a Gaussian of sigma = %g us)\n\n' % (BAND_SIGMA * 1e6))
        f.write('| pulse | reference | from | to | unknowns (to) | wall (to) [s] | rel. L2 change | '
                'band-limited |\n')
        f.write('|---|---|---|---|---|---|---|---|\n')
        for r in ref_levels:
            f.write('| %s | %s | %s | %s | %d | %.2f | %.2e | %.2e |\n' % (
                r['pulse'], r['reference'], r['from'], r['to'], r['unknowns'], r['wall'], r['change'],
                r['change_band']))
        for pulse in pulses:
            f.write('\n### %s\n\n' % PULSES[pulse]['label'])
            f.write('| model | resolution | unknowns | max RSS [MB] | wall [s] | reference | rel. L2 | band-limited | '
                    'peak | arrival [s] | wave speed | rel. L2 vs round | band-limited vs round | '
                    'arrival vs round [s] | wave speed vs round |\n')
            f.write('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n')
            for r in [r for r in rows if r['pulse'] == pulse]:
                f.write('| %s | %s | %d | %.0f | %.2f | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' % (
                    r['family'], r['resolution'] + (' (ref.)' if r['is_reference'] else ''), r['unknowns'],
                    r['max_rss_MB'], r['wall'], REFERENCE_LABEL[r['family']], fmt(r.get('l2'), '%.2e'),
                    fmt(r.get('l2_band'), '%.2e'), fmt(r.get('peak'), '%+.1e'),
                    fmt(r.get('arrival'), '%+.1e'), fmt(r.get('speed'), '%+.1e'), fmt(r.get('l2_round'), '%.2e'),
                    fmt(r.get('l2_band_round'), '%.2e'),
                    fmt(r.get('arrival_round'), '%+.2e'), fmt(r.get('speed_round'), '%+.2e')))
        f.write('\n### Observed orders (rel. L2 against the own reference, successive halvings of h or r; Test 1: '
                'the point gauge, half-sine: band-limited)\n\n')
        for (pulse, family, p), rs in sorted(rate.items()):
            f.write('- %s, %s%s: %s\n' % (pulse, family, '' if family == 'particles' else ' p = %d' % p,
                                          ', '.join('%.2f' % x for x in rs) or '-'))
        f.write('\n### Cost at equal gauge error (cheapest FE run with an error against its own physics at most '
                "the particle bar's, Test 1: point gauge, half-sine: band-limited; FE models whose reference is "
                'neither exact nor converged to 1e-4 in that measure are left out)\n\n')
        f.write('| pulse | measure | particle bar | its rel. L2 | its wall [s] | FE model | cheapest FE run | '
                'its rel. L2 | its wall [s] | cost ratio |\n|---|---|---|---|---|---|---|---|---|---|\n')
        for e in equal:
            f.write('| %s | %s | %s | %.2e | %.1f | %s | %s | %s | %s | %s |\n' % (
                e['pulse'], e['measure'], e['particles'], e['particle_l2'], e['particle_wall'], e['family'],
                e['fe'] or 'none', fmt(e['fe_l2'], '%.2e'), fmt(e['fe_wall'], '%.2f'), fmt(e['ratio'], '%.3g')))


def plot(out, pulses, rows, rate, converged):
    """Error against wall time, one panel a pulse (Test 1: the point gauge,
    half-sine: band-limited); hollow markers where the reference is neither
    exact nor converged to 1e-4."""
    plt = pyplot()
    if plt is None:
        return
    fig, axes = plt.subplots(1, len(pulses), figsize=(6.5 * len(pulses), 7.2), squeeze=False)
    style = {'fem1d': ('o', 'C0'), 'fem2d': ('s', 'C1'), 'axisymmetric': ('^', 'C2'), 'fem2d twin': ('D', 'C4'),
             'fem2d 420 GPa nu 0.3': ('X', 'C5'), 'particles': ('*', 'C3')}
    ls = {1: ':', 2: '--', 4: '-', 0: '-'}
    handles = {}
    for ax, pulse in zip(axes[0], pulses):
        for family, p in sorted({(r['family'], r['p']) for r in rows if r['pulse'] == pulse
                                 and r.get('error') is not None}):
            rs = sorted([r for r in rows if r['pulse'] == pulse and r['family'] == family and r['p'] == p
                         and r.get('error') is not None], key=lambda r: -r['h'])
            marker, colour = style[family]
            own = OWN_REFERENCE[family]
            solid = own in ('rod', 'twin rod') or converged.get((pulse, own), False)
            label = '%s%s vs %s' % (family, '' if family == 'particles' else ' p=%d' % p, REFERENCE_LABEL[family])
            line, = ax.loglog([r['wall'] for r in rs], [r['error'] for r in rs], marker=marker, color=colour,
                              linestyle=ls[p], markersize=10 if marker == '*' else 6,
                              markerfacecolor=colour if solid else 'none')
            order = '/'.join('%.1f' % x for x in rate.get((pulse, family, p), []))
            if order:
                ax.annotate(order, (rs[-1]['wall'], rs[-1]['error']), textcoords='offset points', xytext=(4, -3),
                            fontsize=6, color=colour)
            handles.setdefault(label, line)
        ax.set_xlabel('wall time, one thread [s]')
        ax.set_ylabel('relative L2 error of the stress at the gauge (0.5 m)' +
                      ('\nband-limited (Gaussian, sigma = %g us)' % (BAND_SIGMA * 1e6)
                       if MEASURE[pulse] == 'band' else ''))
        ax.set_title(PULSES[pulse]['label'] + ('' if all(converged.get((pulse, n), False) for n in ('strip', 'round'))
                                               else '\nhollow: against a 2D reference not converged to 1e-4'),
                     fontsize=9)
        ax.grid(True, which='both', alpha=0.3)
    fig.legend(list(handles.values()), list(handles.keys()), loc='lower center', ncol=3, fontsize=7)
    fig.suptitle("0.75 m bar of 50 mm: gauge error against the converged solution of each model's own physics "
                 '(numbers: observed orders)', fontsize=10)
    fig.tight_layout(rect=(0, 0.17, 1, 1))
    fig.savefig(os.path.join(out, 'wave-fidelity.png'), dpi=110)


if __name__ == '__main__':
    sys.exit(main())
