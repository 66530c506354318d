#!/usr/bin/python3
"""What a results folder promises: one run at a time, a reused folder
cleared or refused as asked, a run.h5 that opens whenever the run is killed,
and a live run.h5 that `kolsky csv` explains.

usage: results_folder_test.py CASE KOLSKY LONG_PRM SHORT_PRM WORKDIR

LONG_PRM runs for minutes (it is killed or stopped by the test); SHORT_PRM
completes in seconds. CASE is one of:
  busy        a second run into the folder of a live run exits 2 naming the
              folder and the first run's pid (or, asked to, runs into a new
              folder), and the first run, stopped by SIGINT, leaves a run.h5
              with every row it had flushed
  reused      a folder holding an earlier run's files is cleared of them
              (replace, the default; the user's own files stay), refused
              untouched (refuse), or left for a new folder beside it (new)
  early_kill  SIGKILL at several instants just after run.h5 appears leaves a
              run.h5 that opens in h5py
  live_csv    `kolsky csv` on a live run.h5 says that the run still writes it
              and how to read it
"""
import os
import signal
import subprocess
import sys
import time

# The test reads the live file of the first run (HDF5 reads this when the
# library starts, so before h5py loads); the kolsky processes it starts get
# the environment without it.
KOLSKY_ENV = dict(os.environ)
KOLSKY_ENV.pop('HDF5_USE_FILE_LOCKING', None)
os.environ['HDF5_USE_FILE_LOCKING'] = 'FALSE'
import h5py  # noqa: E402


def start(kolsky, prm, folder, *sets, env=KOLSKY_ENV):
    command = [kolsky, prm, '--quiet', '--set', 'Output/Folder=' + folder]
    for s in sets:
        command += ['--set', s]
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)


def run(kolsky, prm, folder, *sets, env=KOLSKY_ENV):
    process = start(kolsky, prm, folder, *sets, env=env)
    out, err = process.communicate(timeout=300)
    return process.returncode, out.decode(), err.decode()


def rows(h5):
    """Rows of each series on disk, or None while the file does not open."""
    try:
        with h5py.File(h5, 'r') as f:
            return {name: min(c.shape[0] for c in group.values()) for name, group in f['series'].items()}
    except (OSError, KeyError, ValueError, RuntimeError):
        return None


def wait_for_rows(process, h5, timeout=120):
    deadline = time.time() + timeout
    while time.time() < deadline and process.poll() is None:
        r = rows(h5)
        if r and all(n > 0 for n in r.values()):
            return r
        time.sleep(0.1)
    return None


def busy(kolsky, long_prm, short_prm, workdir, failures):
    folder = os.path.join(workdir, 'busy')
    first = start(kolsky, long_prm, folder, 'Output/Flush interval=0.2')
    h5 = os.path.join(folder, 'run.h5')
    if wait_for_rows(first, h5) is None:
        first.kill()
        failures.append('the first run wrote no rows: %s' % first.communicate()[1].decode())
        return
    size_before = os.path.getsize(h5)
    # with HDF5's own file lock, and without it (what readers are told to set)
    for env in (KOLSKY_ENV, dict(KOLSKY_ENV, HDF5_USE_FILE_LOCKING='FALSE')):
        code, _, err = run(kolsky, short_prm, folder, env=env)
        print('second run: exit %d: %s' % (code, err.strip()))
        if code != 2:
            failures.append('the second run exited %d, expected 2' % code)
        if len(err.strip().splitlines()) != 1:
            failures.append('the second run printed %d lines on stderr, expected one' % len(err.strip().splitlines()))
        for text in ('Output/Folder', folder, 'pid %d' % first.pid, 'choose another Output/Folder'):
            if text not in err:
                failures.append('the second run\'s message lacks %r' % text)
    code, out, err = run(kolsky, short_prm, folder, 'Output/If folder holds a run=new')
    print('a run asked for a new folder: exit %d: %s' % (code, out.strip().splitlines()[0] if out.strip() else err))
    if code != 0 or not os.path.exists(os.path.join(folder + '-2', 'summary.json')):
        failures.append('a run asked for a new folder: exit %d, no %s-2/summary.json: %s' % (code, folder, err))
    if first.poll() is not None:
        failures.append('the first run ended (exit %d) when the others started' % first.returncode)
    if os.path.getsize(h5) < size_before:
        failures.append('run.h5 shrank from %d to %d bytes' % (size_before, os.path.getsize(h5)))
    time.sleep(0.5)
    flushed = rows(h5)
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=120)
    if first.returncode != 3:
        failures.append('the first run exited %d after SIGINT, expected 3' % first.returncode)
    final = rows(h5)
    print('first run: rows flushed before the stop %s, in the file after it %s' % (flushed, final))
    if final is None:
        failures.append('the first run\'s run.h5 does not open')
    elif flushed and any(final.get(name, 0) < n for name, n in flushed.items()):
        failures.append('the first run\'s run.h5 lost rows: %s after %s' % (final, flushed))


def reused(kolsky, long_prm, short_prm, workdir, failures):
    folder = os.path.join(workdir, 'reused')
    code, _, err = run(kolsky, short_prm, folder)
    if code != 0:
        failures.append('the first run exited %d: %s' % (code, err))
        return
    # what an earlier, longer run would have left beside it, and a file of the user's
    stale = ['dem_checkpoint.bin', 'particles_3.vtu', 'three_wave.csv']
    for name in stale + ['notes.txt']:
        with open(os.path.join(folder, name), 'w') as f:
            f.write('stale\n')
    # the lock file is the claim of whichever run looks at the folder last
    def contents():
        return {name: (os.path.getmtime(os.path.join(folder, name)), os.path.getsize(os.path.join(folder, name)))
                for name in os.listdir(folder) if name != '.kolsky.lock'}
    before = contents()

    code, _, err = run(kolsky, short_prm, folder, 'Output/If folder holds a run=refuse')
    print('refuse: exit %d: %s' % (code, err.strip()))
    if code != 2 or 'Output/Folder' not in err or folder not in err or 'earlier run' not in err:
        failures.append('refuse: exit %d, %r; expected exit 2 naming Output/Folder, the folder and the earlier run'
                        % (code, err.strip()))
    after = contents()
    if after != before:
        failures.append('refuse changed the folder: %s -> %s' % (sorted(before), sorted(after)))

    code, _, err = run(kolsky, short_prm, folder, 'Output/If folder holds a run=new')
    if code != 0 or contents() != before or not os.path.exists(os.path.join(folder + '-2', 'run.h5')):
        failures.append('new: exit %d (%s); expected the run in %s-2 and the folder untouched' % (code, err, folder))

    code, _, err = run(kolsky, short_prm, folder)
    if code != 0:
        failures.append('replace: exit %d: %s' % (code, err))
    left = sorted(os.listdir(folder))
    print('replace: the folder holds', left)
    for name in stale:
        if name in left:
            failures.append('replace left the earlier run\'s %s' % name)
    for name in ('notes.txt', 'run.h5', 'summary.json'):
        if name not in left:
            failures.append('replace: %s is missing' % name)


def early_kill(kolsky, long_prm, short_prm, workdir, failures):
    for attempt, delay in enumerate((0.0, 0.005, 0.01, 0.02, 0.05, 0.1)):
        folder = os.path.join(workdir, 'early_kill_%d' % attempt)
        process = start(kolsky, long_prm, folder)
        h5 = os.path.join(folder, 'run.h5')
        deadline = time.time() + 30
        while not os.path.exists(h5) and process.poll() is None and time.time() < deadline:
            time.sleep(0.001)
        time.sleep(delay)
        process.send_signal(signal.SIGKILL)
        process.communicate()
        if not os.path.exists(h5):
            failures.append('kill %d: no run.h5 appeared' % attempt)
            continue
        try:
            with h5py.File(h5, 'r') as f:
                prm = f['input/parameters.prm'][()]
            print('killed %.3f s after run.h5 appeared: it opens (%d bytes of parameters)' % (delay, len(prm)))
        except (OSError, KeyError) as e:
            failures.append('killed %.3f s after run.h5 appeared: it does not open: %s' % (delay, e))


def live_csv(kolsky, long_prm, short_prm, workdir, failures):
    folder = os.path.join(workdir, 'live_csv')
    process = start(kolsky, long_prm, folder, 'Output/Flush interval=0.2')
    h5 = os.path.join(folder, 'run.h5')
    if wait_for_rows(process, h5) is None:
        failures.append('the run wrote no rows')
    csv = subprocess.run([kolsky, 'csv', h5, 'dem_loading'], capture_output=True, text=True, env=KOLSKY_ENV)
    process.kill()
    process.communicate()
    print('kolsky csv: exit %d: %s' % (csv.returncode, csv.stderr.strip()))
    for text in ('still being written', 'pid %d' % process.pid, 'HDF5_USE_FILE_LOCKING=FALSE'):
        if text not in csv.stderr:
            failures.append('the message lacks %r' % text)
    if csv.returncode != 2 or len(csv.stderr.strip().splitlines()) != 1:
        failures.append('exit %d with %d lines, expected exit 2 and one line'
                        % (csv.returncode, len(csv.stderr.strip().splitlines())))


def main():
    case, kolsky, long_prm, short_prm, workdir = sys.argv[1:6]
    subprocess.run(['rm', '-rf', workdir])
    os.makedirs(workdir)
    failures = []
    {'busy': busy, 'reused': reused, 'early_kill': early_kill, 'live_csv': live_csv}[case](
        kolsky, long_prm, short_prm, workdir, failures)
    for failure in failures:
        print('FAILED:', failure)
    if not failures:
        print('passed')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
