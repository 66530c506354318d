#!/usr/bin/python3
"""Interrupts a scene while it builds a large model, before its time loop,
and checks that the signal is heeded within a second in every step of the
build (issue 19, finding 12).

usage: build_interrupt_test.py KOLSKY PRM WORKDIR

PRM is a dem_lattice file (tests/scenes/kill_dem_lattice.prm); the test
makes its lattice 1500 x 1200 (1.8 million particles, 5 million contacts:
seconds of placing the particles, searching their neighbours, filling the
contact list and bonding) and sends SIGTERM at several times after the
run's start line, one run each. Each run must end with exit code 3 within about a
second of its own CPU time after the signal (LIMIT), its summary aborted by SIGTERM; the stop messages say
which step of the build each signal met.
"""
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

DELAYS = (0.3, 1.0, 2.0, 3.0, 4.5, 6.0, 8.0, 10.0)
# "Within a second" of the run's own computing, with room (an unchecked step
# of the build takes several seconds): the CPU time the run spends after the
# signal, which another busy process on the machine does not stretch as it
# stretches the wall time.
LIMIT = 1.5


def cpu_seconds(pid):
    """User and system CPU time of a running process, s."""
    with open('/proc/%d/stat' % pid) as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def interrupt(kolsky, prm, folder, delay):
    run = subprocess.Popen([kolsky, prm, '--quiet', '--set', 'Output/Folder=' + folder, '--set', 'Threads=1',
                            '--set', 'Lattice/Columns=1500', '--set', 'Lattice/Rows=1200'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    # The start line comes once the stop handlers are in place.
    first = run.stdout.readline().decode()
    time.sleep(delay)
    if run.poll() is not None or 'results in' not in first:
        return ['%.1f s: the run ended before the signal (exit code %s): %s%s'
                % (delay, run.poll(), first, run.stdout.read().decode())]
    children_before = children_cpu_seconds()
    cpu_at_signal = cpu_seconds(run.pid)
    sent = time.monotonic()
    run.send_signal(signal.SIGTERM)
    try:
        output = run.communicate(timeout=60)[0].decode()
    except subprocess.TimeoutExpired:
        run.kill()
        run.wait()
        return ['%.1f s: the run went on for a minute after SIGTERM' % delay]
    late = time.monotonic() - sent
    # the run's whole CPU time, known once it is reaped, less what it had used
    cpu_late = children_cpu_seconds() - children_before - cpu_at_signal
    stopped = [l for l in output.splitlines() if 'stopped by signal' in l]
    print('%.1f s after the start: exit %d, %.2f s (%.2f s of CPU) after the signal: %s'
          % (delay, run.returncode, late, cpu_late, stopped[0] if stopped else output.strip()))
    failures = []
    if run.returncode != 3:
        failures.append('%.1f s: exit code %d, expected 3 (a run stopped early)' % (delay, run.returncode))
    if cpu_late > LIMIT:
        failures.append('%.1f s: the run computed for %.2f s of CPU (%.2f s of wall time) after the signal, expected '
                        'within %g s' % (delay, cpu_late, late, LIMIT))
    try:
        with open(os.path.join(folder, 'summary.json')) as f:
            summary = json.load(f)['run']
        if summary['status'] != 'aborted' or 'SIGTERM' not in summary.get('stop_reason', ''):
            failures.append('%.1f s: summary run.status %r, stop_reason %r: expected aborted by SIGTERM'
                            % (delay, summary['status'], summary.get('stop_reason')))
    except (OSError, ValueError, KeyError) as e:
        failures.append('%.1f s: no readable summary (%s)' % (delay, e))
    return failures


def main():
    kolsky, prm, workdir = sys.argv[1:4]
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    failures = []
    for k, delay in enumerate(DELAYS):
        failures += interrupt(kolsky, prm, os.path.join(workdir, 'run%d' % k), delay)
        shutil.rmtree(os.path.join(workdir, 'run%d' % k), ignore_errors=True)
    if failures:
        print('FAILED:\n' + '\n'.join(failures))
        return 1
    print('1 passed, 0 failed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
