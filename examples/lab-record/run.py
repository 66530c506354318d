#!/usr/bin/python3
"""The lab-record example: analyses record.csv (make_record.py) with
lab-record.prm, compares the analysis with the values the record was built
from (truth.json) and draws the waves, the forces and the stress-strain
curve.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--dispersion]

Writes FOLDER/compare.md (the table README.md shows) and FOLDER/lab-record.png
(when matplotlib and h5py are there); the analysis itself is in
FOLDER/analysis. --dispersion turns the Pochhammer-Chree correction on.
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


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--kolsky')
    parser.add_argument('--out', default=os.path.join(HERE, 'output'))
    parser.add_argument('--dispersion', action='store_true')
    args = parser.parse_args()
    kolsky = find_kolsky(args.kolsky)
    folder = os.path.join(args.out, 'analysis')
    overrides = ['Record/Dispersion correction=pochhammer-chree'] if args.dispersion else []
    run_kolsky(kolsky, os.path.join(HERE, 'lab-record.prm'), folder, overrides)
    with open(os.path.join(folder, 'summary.json')) as f:
        summary = json.load(f)
    with open(os.path.join(HERE, 'truth.json')) as f:
        truth = json.load(f)
    lines = ['| quantity | built from | analysed | difference |', '| --- | --- | --- | --- |']
    for key, true_key, what, scale, unit in ROWS:
        value, expected = lookup(summary, key), truth[true_key]
        lines.append('| %s | %.5g %s | %.5g %s | %+.2f %% |' % (what, expected * scale, unit, value * scale, unit,
                                                            100 * (value - expected) / abs(expected)))
    table = '\n'.join(lines)
    with open(os.path.join(args.out, 'compare.md'), 'w') as f:
        f.write(table + '\n')
    print(table)
    if 'warning' in summary.get('three_wave', {}):
        print('warning:', summary['three_wave']['warning'])
    plot(folder, os.path.join(args.out, 'lab-record.png'))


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
