#!/usr/bin/env python3
"""The dispersion correction of analyze-shpb checked against a second method:
the axisymmetric FE bar, not the Pochhammer-Chree propagator it inverts.

A 20 mm steel bar (bar_wave, Model = axisymmetric, p = 4, h = 4 mm) carries a
10 us half-sine past two surface gauges, A at 0.1 m and B at 0.5 m. Their
strains become a record for analyze-shpb with A as the incident gauge 0.4 m
from a "face" at B, and B as the transmitted gauge a micrometre behind it
(the bars are one bar, so the transmitted wave at the face is B's signal).
The incident wave at the face is then A's signal carried 0.4 m by the
analysis: by c0 alone (correction none) or by the Pochhammer-Chree phase
velocity (correction on). Either is compared with B over the analysed
window: the corrected one must be well closer.

Three more gauges at B's x give the section's mean strain (a Gauss rule in
r^2). With the radial factors on (the first mode's surface-to-mean ratio per
frequency) the analysis's waves are the section's mean: A carried to B, and
B itself (carried a micrometre), must then come closer to B's mean than
without them.

usage: dispersion_fe_check_test.py KOLSKY BAR_PRM WORKDIR
"""
import json
import os
import subprocess
import sys

import h5py
import numpy as np

# Bounds from the run this test was written with (doc/analyze-shpb.md):
# over the analysed window (89 us from the front at the face), 0.476 by c0
# alone and 0.052 corrected, relative L2. The corrected error does not move
# with the mesh (the same on 2.5 mm cells), so it is not the FE bar's
# discretisation but what the first mode's phase alone leaves out of a real
# bar's wave: most of it sits in the late ringing (0.025 over the first
# 40 us). The bounds keep a margin of 1.5 on it and of 1.35 on the
# uncorrected error, which a correction that did nothing could not meet.
CORRECTED_MAX = 0.08
UNCORRECTED_MIN = 0.35
RATIO_MAX = 0.2
# With Record/Radial factors = true the analysis turns the surface strain
# into the section's mean (M1-M3 give B's): A carried to B against B's mean
# 0.074 without the factors and 0.032 with them; B's own surface against its
# mean 0.066 and 0.031 (the same on 2.5 mm cells). Margins of 1.4 on the
# errors with the factors; the ratios are 0.43 and 0.47.
RADIAL_MAX = 0.045
RADIAL_RATIO_MAX = 0.6


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}:\n{p.stderr}")
    return p


def analyse(kolsky, prm, record, out, correction, more=()):
    sets = [f"Output/Folder={out}", f"Record/Dispersion correction={correction}", *more]
    run([kolsky, "analyze-shpb", record, prm] + [x for v in sets for x in ("--set", v)])
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        s = f["series/three_wave"]
        return {k: s[k][:] for k in s.keys()}, json.load(open(os.path.join(out, "summary.json")))


def main():
    kolsky, bar_prm, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    bar_out = os.path.join(work, "bar")
    run([kolsky, bar_prm, "--set", f"Output/Folder={bar_out}", "--set", "Output/If folder holds a run=replace"])
    with h5py.File(os.path.join(bar_out, "run.h5"), "r") as f:
        t = f["series/gauge_A/time"][:]
        a = f["series/gauge_A/strain"][:]
        b = f["series/gauge_B/strain"][:]
        # the section's mean strain at B by the 3-point Gauss rule in r^2
        mean_b = (5 * f["series/gauge_M1/strain"][:] + 8 * f["series/gauge_M2/strain"][:]
                  + 5 * f["series/gauge_M3/strain"][:]) / 18
        xa = json.load(open(os.path.join(bar_out, "summary.json")))["gauge"]["A"]["x_m"]
        xb = json.load(open(os.path.join(bar_out, "summary.json")))["gauge"]["B"]["x_m"]
    # A pre-trigger of zeros, as an oscilloscope's record would have
    # before the pulse: the analysis's baseline and noise come from it.
    dt = t[1] - t[0]
    pre = 400
    time = np.concatenate([t[0] - dt * np.arange(pre, 0, -1), t]) + dt * pre
    rng = np.random.default_rng(1)
    noise = 1e-7  # strain; 2e-4 of the 5e-4 pulse, so the fronts are found where they are
    a = np.concatenate([np.zeros(pre), a]) + noise * rng.standard_normal(len(time))
    b = np.concatenate([np.zeros(pre), b]) + noise * rng.standard_normal(len(time))
    mean_b = np.concatenate([np.zeros(pre), mean_b])
    record = os.path.join(work, "record.csv")
    with open(record, "w") as f:
        f.write("time,A,B\n")
        for row in zip(time, a, b):
            f.write("%.12e,%.9e,%.9e\n" % row)
    prm = os.path.join(work, "analysis.prm")
    with open(prm, "w") as f:
        f.write(f"""set Scene = analyze_shpb
subsection Record
  set Incident column = A
  set Transmitted column = B
  set Window end = record
end
subsection Incident bar
  set Young's modulus = 210e9
  set Density = 7800
  set Poisson's ratio = 0.3
  set Diameter = 0.02
  set Gauge distance = {xb - xa}
end
subsection Transmitted bar
  set Young's modulus = 210e9
  set Density = 7800
  set Poisson's ratio = 0.3
  set Diameter = 0.02
  set Gauge distance = 1e-6
end
subsection Specimen
  set Shape = cylinder
  set Diameter = 0.01
  set Length = 0.005
end
""")
    errors, mean_errors, own_errors = {}, {}, {}
    c0 = (210e9 / 7800) ** 0.5
    for correction, radial in (("none", "false"), ("pochhammer-chree", "false"), ("pochhammer-chree", "true")):
        name = correction + ("+radial" if radial == "true" else "")
        s, summary = analyse(kolsky, prm, record, os.path.join(work, name), correction,
                             ["Record/Radial factors=" + radial])
        inc, tr = s["incident_strain"], s["transmitted_strain"]
        # the whole analysed window: B's dispersed ringing runs to its end
        # (4 % of the peak 60 us after the front)
        errors[name] = float(np.linalg.norm(inc - tr) / np.linalg.norm(tr))
        # B's section mean on the face clock, where the analysis takes B's
        # surface from: the incident front plus (L_A + L_B) / c0
        front = summary["three_wave"]["incident_front_at_gauge_A_s"]
        mean = np.interp(front + (xb - xa + 1e-6) / c0 + s["time"], time, mean_b)
        mean_errors[name] = float(np.linalg.norm(inc - mean) / np.linalg.norm(mean))
        # B itself, turned (or not) into its section's mean at the face
        # a micrometre away: the radial factors alone
        own_errors[name] = float(np.linalg.norm(tr - mean) / np.linalg.norm(mean))
    print(f"relative L2 of A carried to B against B's surface: by c0 {errors['none']:.4f}, "
          f"Pochhammer-Chree {errors['pochhammer-chree']:.4f}")
    print(f"relative L2 of A carried to B against B's section mean: by c0 {mean_errors['none']:.4f}, "
          f"Pochhammer-Chree {mean_errors['pochhammer-chree']:.4f}, "
          f"with the radial factors {mean_errors['pochhammer-chree+radial']:.4f}")
    print(f"relative L2 of B's surface against its section mean: as it is {own_errors['pochhammer-chree']:.4f}, "
          f"with the radial factors {own_errors['pochhammer-chree+radial']:.4f}")
    ok = (errors["pochhammer-chree"] < CORRECTED_MAX and errors["none"] > UNCORRECTED_MIN
          and errors["pochhammer-chree"] < RATIO_MAX * errors["none"])
    if not ok:
        sys.exit(f"FAIL: want corrected < {CORRECTED_MAX}, uncorrected > {UNCORRECTED_MIN}, "
                 f"ratio < {RATIO_MAX}")
    for what, e in (("A carried to B", mean_errors), ("B's own surface", own_errors)):
        if not (e["pochhammer-chree+radial"] < RADIAL_MAX
                and e["pochhammer-chree+radial"] < RADIAL_RATIO_MAX * e["pochhammer-chree"]):
            sys.exit(f"FAIL: {what}: want the error against the section mean with the radial factors "
                     f"< {RADIAL_MAX} and < {RADIAL_RATIO_MAX} of the error without them")
    # the factors come from the correction's mode shape: without it they are refused
    p = subprocess.run([kolsky, "analyze-shpb", record, prm, "--set", f"Output/Folder={work}/refused",
                        "--set", "Record/Radial factors=true"], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    if p.returncode != 2 or len(lines) != 1 or "Record/Radial factors" not in lines[0] \
            or "Dispersion correction = pochhammer-chree" not in lines[0]:
        sys.exit(f"FAIL: radial factors without the correction: exit {p.returncode}, {p.stderr!r}")
    print("PASS")


if __name__ == "__main__":
    main()
