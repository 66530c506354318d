#!/usr/bin/python3
"""Writes lab_record.csv: an oscilloscope-like record of a Brazilian-disc
test on two different bars, for the analyze_shpb_lab scene test.

Incident bar: steel, E 200 GPa, measured c0 5000 m/s, d 20 mm, two quarter
bridges (A1, A2) on opposite sides 1.0 m from the specimen, GF 2.1, 10 V,
gain 200 (1050 V per strain), compression negative; they also read a bending
strain of +-20 % of the incident wave, which their mean cancels.
Transmitted bar: aluminium, E 70 GPa, 2700 kg/m^3, d 20 mm, a half bridge
0.5 m from the specimen, GF 2.0, 5 V, gain 500 (2500 V per strain),
compression positive.
Disc: D 20 mm, t 10 mm. Both faces carry P(tau) = 12,566 N sin^2(pi (tau -
5 us) / 100 us) (tau from the incident front's arrival at the face), so the
disc stress 2 P / (pi D t) peaks at 40.0 MPa at tau = 55 us. The incident wave
at the face is -500e-6 sin^2(pi tau / 100 us); the transmitted strain is
-P / (E_B A_B); the reflected is -P / (E_A A_A) - eps_i (equal forces).
Record: 1 ms of pre-trigger before the incident front reaches A1/A2, 2 ms in
all at 0.5 us; offsets A1 +50 mV, A2 -20 mV, B +100 mV; white noise of 2 mV
(A1, A2) and 4 mV (B), seeded.
"""
import math
import random

EA, cA, AA = 200e9, 5000.0, math.pi * 0.01 ** 2
EB, rhoB, AB = 70e9, 2700.0, math.pi * 0.01 ** 2
cB = math.sqrt(EB / rhoB)
LA, LB = 1.0, 0.5
T, delay, t0 = 100e-6, 5e-6, 1000e-6
P0 = 0.4 * 500e-6 * EA * AA
dt, n = 0.5e-6, 4000
va, vb = 2.1 * 10 * 200 / 4, 2 * 2.0 * 5 * 500 / 4


def s2(x):
    return math.sin(math.pi * x / T) ** 2 if 0 < x < T else 0.0


def eps_i(tau):
    return -500e-6 * s2(tau)


def force(tau):
    return P0 * s2(tau - delay)


def eps_r(tau):
    return -force(tau) / (EA * AA) - eps_i(tau)


def eps_t(tau):
    return -force(tau) / (EB * AB)


random.seed(23)
with open('lab_record.csv', 'w') as f:
    f.write('# synthetic lab record: see make_lab_record.py\n')
    f.write('"time [us]",A1_V,A2_V,B_V\n')
    for k in range(n):
        t = k * dt
        a = eps_i(t - t0) + eps_r(t - t0 - 2 * LA / cA)
        bend = 0.2 * eps_i(t - t0)
        b = eps_t(t - t0 - LA / cA - LB / cB)
        a1 = (a + bend) * va + 0.05 + random.gauss(0, 0.002)
        a2 = (a - bend) * va - 0.02 + random.gauss(0, 0.002)
        bv = -b * vb + 0.1 + random.gauss(0, 0.004)
        f.write('%.2f,%.5f,%.5f,%.5f\n' % (t * 1e6, a1, a2, bv))
