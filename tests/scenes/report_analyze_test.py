#!/usr/bin/python3
"""`kolsky report` on analyze-shpb results: a cylinder and a disc.

usage: report_analyze_test.py KOLSKY CYLINDER.prm DISC.prm WORKDIR

Each record is analysed, then reported. Checked, from what the test reads in
each run.h5 itself: the report draws the waves and the faces' forces for
both, the stress-strain curves for the run whose series holds a cylinder's
stress_3wave and strain_3wave, the stress over time for the one whose series
holds a disc's tensile_stress, and no other figure; the page shows each
figure it wrote.
"""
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


def run(command):
    print('running:', ' '.join(command), flush=True)
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit('%s failed (exit %d):\n%s%s' % (' '.join(command), result.returncode, result.stdout, result.stderr))
    return result


def main():
    kolsky, cylinder, disc, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    for name, prm in (('cylinder', cylinder), ('disc', disc)):
        folder = os.path.join(work, name)
        run([kolsky, prm, '--set', 'Output/Folder=' + folder])
        with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
            columns = set(f['series/three_wave'].keys())
        is_cylinder = {'stress_3wave', 'strain_3wave'} <= columns
        check(is_cylinder == (name == 'cylinder'), name + ': the series names its specimen\'s columns')
        report = os.path.join(work, name + '-report')
        run([kolsky, 'report', folder, '--out', report])
        want = {'waves.png', 'forces.png', 'stress_strain.png' if is_cylinder else 'stress_time.png'}
        written = {f for f in os.listdir(report) if f.endswith('.png')}
        check(written == want, '%s: figures %s, expected %s' % (name, sorted(written), sorted(want)))
        with open(os.path.join(report, 'index.html')) as f:
            page = f.read()
        for figure in written:
            check('src="%s"' % figure in page, '%s: the page shows %s' % (name, figure))
    if failures:
        print('%d failed' % len(failures))
        return 1
    print('report of analyze-shpb runs: all checks passed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
