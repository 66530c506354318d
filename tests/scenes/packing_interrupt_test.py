#!/usr/bin/python3
"""Interrupts a scene while it packs a large specimen and checks that the
signal is heeded within a second.

usage: packing_interrupt_test.py KOLSKY PRM WORKDIR [SIGNAL]

PRM builds a specimen (the specimen scene); the test packs a 300 mm disc of
it (about 1.7 million particles, half a minute of packing), sends the signal
(SIGINT unless named) two seconds after the run's start line, and expects: exit code 3 (stopped
early) within a second of the signal, a message that the run stopped while
packing the specimen, and a summary that says it was aborted by that signal.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time


def main():
    kolsky, prm, workdir = sys.argv[1:4]
    signal_name = sys.argv[4] if len(sys.argv) > 4 else 'SIGINT'
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    folder = os.path.join(workdir, 'results')
    run = subprocess.Popen([kolsky, prm, '--set', 'Output/Folder=' + folder, '--set', 'Specimen/Diameter=0.3'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    # The start line comes once the stop handlers are in place (a slow
    # start-up must not take the signal's default action for Kolsky's).
    first = run.stdout.readline().decode()
    time.sleep(2)
    if run.poll() is not None or 'results in' not in first:
        print(first + run.stdout.read().decode())
        print('FAILED: the run ended before the signal (exit code %s)' % run.poll())
        return 1
    sent = time.monotonic()
    run.send_signal(getattr(signal, signal_name))
    try:
        output = run.communicate(timeout=60)[0].decode()
    except subprocess.TimeoutExpired:
        run.kill()
        print('FAILED: the run went on for a minute after %s' % signal_name)
        return 1
    late = time.monotonic() - sent
    print(first + output)
    print('the run ended %.2f s after %s' % (late, signal_name))
    failures = []
    if run.returncode != 3:
        failures.append('exit code %d, expected 3 (a run stopped early)' % run.returncode)
    if late > 1.0:
        failures.append('the run ended %.2f s after the signal, expected within 1 s' % late)
    if 'while packing the specimen' not in output:
        failures.append('no message that the run stopped while packing the specimen')
    try:
        with open(os.path.join(folder, 'summary.json')) as f:
            summary = json.load(f)
        if summary['run']['status'] != 'aborted' or signal_name not in summary['run'].get('stop_reason', ''):
            failures.append('summary run.status %r, stop_reason %r: expected aborted by %s'
                            % (summary['run']['status'], summary['run'].get('stop_reason'), signal_name))
    except (OSError, ValueError, KeyError) as e:
        failures.append('no readable summary: %s' % e)
    for failure in failures:
        print('FAILED:', failure)
    if not failures:
        print('the packing heeded %s' % signal_name)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
