#!/usr/bin/python3
"""Writes record.csv: a synthetic but realistic oscilloscope record of a
Kolsky-bar compression test on a metal cylinder, built from stated bar and
specimen values, for analysis by `kolsky lab-record.prm`. The waves cross the
bars in Kolsky's axisymmetric FE bar, so that each reaches its gauge or the
specimen face with the dispersion of a real round bar.

usage: /usr/bin/python3 make_record.py [--kolsky PATH]   (some 30 s)

Bars (identical): steel, E 200 GPa, measured c0 5000 m/s (so rho = E / c0^2
= 8000 kg/m^3), nu 0.29, d 20 mm. Incident bar: two quarter bridges A1, A2
on opposite sides 1.20 m from the specimen face (GF 2.1, 10 V, gain 200:
1050 V per strain, compression negative), each also reading a bending strain
of +-15 % of the incident wave that their mean cancels. Transmitted bar: a
half bridge B 0.60 m from the face (GF 2.0, 5 V, gain 500: 2500 V per
strain), wired so that compression reads positive.

Specimen: a cylinder, d 10 mm, L 5 mm, elastic with E_s 70 GPa up to a flow
stress of 300 MPa, then perfectly plastic; it unloads elastically.

The waves, each through `kolsky` bar_wave runs of a round bar in r-z
(Bar/Model = axisymmetric, p = 4 on 4 mm cells, surface gauges, a
non-reflecting far end):
1. the incident wave, -1e-3 with 10 us sin^2 ramps either side of an 80 us
   top, loads the end of a 1.6 m bar; its surface strain 0.2 m down the bar
   is gauge A's signal, and 1.2 m further on the incident wave at the face;
2. the specimen answers that dispersed face wave: in equilibrium the 1-wave
   relations fix the rest, eps_t = -sigma A_s / (E A_b), eps_r = eps_t -
   eps_i, and the rate 2 c0 eps_r / L drives sigma through its law
   (integrated in steps of 2.5 ns);
3. the reflected and transmitted face waves load the ends of two more bars
   and are read 1.2 m and 0.6 m down them: gauge A's reflected and gauge B's
   transmitted signals.
The face waves are surface strains, as the gauges read them; the specimen
takes them for the mean strain of the section (what the gauges read and what
the face carries differ by the radial variation: analyze-shpb's Radial
factors change these face waves by 0.6-1.0 %).

Record: 1 ms of pre-trigger before the incident front reaches A1/A2, 2 ms
in all at 0.25 us; offsets A1 +40 mV, A2 -25 mV, B +80 mV; white noise of
3 mV on A1 and A2 and 5 mV on B (about 0.3 % of each wave), seeded.

Also writes truth.json: the values the record was built from, and
face_waves.csv: the three waves at the faces and the specimen's stress, which
the analysis should give back.
"""
import argparse
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import find_kolsky  # noqa: E402

E, rho, nu, c0, d_bar = 200e9, 8000.0, 0.29, 5000.0, 0.020
A_bar = math.pi * d_bar ** 2 / 4
LA, LB = 1.20, 0.60
Es, sy, d_s, L = 70e9, 300e6, 0.010, 0.005
A_s = math.pi * d_s ** 2 / 4
k = A_s / (E * A_bar)
dt, n, t0 = 0.25e-6, 8000, 1000e-6
va, vb = 2.1 * 10 * 200 / 4, 2 * 2.0 * 5 * 500 / 4
X_A = 0.2           # gauge A from the loaded end of the first bar, m: clear of its near field
LEAD = 30e-6        # face time before the front from which the face waves are carried (the precursor)
SPAN = 330e-6       # face waves from -LEAD: the pulse, the specimen's unloading and the bars' ringing


def incident(t):
    if t <= 0 or t >= 100e-6:
        return 0.0
    x = min(t, 100e-6 - t, 10e-6)
    return -1e-3 * math.sin(math.pi * x / 20e-6) ** 2


def bar_run(kolsky, work, name, times, strains, length, gauges, end):
    """The surface strains at `gauges` (m from the loaded end) of a round bar
    whose end carries the stress -E strain(t); their time and signals."""
    table = os.path.join(work, name + '_pulse.csv')
    # The table starts where the wave exceeds 1e-5 of its peak (the pulse is
    # zero before the table's first row): the FE bar's round-off before the
    # wave carries nothing a gauge reads.
    strains = np.asarray(strains)
    first = int(np.argmax(np.abs(strains) > 1e-5 * np.abs(strains).max()))
    with open(table, 'w') as f:
        f.write('time [s], stress [Pa]\n')
        for t, e in zip(times[first:], strains[first:]):
            f.write('%.9e,%.9e\n' % (t, -E * e))
    prm = os.path.join(work, name + '.prm')
    with open(prm, 'w') as f:
        f.write(f"""set Scene = bar_wave
set Threads = 1
subsection Bar
  set Model = axisymmetric
  set Length = {length}
  set Diameter = {d_bar}
  set Young's modulus = {E}
  set Density = {rho}
  set Poisson ratio = {nu}
  set Element order = 4
  set Element size = 4e-3
  set Far end = dashpot
end
subsection Pulse
  set Shape = table
  set Table file = {table}
end
subsection Gauges
  set Names = {', '.join('G%d' % i for i in range(len(gauges)))}
  set Axial positions = {', '.join(str(x) for x in gauges)}
  set Lateral positions = {', '.join(str(d_bar / 2) for _ in gauges)}
end
subsection Run
  set End time = {end}
end
""")
    out = os.path.join(work, name)
    p = subprocess.run([kolsky, '--quiet', prm, '--set', 'Output/Folder=' + out], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit('make_record.py: %s failed:\n%s' % (name, p.stderr))
    with h5py.File(os.path.join(out, 'run.h5'), 'r') as f:
        return f['series/gauge_G0/time'][:], [f['series/gauge_G%d/strain' % i][:] for i in range(len(gauges))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--kolsky')
    args = parser.parse_args()
    kolsky = find_kolsky(args.kolsky)
    work = tempfile.mkdtemp(prefix='lab-record-')

    # 1. The incident wave at gauge A and at the face.
    h = dt / 10
    src_t = np.arange(0, 110e-6, h)
    t1, (at_a, at_face) = bar_run(kolsky, work, 'incident', src_t, [incident(t) for t in src_t], X_A + LA + 0.2,
                                  [X_A, X_A + LA], (X_A + LA) / c0 + SPAN)
    tau = np.arange(-LEAD, SPAN - LEAD, h)  # face time
    eps_i = np.interp(tau + (X_A + LA) / c0, t1, at_face, left=0.0, right=0.0)

    # 2. The specimen between the bars.
    steps = 10
    eps_r, eps_t, rate, strain, stress = [], [], [], [], []
    sigma = eps = 0.0
    for i in range(len(tau)):
        eps_t.append(-sigma * k)
        eps_r.append(-sigma * k - eps_i[i])
        rate.append(2 * c0 * eps_r[-1] / L)
        strain.append(eps)
        stress.append(sigma)
        e_next = eps_i[min(i + 1, len(tau) - 1)]
        for j in range(steps):
            ei = eps_i[i] + (e_next - eps_i[i]) * j / steps
            r = 2 * c0 * (-sigma * k - ei) / L
            if sigma < sy or r < 0:
                sigma = min(sy, sigma + Es * r * h / steps)
            eps += r * h / steps

    # 3. The reflected and transmitted waves to their gauges.
    t2, (r_at_a,) = bar_run(kolsky, work, 'reflected', tau + LEAD, eps_r, LA + 0.2, [LA], LA / c0 + SPAN)
    t3, (t_at_b,) = bar_run(kolsky, work, 'transmitted', tau + LEAD, eps_t, LB + 0.2, [LB], LB / c0 + SPAN)

    random.seed(2026)
    time = np.arange(n) * dt
    # record time: gauge A sees the incident front at t0, the face LA / c0
    # later; the reflected and transmitted waves leave the face then.
    a_inc = np.interp(time - t0 + X_A / c0, t1, at_a, left=0.0, right=0.0)
    a_ref = np.interp(time - t0 - LA / c0 + LEAD, t2, r_at_a, left=0.0, right=0.0)
    b_tr = np.interp(time - t0 - LA / c0 + LEAD, t3, t_at_b, left=0.0, right=0.0)
    with open(os.path.join(HERE, 'record.csv'), 'w') as f:
        f.write('# synthetic Kolsky-bar record of a cylinder in compression, its waves through the\n')
        f.write('# axisymmetric FE bar: see make_record.py\n')
        f.write('"time [us]",A1_V,A2_V,B_V\n')
        for m in range(n):
            a = a_inc[m] + a_ref[m]
            bend = 0.15 * a_inc[m]
            a1 = (a + bend) * va + 0.040 + random.gauss(0, 0.003)
            a2 = (a - bend) * va - 0.025 + random.gauss(0, 0.003)
            bv = -b_tr[m] * vb + 0.080 + random.gauss(0, 0.005)
            f.write('%.2f,%.5f,%.5f,%.5f\n' % (time[m] * 1e6, a1, a2, bv))
    with open(os.path.join(HERE, 'face_waves.csv'), 'w') as f:
        f.write('# the waves at the specimen faces and the specimen, as make_record.py built them\n')
        f.write('"time [us]",incident,reflected,transmitted,stress_Pa,strain,strain_rate_per_s\n')
        for i in range(0, len(tau), 10):
            f.write('%.3f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n' % (tau[i] * 1e6, eps_i[i], eps_r[i], eps_t[i], stress[i],
                                                             strain[i], rate[i]))

    stress, rate = np.array(stress), np.array(rate)
    # The rate plateau as the analysis takes it from its waves: the samples
    # on the flow stress whose rate is within 10 % of their median (the
    # dispersed incident wave's ringing moves the rate by +-30 % around it).
    flowing = (stress >= sy * (1 - 1e-9)) & (rate > 0)
    flowing &= np.abs(rate - np.median(rate[flowing])) <= 0.1 * np.median(rate[flowing])
    truth = {
        'incident_front_at_gauge_A_s': t0,
        'transmitted_front_at_gauge_B_s': t0 + (LA + LB) / c0,
        'flow_stress_Pa': sy,
        'elastic_modulus_Pa': Es,
        'plateau_strain_rate_per_s': float(rate[flowing].mean()),
        'final_strain': float(strain[-1]),
        'incident_baseline': (0.040 - 0.025) / 2 / va,
        'transmitted_baseline': -0.080 / vb,
    }
    with open(os.path.join(HERE, 'truth.json'), 'w') as f:
        json.dump(truth, f, indent=1)
    print(json.dumps(truth, indent=1))
    print('plateau strain rate: %.1f to %.1f /s over %.1f us' % (rate[flowing].min(), rate[flowing].max(),
                                                                  flowing.sum() * h * 1e6))
    shutil.rmtree(work)


if __name__ == '__main__':
    main()
