#!/usr/bin/python3
"""Interrupts a running scene with a signal (SIGINT unless named) once bonds
have broken and checks what it keeps.

usage: interrupt_test.py KOLSKY PRM SERIES CRACK_COLUMNS WORKDIR [SIGNAL]

SERIES is the time series to watch, CRACK_COLUMNS its comma-separated crack
count columns. The run must exit with code 3 (stopped early), its summary
must say it was aborted by that signal, and run.h5 must hold the crack log of the
bonds broken so far: at least as many records as the last flushed row of the
series counted, all at times the run had reached, each with a position and
an orientation in [0, 180) degrees.
"""
import json
import os
import signal
import sys

from live_run import start_and_wait  # sets HDF5_USE_FILE_LOCKING before h5py loads
import h5py  # noqa: E402
import numpy  # noqa: E402


def cracks_on_disk(path, series, columns):
    try:
        with h5py.File(path, 'r') as f:
            group = f['series'][series]
            if group[columns[0]].shape[0] == 0:
                return 0
            return int(sum(group[c][-1] for c in columns))
    except (OSError, KeyError):
        return 0


def main():
    kolsky, prm, series, crack_columns, workdir = sys.argv[1:6]
    signal_name = sys.argv[6] if len(sys.argv) > 6 else 'SIGINT'
    columns = crack_columns.split(',')
    started = start_and_wait(kolsky, prm, workdir, lambda h5: cracks_on_disk(h5, series, columns) > 0)
    if started is None:
        print('FAILED: the scene ended before it could be interrupted (make it longer)')
        return 1
    run, folder, h5 = started
    counted = cracks_on_disk(h5, series, columns)
    run.send_signal(getattr(signal, signal_name))
    output = run.communicate(timeout=120)[0].decode()
    print(output)
    failures = []
    if run.returncode != 3:
        failures.append('exit code %d, expected 3 (a run stopped early)' % run.returncode)
    with open(os.path.join(folder, 'summary.json')) as f:
        summary = json.load(f)
    if summary['run']['status'] != 'aborted' or signal_name not in summary['run'].get('stop_reason', ''):
        failures.append('summary run.status %r, stop_reason %r: expected aborted by %s'
                        % (summary['run']['status'], summary['run'].get('stop_reason'), signal_name))
    with h5py.File(h5, 'r') as f:
        if 'dem/cracks/time' not in f:
            failures.append('run.h5 holds no crack log (/dem/cracks)')
        else:
            t = f['dem/cracks/time'][:]
            angle = f['dem/cracks/angle'][:]
            x, y = f['dem/cracks/x'][:], f['dem/cracks/y'][:]
            reached = f['series'][series]['time'][-1]
            print('crack log: %d records; the last flushed row counted %d' % (len(t), counted))
            if len(t) < counted:
                failures.append('the crack log holds %d records, fewer than the %d the series counted'
                                % (len(t), counted))
            if len(t) and not (numpy.all(numpy.isfinite(x)) and numpy.all(numpy.isfinite(y))):
                failures.append('crack positions are not finite')
            if len(t) and not (numpy.all(angle >= 0) and numpy.all(angle < 180)):
                failures.append('crack orientations outside [0, 180) degrees')
            if len(t) and not numpy.all(t >= 0):
                failures.append('crack times before the start')
            # between the last flush and the signal the run goes on for well under 0.01 s of model time
            if len(t) and t.max() > reached + 0.01:
                failures.append('crack times past anything the run reached')
    for failure in failures:
        print('FAILED:', failure)
    if not failures:
        print('the interrupted run kept its crack log beside its series')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
