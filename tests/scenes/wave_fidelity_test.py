#!/usr/bin/python3
"""Runs examples/wave-fidelity/run.py --quick and checks its numbers against
theory and against the study's own bounds.

usage: wave_fidelity_test.py KOLSKY RUN_PY WORKDIR

- fem1d p = 2 against d'Alembert: the observed order in h of the Test 1
  pulse (a C1 smooth ramp, whose spectrum falls as omega^-3, so that the
  dispersion error of a second-order scheme gives order 5/3) lies in
  [1.5, 2.0];
- the fem2d strip of E = 420 GPa, nu = 0 carries d'Alembert's solution of
  that material (a uniform axial wave is an exact solution of the nu = 0
  strip): below 2e-4 at p = 4, h = 12.5 mm;
- the particle bar of 0.4 mm disks (rounded to 0.397 mm) against that twin:
  below 1e-3 (the study measures 6.5e-4, falling at first order in the
  radius), and three times below the strip of the same modulus with nu = 0.3
  (4.2e-3): the particle bar carries the waves of nu = 0;
- the measured wave speeds (half-peak arrivals at 0.25 and 0.5 m) against
  rod theory: fem1d steel sqrt(210e9 / 7800) within 1e-4, the particle bar
  sqrt(420e9 / 7800) (its compressive modulus, twice the bond's) within 1e-3;
- the strip and round references change less from their second to their
  last level than from their first to their second;
- a second run.py in the same folder reuses every run (none is run again)
  and gives the same errors.
"""
import json
import math
import os
import shutil
import subprocess
import sys

kolsky, run_py, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
subprocess.run(['/usr/bin/python3', run_py, '--kolsky', kolsky, '--out', work, '--quick'], check=True)
with open(os.path.join(work, 'wave-fidelity.json')) as f:
    study = json.load(f)
rows = study['rows']
failures = []


def check(ok, what):
    print('%s: %s' % ('ok' if ok else 'FAILED', what))
    if not ok:
        failures.append(what)


def row(family, resolution):
    return next(r for r in rows if r['family'] == family and r['resolution'] == resolution)


orders = next(o['orders'] for o in study['orders'] if o['family'] == 'fem1d' and o['p'] == 2)
check(orders and all(1.5 <= x <= 2.0 for x in orders), 'fem1d p = 2 orders %s in [1.5, 2.0]' % orders)
twin = row('fem2d twin', 'p = 4, h = 12.5 mm')
check(twin['l2'] < 2e-4, "fem2d twin against d'Alembert at 420 GPa: %.2e < 2e-4" % twin['l2'])
particles = row('particles', 'r = 0.3968 mm')
poisson = row('fem2d 420 GPa nu 0.3', 'p = 4, h = 12.5 mm')
check(particles['l2'] < 1e-3, 'particle bar (0.4 mm) against its twin: %.2e < 1e-3' % particles['l2'])
check(3.0 * particles['l2'] < poisson['l2'],
      'particle bar error %.2e three times below that of nu = 0.3 (%.2e)' % (particles['l2'], poisson['l2']))
c1 = row('fem1d', 'p = 2, h = 5 mm')['c']
check(abs(c1 / math.sqrt(210e9 / 7800) - 1) < 1e-4, 'fem1d wave speed %.2f m/s' % c1)
check(abs(particles['c'] / math.sqrt(420e9 / 7800) - 1) < 1e-3, 'particle bar wave speed %.2f m/s' % particles['c'])
for ref in ('strip', 'round'):
    changes = [r['change'] for r in study['reference_levels'] if r['reference'] == ref]
    check(len(changes) >= 2 and changes[-1] < changes[0], '%s reference changes %s decrease' % (ref, changes))
subprocess.run(['/usr/bin/python3', run_py, '--kolsky', kolsky, '--out', work, '--quick'], check=True)
with open(os.path.join(work, 'wave-fidelity.json')) as f:
    again = json.load(f)
check(again['reused_runs'] == again['runs'] == study['runs'] and study['reused_runs'] == 0,
      'the second run reuses %d of %d runs (the first %d)' % (again['reused_runs'], again['runs'], study['reused_runs']))
check([r.get('l2') for r in again['rows']] == [r.get('l2') for r in rows], 'the second run gives the same errors')
sys.exit(1 if failures else 0)
