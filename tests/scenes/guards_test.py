#!/usr/bin/python3
"""The stability guards (doc/model.md 2.4, "Guards") fire on cases built to
trigger them, and not on the shipped parameter files.

usage: guards_test.py KOLSKY SOURCE_DIR WORKDIR

Each stop is exit code 3 with one line: the summary's run.status is
"aborted", run.stop_reason the guard's message, and run.h5 holds the series
rows written up to the stop, none past it. The numbers a message gives are
checked against each other (a particle outside the box it names, a travel
that is its speed times the step over its radius, a new stable step below
the step in use and that below the step at the start); the step that
follows the stable step down is checked against a run at a fixed step below
both: the energy balance closes as well across the change as without one.
"""
import json
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy

NUMBER = r'([-+0-9.eE]+)'
failures = []


def check(condition, what):
    print(('ok      ' if condition else 'FAILED  ') + what)
    if not condition:
        failures.append(what)


def run(kolsky, prm, folder, *sets):
    if os.path.exists(folder):
        shutil.rmtree(folder)
    args = [kolsky, prm, '--set', 'Output/Folder=' + folder]
    for s in sets:
        args += ['--set', s]
    p = subprocess.run(args, capture_output=True, text=True)
    summary = {}
    path = os.path.join(folder, 'summary.json')
    if os.path.exists(path):
        with open(path) as f:
            summary = json.load(f)
    return p.returncode, p.stdout + p.stderr, summary


def check_stop(name, code, output, summary, folder, prefix, rows_before=True):
    """Exit 3, one line on the console, the summary's reason, run.h5 flushed
    (with rows, when the stop comes after the first row)."""
    check(code == 3, '%s: exit code 3 (got %d)' % (name, code))
    reason = summary.get('run', {}).get('stop_reason', '')
    check(summary.get('run', {}).get('status') == 'aborted', '%s: run.status is aborted' % name)
    check(reason.startswith(prefix), '%s: run.stop_reason starts with %r: %s' % (name, prefix, reason))
    check(reason in output and '\n' not in reason, '%s: the reason is one line on the console' % name)
    end = None
    m = re.search(r'at t = ' + NUMBER + ' s', reason)
    if m:
        end = float(m.group(1))
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        rows, latest = 0, -1.0
        for group in f['series'].values():
            if 'time' not in group:
                continue  # shpb's specimen gauges run on the time from the front's arrival
            t = group['time'][()]
            rows += len(t)
            if len(t):
                latest = max(latest, float(t[-1]))
                check(bool(numpy.all(numpy.isfinite(t))), '%s: the flushed series are finite' % name)
        if rows_before:
            check(rows > 0, '%s: run.h5 holds the rows written before the stop (%d)' % (name, rows))
        check(end is not None and latest <= end * (1 + 1e-9),
              '%s: no row past the stop at t = %s s (last %g s)' % (name, end, latest))
        check('summary.json' in f, '%s: run.h5 holds the summary' % name)
    check('checks' in summary.get('time_step', {}) and 'escape_domain_m' in summary.get('guards', {}),
          '%s: the summary holds the guards\' counts and domain' % name)
    return reason


def numbers_after(text, label):
    m = re.search(re.escape(label) + r'\s*' + NUMBER, text)
    return float(m.group(1)) if m else float('nan')


def main():
    kolsky, source, work = sys.argv[1:4]
    here = os.path.join(source, 'tests', 'scenes')
    lattice = os.path.join(here, 'guards_lattice.prm')
    disc = os.path.join(here, 'guards_disc.prm')
    os.makedirs(work, exist_ok=True)

    # Escape, out of the domain: the 1e5 m/s pulse flings disks out of the box.
    folder = os.path.join(work, 'lattice_escape')
    code, out, s = run(kolsky, lattice, folder)
    reason = check_stop('escape (domain)', code, out, s, folder, 'escape: particle ')
    m = re.search(r'at \(' + NUMBER + ', ' + NUMBER + r'\) m, moving at ' + NUMBER + r' m/s, left the domain \['
                  + NUMBER + ', ' + NUMBER + r'\] x \[' + NUMBER + ', ' + NUMBER + r'\] m', reason)
    check(m is not None, 'escape (domain): the message names the place, the speed and the box')
    if m:
        x, y, speed, x0, x1, y0, y1 = map(float, m.groups())
        # four significant digits: outside or on the box's edge as printed
        check(not (x0 < x < x1 and y0 < y < y1), 'escape (domain): the particle is outside the box it names')
        # The hexagonal lattice of 20 x 4 disks of R = 0.1 mm spans w = 41 R
        # (its odd rows shifted by R) by h = (2 + 3 sqrt 3) R; the box is that
        # grown by w on each side (four significant digits in the message).
        r = 1e-4
        w, h = 41 * r, (2 + 3 * 3 ** 0.5) * r
        check(abs((x1 - x0) - 3 * w) < 2e-3 * w and abs((y1 - y0) - (h + 2 * w)) < 2e-3 * w,
              'escape (domain): the box, %g x %g m, is the lattice grown by its size on each side (%g x %g)'
              % (x1 - x0, y1 - y0, 3 * w, h + 2 * w))
        check(speed > 1000, 'escape (domain): the particle moves faster than any test drives (%g m/s)' % speed)

    # Escape, too fast for its step: 1600 m/s at the lattice's stable step
    # (the driven column's travel check allows up to 1689 m/s), with a
    # travel limit of 0.1 radius a step.
    folder = os.path.join(work, 'lattice_speed')
    code, out, s = run(kolsky, lattice, folder, 'Loading/Pulse velocity=1600', 'Integration/Time step=0',
                       'Integration/Escape travel=0.1')
    reason = check_stop('escape (speed)', code, out, s, folder, 'escape: particle ')
    m = re.search(r'radius ' + NUMBER + r' m\).*moving at ' + NUMBER + r' m/s, moves ' + NUMBER +
                  r' of its radius in one step of ' + NUMBER + ' s', reason)
    check(m is not None, 'escape (speed): the message names the speed, the travel and the step')
    if m:
        radius, speed, share, dt = map(float, m.groups())
        check(share > 0.1, 'escape (speed): the travel %g of a radius exceeds the limit 0.1' % share)
        check(abs(share - speed * dt / radius) < 2e-3 * share,
              'escape (speed): the travel is speed x step / radius (%g against %g)' % (share, speed * dt / radius))

    # The case: the 1e5 m/s pulse on the shipped lattice is refused
    # before it starts (the driven column would travel 5.9 radii a step)...
    shipped_pulse = os.path.join(source, 'params', 'dem-lattice-pulse.prm')
    folder = os.path.join(work, 'pulse_1e5')
    code, out, s = run(kolsky, shipped_pulse, folder, 'Loading/Pulse velocity=1e5')
    check(code == 2 and 'Pulse velocity' in s.get('run', {}).get('stop_reason', ''),
          '1e5 m/s pulse at the stable step: refused, exit 2, naming Loading/Pulse velocity')
    # ...and at a step small enough for the driven column, the default guards
    # stop it (the energy guard, at its first check, before the first row).
    folder = os.path.join(work, 'pulse_1e5_small_step')
    code, out, s = run(kolsky, lattice, folder, 'Integration/Energy growth limit=0.05')
    check_stop('1e5 m/s pulse at 5e-11 s, default guards', code, out, s, folder, 'the DEM energy balance',
               rows_before=False)

    # The stable step computed again: a set step between the new stable step
    # and the one at the start stops the run.
    folder = os.path.join(work, 'disc_step_stop')
    code, out, s = run(kolsky, disc, folder, 'Integration/Time step=6.4e-9')
    reason = check_stop('stable step (set step)', code, out, s, folder, 'stable step: the DEM step in use ')
    used = numbers_after(reason, 'in use')
    new = numbers_after(reason, 'exceeds the stable step')
    start = numbers_after(reason, ' s (')
    check(new < used < start, 'stable step (set step): new limit %g < step in use %g < limit at the start %g'
          % (new, used, start))
    check('particles touch a wall' in reason and 'dominated by' in reason,
          'stable step (set step): the message says what changed and what limits the step')

    # Time step = 0: the run takes the new stable step and says so; its
    # energy balance closes as a run at a fixed step below both does.
    folder = os.path.join(work, 'disc_step_follows')
    code, out, s = run(kolsky, disc, folder)
    check(code == 0, 'stable step (Time step = 0): the run completes (exit %d)' % code)
    ts = s.get('time_step', {})
    check(ts.get('changes', 0) >= 1, 'stable step (Time step = 0): time_step.changes = %s' % ts.get('changes'))
    check(ts.get('smallest_s', 1) < ts.get('stable_s', 0),
          'stable step (Time step = 0): the smallest step %s s is below the one at the start %s s'
          % (ts.get('smallest_s'), ts.get('stable_s')))
    e = s.get('energy', {})
    followed = abs(e.get('residual_J', 1)) / e.get('input_work_J', 1)
    code, out, f = run(kolsky, disc, os.path.join(work, 'disc_fixed_step'), 'Integration/Time step=6.0e-9')
    e = f.get('energy', {})
    fixed = abs(e.get('residual_J', 1)) / e.get('input_work_J', 1)
    check(code == 0 and f.get('time_step', {}).get('changes', 1) == 0,
          'a fixed step of 6.0 ns, below the stable step all along, changes nothing')
    check(followed < 5e-4 and followed < 3 * fixed,
          'the energy balance closes across the change of step (%.3g of the input work; %.3g at the fixed step)'
          % (followed, fixed))

    # Escape in the block: a margin of 1e-7 of its size, so that its
    # Poisson bulge leaves the box (the wiring of the guard in uniaxial_compression).
    folder = os.path.join(work, 'block_escape')
    code, out, s = run(kolsky, os.path.join(here, 'uniaxial_compression.prm'), folder,
                       'Integration/Escape margin=1e-7', 'Integration/Escape speed=0')
    check_stop('escape (block)', code, out, s, folder, 'escape: particle ')

    # Escape in the SHPB's coupled phase: a travel limit of 1e-6 radius a
    # step, which the elastic disc's particles pass once the pulse moves them
    # (the wiring of the guard in shpb).
    folder = os.path.join(work, 'shpb_escape')
    code, out, s = run(kolsky, os.path.join(here, 'shpb_elastic_disc.prm'), folder, 'Integration/Escape travel=1e-6')
    check_stop('escape (shpb)', code, out, s, folder, 'escape: particle ')

    # Never on the shipped files: the lattice pulse to its end, the static
    # disc and block for their first steps.
    for name, sets in (('dem-lattice-pulse', ()),
                       ('brazilian-granite-static', ('Integration/Maximum time=2e-7',)),
                       ('uniaxial-granite-static', ('Integration/Maximum time=2e-7',))):
        folder = os.path.join(work, 'shipped_' + name)
        code, out, s = run(kolsky, os.path.join(source, 'params', name + '.prm'), folder, *sets)
        check(code == 0 and s.get('run', {}).get('status') == 'completed' and
              s.get('time_step', {}).get('checks', -1) >= 0,
              'params/%s.prm: no guard fires (exit %d, %s)' % (name, code, s.get('run', {}).get('stop_reason', '')))

    print('%d failed' % len(failures) if failures else 'all passed')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
