#!/usr/bin/python3
"""Kills a running scene with SIGKILL and reads its run.h5 back.

usage: kill_test.py KOLSKY PRM WORKDIR

The run flushes run.h5 every 0.2 s of wall time. Once its first time series
has rows on disk, the process is killed without warning; the file must then
open in h5py and in h5dump, hold the parameter file as run, the code version
and start time, and series whose columns are all of one length with finite
values, none of them past what the run had reached.
"""
import os
import signal
import subprocess
import sys
import time

from live_run import start_and_wait  # sets HDF5_USE_FILE_LOCKING before h5py loads
import h5py  # noqa: E402
import numpy  # noqa: E402


def series_rows(path):
    """Rows on disk of the first series, or 0 while the file is not readable."""
    try:
        with h5py.File(path, 'r') as f:
            for group in f['series'].values():
                for column in group.values():
                    return column.shape[0]
    except (OSError, KeyError):
        return 0
    return 0


def main():
    kolsky, prm, workdir = sys.argv[1:4]
    started = start_and_wait(kolsky, prm, workdir, lambda h5: series_rows(h5) > 0)
    if started is None:
        print('FAILED: the scene ended before it could be killed (make it longer)')
        return 1
    run, folder, h5 = started
    time.sleep(0.5)  # let it write a few more flushes
    run.send_signal(signal.SIGKILL)
    run.wait()
    print('killed with SIGKILL; exit status', run.returncode)
    failures = []
    if run.returncode != -signal.SIGKILL:
        failures.append('the process was not killed by SIGKILL')
    with open(prm) as f:
        prm_text = f.read()
    with h5py.File(h5, 'r') as f:
        if f['input/parameters.prm'][()].decode() != prm_text:
            failures.append('/input/parameters.prm differs from the parameter file')
        for key in ('kolsky_version', 'git_revision', 'start_time_utc', 'scene'):
            if key not in f.attrs:
                failures.append('attribute %s missing' % key)
        total = 0
        for name, group in f['series'].items():
            lengths = {c.shape[0] for c in group.values()}
            if len(lengths) > 1:
                failures.append('series %s has columns of different lengths %s' % (name, sorted(lengths)))
            for cname, column in group.items():
                values = column[()]
                if not numpy.all(numpy.isfinite(values)):
                    failures.append('series %s/%s holds values that are not finite' % (name, cname))
                if 'unit' not in column.attrs:
                    failures.append('series %s/%s has no unit' % (name, cname))
            total += max(lengths) if lengths else 0
            print('series %-12s %d rows' % (name, max(lengths) if lengths else 0))
        if total == 0:
            failures.append('no rows survived')
    dump = subprocess.run(['h5dump', '-H', h5], capture_output=True, text=True)
    if dump.returncode != 0:
        failures.append('h5dump cannot read the file: ' + dump.stderr.strip())
    if os.path.exists(os.path.join(folder, 'summary.json')):
        failures.append('a summary.json exists although the run never finished')
    if failures:
        print('FAILED:\n' + '\n'.join(failures))
        return 1
    print('1 passed, 0 failed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
