#!/usr/bin/python3
"""Writes record.csv: a synthetic but realistic oscilloscope record of a
Kolsky-bar compression test on a metal cylinder, built from stated bar and
specimen values, for analysis by `kolsky lab-record.prm`.

Bars (identical): steel, E 200 GPa, measured c0 5000 m/s (so rho = E / c0^2
= 8000 kg/m^3), d 20 mm. Incident bar: two quarter bridges A1, A2 on
opposite sides 1.20 m from the specimen face (GF 2.1, 10 V, gain 200: 1050 V
per strain, compression negative), each also reading a bending strain of
+-15 % of the incident wave that their mean cancels. Transmitted bar: a half
bridge B 0.60 m from the face (GF 2.0, 5 V, gain 500: 2500 V per strain),
wired so that compression reads positive.

Specimen: a cylinder, d 10 mm, L 5 mm, elastic with E_s 70 GPa up to a flow
stress of 300 MPa, then perfectly plastic; it unloads elastically.

The incident wave at the face is -1e-3 with 10 us sin^2 ramps either side of
an 80 us top. In equilibrium the 1-wave relations fix the rest: eps_t =
-sigma A_s / (E A_b), eps_r = eps_t - eps_i, and the specimen's strain rate
2 c0 eps_r / L drives sigma through its law (integrated here in steps of
10 ps). On the flow plateau the rate is 2 c0 (1e-3 - 300 MPa A_s / (E A_b))
/ L = 1250 /s.

Record: 1 ms of pre-trigger before the incident front reaches A1/A2, 2 ms
in all at 0.25 us; offsets A1 +40 mV, A2 -25 mV, B +80 mV; white noise of
3 mV on A1 and A2 and 5 mV on B (about 0.3 % of each wave), seeded.

Also writes truth.json: the values the record was built from.
"""
import json
import math
import random

E, c0, d_bar = 200e9, 5000.0, 0.020
A_bar = math.pi * d_bar ** 2 / 4
LA, LB = 1.20, 0.60
Es, sy, d_s, L = 70e9, 300e6, 0.010, 0.005
A_s = math.pi * d_s ** 2 / 4
k = A_s / (E * A_bar)
dt, n, t0 = 0.25e-6, 8000, 1000e-6
va, vb = 2.1 * 10 * 200 / 4, 2 * 2.0 * 5 * 500 / 4


def incident(t):
    if t <= 0 or t >= 100e-6:
        return 0.0
    x = min(t, 100e-6 - t, 10e-6)
    return -1e-3 * math.sin(math.pi * x / 20e-6) ** 2


# The specimen between the bars, on a grid of dt / 10 from the front's
# arrival at the face.
h, steps = dt / 10, 1000
tau, eps_r, eps_t, rate, strain = [], [], [], [], []
sigma = eps = 0.0
for i in range(int(250e-6 / h)):
    t = i * h
    tau.append(t)
    eps_t.append(-sigma * k)
    eps_r.append(-sigma * k - incident(t))
    rate.append(2 * c0 * eps_r[-1] / L)
    strain.append(eps)
    for j in range(steps):
        r = 2 * c0 * (-sigma * k - incident(t + j * h / steps)) / L
        if sigma < sy or r < 0:
            sigma = min(sy, sigma + Es * r * h / steps)
        eps += r * h / steps


def at(values, t):
    s = t / h
    if s <= 0 or s >= len(values) - 1:
        return 0.0
    i = int(s)
    return values[i] + (s - i) * (values[i + 1] - values[i])


random.seed(2026)
with open('record.csv', 'w') as f:
    f.write('# synthetic Kolsky-bar record of a cylinder in compression: see make_record.py\n')
    f.write('"time [us]",A1_V,A2_V,B_V\n')
    for m in range(n):
        t = m * dt
        a = incident(t - t0) + at(eps_r, t - t0 - 2 * LA / c0)
        bend = 0.15 * incident(t - t0)
        b = at(eps_t, t - t0 - LA / c0 - LB / c0)
        a1 = (a + bend) * va + 0.040 + random.gauss(0, 0.003)
        a2 = (a - bend) * va - 0.025 + random.gauss(0, 0.003)
        bv = -b * vb + 0.080 + random.gauss(0, 0.005)
        f.write('%.2f,%.5f,%.5f,%.5f\n' % (t * 1e6, a1, a2, bv))

plateau = 2 * c0 * (1e-3 - sy * k) / L
truth = {
    'incident_front_at_gauge_A_s': t0,
    'transmitted_front_at_gauge_B_s': t0 + (LA + LB) / c0,
    'flow_stress_Pa': sy,
    'elastic_modulus_Pa': Es,
    'plateau_strain_rate_per_s': plateau,
    'final_strain': strain[-1],
    'incident_baseline': (0.040 - 0.025) / 2 / va,
    'transmitted_baseline': -0.080 / vb,
}
with open('truth.json', 'w') as f:
    json.dump(truth, f, indent=1)
print(json.dumps(truth, indent=1))
