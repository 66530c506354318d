#!/usr/bin/python3
"""Writes synthetic_record.csv: the gauge signals of an SHPB test built from
known waves, for the analyze_shpb scene test.

Steel bars, E 210 GPa, rho 7800 kg/m^3, d 50 mm (round), gauge A 0.75 m and
gauge B 0.375 m from the specimen. The incident wave at the face is
eps_i(t) = -400e-6 sin^2(pi t / 120 us); the specimen passes on
eps_t(t) = 0.3 eps_i(t - 10 us) and reflects eps_r = eps_t - eps_i, so both
faces carry P = 0.3 * 400e-6 * E * A * sin^2(...): peak 49,480 N at 70 us after
the incident front reaches the face, sigma = 2 P / (pi D t) = 41.997 MPa for
D 50 mm, t 15 mm. The front passes gauge A at 20 us. Signals are written as
quarter-bridge voltages (GF 2.1, 5 V excitation, gain 100), time in us.

Three specimen gauges across the loading axis read C sigma(t) elastically,
with compliances that differ twofold, so that no one strain level could time
them all (C1 = 1.6 / 42.3 GPa at the centre, C2 = C3 = 3.3 / 42.3 GPa),
until a crack opens under them: SG1 at 60 us, SG2 and SG3 at 71 us after the
front reaches the face (a crack running 12.5 mm at 1136 m/s, the paper's
simulated speed), each adding an opening strain growing at 5e3 /s (a 4 mm
gauge spanning a crack that opens at 20 m/s).
"""
import math

E, rho = 210e9, 7800.0
c = math.sqrt(E / rho)
ta, tb = 0.75 / c, 0.375 / c
T, delay, t0, amp = 120e-6, 10e-6, 20e-6, -400e-6
volts_per_strain = 2.1 * 5.0 * 100.0 / 4.0


def pulse(t):
    return math.sin(math.pi * t / T) ** 2 if 0 < t < T else 0.0


def incident(t):
    return amp * pulse(t)


def transmitted(t):
    return 0.3 * amp * pulse(t - delay)


def reflected(t):
    return transmitted(t) - incident(t)


sigma_peak = 0.3 * (-amp) * E * math.pi * 0.05 ** 2 / 4 * 2 / (math.pi * 0.05 * 0.015)
specimen_gauges = [(1.6 / 42.3e9, 60e-6), (3.3 / 42.3e9, 71e-6), (3.3 / 42.3e9, 71e-6)]
opening_rate = 5e3


def specimen_gauge(compliance, t_crack, tau):
    eps = compliance * sigma_peak * pulse(tau - delay)
    return eps + (opening_rate * (tau - t_crack) if tau > t_crack else 0.0)


with open('synthetic_record.csv', 'w') as f:
    f.write('time_us,gauge_A_V,gauge_B_V,SG1_V,SG2_V,SG3_V\n')
    for k in range(4500):
        t = k * 0.2e-6
        a = incident(t - t0) + reflected(t - t0 - 2 * ta)
        b = transmitted(t - t0 - ta - tb)
        tau = t - t0 - ta  # time since the front reached the face
        sg = [specimen_gauge(c, tc, tau) * volts_per_strain for c, tc in specimen_gauges]
        f.write('%.4f,%.9e,%.9e,%.9e,%.9e,%.9e\n' % (t * 1e6, a * volts_per_strain, b * volts_per_strain, *sg))
