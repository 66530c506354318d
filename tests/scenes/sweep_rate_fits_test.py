#!/usr/bin/python3
"""A sweep's `Rate fits` against the sweep's own table and a static run.

usage: sweep_rate_fits_test.py KOLSKY SCENE.prm WORKDIR

SCENE.prm is the small bar_wave file of the sweep test. A "static" run at
50 MPa and a sweep over four larger amplitudes stand in for the rate study:
the strength is the gauge's peak stress and the rate the input work, so the
DIF points are the amplitude ratios. Checked:
- fits.json's DIF points are the table's values over the static run's (the
  divisor) and its rate column;
- the DIF parameters minimise the sum of squares: moving either by 0.1 % in
  either direction raises it (computed here from the points, not by Kolsky);
- its sampled curve is the law at the fitted parameters;
- sweep.h5 holds the same under /fits;
- fits whose keys the runs lack say so instead of fitting;
- a malformed Rate fits entry is refused with one line naming file and line.
"""
import json
import os
import shutil
import subprocess
import sys

import h5py

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print('FAILED: ' + message)
    return condition


def main():
    kolsky, scene, work = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    static = os.path.join(work, 'static')
    subprocess.run([kolsky, scene, '--quiet', '--set', 'Output/Folder=' + static, '--set', 'Run/End time=3e-4',
                    '--set', 'Pulse/Amplitude=50e6'], check=True)
    sweep_file = os.path.join(work, 'rate.prm')
    with open(sweep_file, 'w') as f:
        f.write(f'set Parameter file = {scene}\nset Folder = {os.path.join(work, "sweep")}\nset Jobs = 2\n'
                'subsection Vary\n  subsection Pulse\n    set Amplitude = 100e6, 150e6, 200e6, 300e6\n  end\n'
                '  subsection Run\n    set End time = 3e-4\n  end\nend\n'
                'subsection Rate fits\n  set Strain rate key = energy.input_J\n'
                '  set Strength key = gauge.A.peak_stress_Pa\n  set Static strength key = gauge.A.peak_stress_Pa\n'
                '  set Static results = static\nend\n')
    subprocess.run([kolsky, 'sweep', sweep_file], check=True, cwd=work)
    with open(os.path.join(work, 'sweep', 'sweep.json')) as f:
        table = json.load(f)['rows']
    with open(os.path.join(work, 'sweep', 'fits.json')) as f:
        fits = json.load(f)
    with open(os.path.join(static, 'summary.json')) as f:
        static_peak = json.load(f)['gauge']['A']['peak_stress_Pa']

    check(fits['x_key'] == 'energy.input_J', 'x_key is the sweep file\'s Strain rate key')
    s = fits['static']['gauge.A.peak_stress_Pa']
    check(s['runs'] == 1 and abs(s['mean'] - static_peak) <= 1e-12 * static_peak,
          'the static figure is the static run\'s peak stress')
    dif = fits['fits']['dif']
    x = [r['energy.input_J'] for r in table]
    y = [r['gauge.A.peak_stress_Pa'] / static_peak for r in table]
    check(len(dif['x']) == 4 and all(abs(a - b) <= 1e-12 * abs(b) for a, b in zip(dif['x'], x)),
          'the DIF points\' rates are the table\'s column: %s against %s' % (dif['x'], x))
    check(all(abs(a - b) <= 1e-12 * abs(b) for a, b in zip(dif['y'], y)),
          'the DIF points are the strengths over the static strength: %s against %s' % (dif['y'], y))
    check(all(abs(v - k) < 0.01 for v, k in zip(y, [2, 3, 4, 6])), 'the DIF points are the amplitude ratios: %s' % y)
    check(dif['fitted'], 'the DIF law is fitted: ' + dif['caveat'])
    p = dif['parameters']
    rate0, alpha = p['rate0_per_s'], p['alpha']

    def cost(r0, a):
        return sum((1 + (xi / r0) ** a - yi) ** 2 for xi, yi in zip(x, y))

    best = cost(rate0, alpha)
    for r0, a in ((rate0 * 1.001, alpha), (rate0 * 0.999, alpha), (rate0, alpha * 1.001), (rate0, alpha * 0.999)):
        check(cost(r0, a) > best, 'the DIF parameters minimise the squares (%g at %g, %g against %g)'
              % (cost(r0, a), r0, a, best))
    check(all(abs(1 + (cx / rate0) ** alpha - cy) <= 1e-9 * cy for cx, cy in zip(dif['curve']['x'], dif['curve']['y'])),
          'the sampled curve is the law at the fitted parameters')
    check(min(dif['curve']['x']) == min(x) and max(dif['curve']['x']) == max(x), 'the curve spans the points\' rates')
    check(all(k in dif['standard_errors'] for k in p), 'every parameter has a standard error')
    for name in ('d50', 'weibull_a', 'share_tg_tension', 'slip_energy'):
        f = fits['fits'][name]
        check(not f['supported'] and f['caveat'], name + ' says why it cannot be fitted: ' + f['caveat'])
    with h5py.File(os.path.join(work, 'sweep', 'sweep.h5'), 'r') as h5:
        check(list(h5['fits/dif/x'][()]) == dif['x'], 'sweep.h5 holds the DIF points')
        check(abs(h5['fits/dif/parameters/alpha'][()] - alpha) <= 1e-12 * abs(alpha), 'sweep.h5 holds alpha')

    with open(sweep_file, 'a') as f:
        f.write('subsection Rate fits\n  set Rate key = x\nend\n')
    bad = subprocess.run([kolsky, 'sweep', sweep_file, '--validate'], capture_output=True, text=True, cwd=work)
    lines = bad.stderr.strip().splitlines()
    check(bad.returncode == 2 and len(lines) == 1 and 'rate.prm:' in lines[0] and 'Rate key' in lines[0],
          'a bad Rate fits entry is refused with one line naming the file and line: %r' % bad.stderr)

    if failures:
        sys.exit('%d failures' % len(failures))
    print('rate fits: DIF rate0 %.4g J, alpha %.4g over %d points' % (rate0, alpha, len(x)))


if __name__ == '__main__':
    main()
