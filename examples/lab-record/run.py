#!/usr/bin/python3
"""The lab-record example: analyses record.csv (make_record.py) with
lab-record.prm, with the Pochhammer-Chree dispersion correction (as the file
sets it) and without it, compares both with the values the record was built
from (truth.json, face_waves.csv) and draws the waves, the forces and the
stress-strain curve of the corrected analysis.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER]

Writes FOLDER/compare.md (the tables README.md shows) and
FOLDER/lab-record.png (when matplotlib and h5py are there); the analyses
themselves are in FOLDER/analysis and FOLDER/analysis-uncorrected.
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import find_kolsky, pyplot, run_kolsky  # noqa: E402

# summary key, truth key, what, scale, unit
ROWS = [('plateau_stress_Pa', 'flow_stress_Pa', 'flow stress (3-wave, mean over the rate plateau)', 1e-6, 'MPa'),
        ('peak_stress_Pa', 'flow_stress_Pa', 'peak stress (3-wave)', 1e-6, 'MPa'),
        ('strain_rate_per_s', 'plateau_strain_rate_per_s', 'strain rate (3-wave, plateau mean)', 1, '1/s'),
        ('three_wave.1wave.strain_rate_per_s', 'plateau_strain_rate_per_s', 'strain rate (1-wave)', 1, '1/s'),
        ('three_wave.2wave.strain_rate_per_s', 'plateau_strain_rate_per_s', 'strain rate (2-wave)', 1, '1/s'),
        ('final_strain', 'final_strain', 'final strain (3-wave)', 1, '1'),
        ('elastic_modulus_fit_Pa', 'elastic_modulus_Pa', 'modulus (fit, 10-50 % of the peak)', 1e-9, 'GPa'),
        ('three_wave.incident_front_at_gauge_A_s', 'incident_front_at_gauge_A_s', 'incident front at A', 1e6, 'us'),
        ('three_wave.transmitted_front_at_gauge_B_s', 'transmitted_front_at_gauge_B_s', 'transmitted front at B',
         1e6, 'us'),
        ('three_wave.incident_baseline', 'incident_baseline', 'incident baseline', 1e6, 'microstrain'),
        ('three_wave.transmitted_baseline', 'transmitted_baseline', 'transmitted baseline', 1e6, 'microstrain')]


def lookup(summary, key):
    node = summary
    for part in key.split('.'):
        node = node[part]
    return node


def face_errors(folder, summary, built_front):
    """Relative L2 of the analysis's face waves and 3-wave stress against
    those make_record.py built, over the analysed window, on the built
    waves' clock (the analysis's time 0 is its incident front, which it
    finds a little off the built one); None without h5py."""
    try:
        import h5py
        import numpy as np
    except ImportError:
        return None
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        s = {name: f['series/three_wave/' + name][:] for name in f['series/three_wave']}
    truth = np.genfromtxt(os.path.join(HERE, 'face_waves.csv'), delimiter=',', skip_header=2)
    t = truth[:, 0] * 1e-6
    lag = summary['three_wave']['incident_front_at_gauge_A_s'] - built_front
    errors = {}
    for name, column in (('incident_strain', 1), ('reflected_strain', 2), ('transmitted_strain', 3),
                         ('stress_3wave', 4)):
        built = np.interp(s['time'] + lag, t, truth[:, column])
        errors[name] = float(np.linalg.norm(s[name] - built) / np.linalg.norm(built))
    return errors


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--kolsky')
    parser.add_argument('--out', default=os.path.join(HERE, 'output'))
    args = parser.parse_args()
    kolsky = find_kolsky(args.kolsky)
    folders = {'corrected': os.path.join(args.out, 'analysis'),
               'uncorrected': os.path.join(args.out, 'analysis-uncorrected')}
    summaries = {}
    for which, folder in folders.items():
        overrides = ['Record/Dispersion correction=none'] if which == 'uncorrected' else []
        run_kolsky(kolsky, os.path.join(HERE, 'lab-record.prm'), folder, overrides)
        with open(os.path.join(folder, 'summary.json')) as f:
            summaries[which] = json.load(f)
    with open(os.path.join(HERE, 'truth.json')) as f:
        truth = json.load(f)
    lines = ['| quantity | built from | corrected | difference | uncorrected | difference |',
             '| --- | --- | --- | --- | --- | --- |']
    for key, true_key, what, scale, unit in ROWS:
        expected = truth[true_key]
        cells = []
        for which in ('corrected', 'uncorrected'):
            value = lookup(summaries[which], key)
            difference = ('%+.2f us' % ((value - expected) * 1e6) if unit == 'us' else
                          '%+.2f %%' % (100 * (value - expected) / abs(expected)))
            cells.append('%.5g %s | %s' % (value * scale, unit, difference))
        lines.append('| %s | %.5g %s | %s |' % (what, expected * scale, unit, ' | '.join(cells)))
    errors = {which: face_errors(folder, summaries[which], truth['incident_front_at_gauge_A_s'])
              for which, folder in folders.items()}
    if errors['corrected']:
        lines += ['', '| relative L2 against the built face series | corrected | uncorrected |',
                  '| --- | --- | --- |']
        for name in errors['corrected']:
            lines.append('| %s | %.4f | %.4f |' % (name, errors['corrected'][name], errors['uncorrected'][name]))
    table = '\n'.join(lines)
    with open(os.path.join(args.out, 'compare.md'), 'w') as f:
        f.write(table + '\n')
    print(table)
    for which in ('corrected', 'uncorrected'):
        if 'warning' in summaries[which].get('three_wave', {}):
            print('warning (%s):' % which, summaries[which]['three_wave']['warning'])
    plot(folders['corrected'], os.path.join(args.out, 'lab-record.png'))


def plot(folder, path):
    plt = pyplot()
    try:
        import h5py
    except ImportError:
        print('run.py: h5py missing, no plot')
        return
    if plt is None:
        return
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        s = {name: f['series/three_wave/' + name][:] for name in f['series/three_wave']}
    t = s['time'] * 1e6
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for name, label in (('incident_strain', 'incident'), ('reflected_strain', 'reflected'),
                        ('transmitted_strain', 'transmitted')):
        ax[0].plot(t, s[name] * 1e6, label=label)
    ax[0].set(xlabel='time at the specimen faces [us]', ylabel='strain [1e-6], tension positive',
              title='waves at the faces')
    ax[1].plot(t, s['force_incident_face'] / 1e3, label='P1 (incident face)')
    ax[1].plot(t, s['force_transmitted_face'] / 1e3, label='P2 (transmitted face)')
    ax[1].set(xlabel='time at the specimen faces [us]', ylabel='force [kN], compression positive',
              title='face forces')
    for k, label in (('1wave', '1-wave'), ('2wave', '2-wave'), ('3wave', '3-wave')):
        ax[2].plot(s['strain_' + k], s['stress_' + k] / 1e6, label=label)
    ax[2].set(xlabel='engineering strain', ylabel='stress [MPa]', title='stress-strain')
    for a in ax:
        a.legend()
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print('run.py: wrote', path)


if __name__ == '__main__':
    main()
