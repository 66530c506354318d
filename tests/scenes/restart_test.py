#!/usr/bin/python3
"""Restarts a dem_lattice run from its own checkpoint, or from one that does
not belong to it, and checks what the restart does.

usage: restart_test.py KOLSKY PRM WORKDIR CASE RESTART_ENTRY [PATH=VALUE ...]

A first run of PRM (with the PATH=VALUE overrides, which must ask for
checkpoints) runs uninterrupted and leaves its last checkpoint, taken before
its end; RESTART_ENTRY is the scene's entry that names a checkpoint to
restart from ("DEM output/Restart from"). CASE is then one of
  same-run        the restart from that checkpoint gives the uninterrupted
                  run's summary (apart from wall times and the restart's own
                  record), the same series rows from the checkpoint on, bit
                  for bit, the same crack log, and (dem_lattice) the modulus
                  of the lattice theory (within 2 %);
  other-lattice   (dem_lattice) a restart with another lattice size is
                  refused: exit 2, one line naming the entry and the
                  parameter that differs;
  other:P=V       a restart of a run that sets P=V besides (another
                  parameter file) is refused the same way, naming P;
  corrupted       a restart from the checkpoint with 4 bytes overwritten is
                  refused: exit 2, one line naming the entry and the damage;
  validate        `--validate` refuses the damaged checkpoint the same way and
                  passes the intact one.
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy

RUN_KEYS = ('run.wall_time_s', 'packing.build_time_s', 'grains.build_time_s')


def flatten(node, prefix=''):
    if isinstance(node, dict):
        out = {}
        for key, value in node.items():
            out.update(flatten(value, prefix + key + '.'))
        return out
    return {prefix[:-1]: node}


def kolsky(command):
    print('running:', ' '.join(command), flush=True)
    done = subprocess.run(command, capture_output=True, text=True)
    sys.stdout.write(done.stdout + done.stderr)
    return done


def run(binary, prm, folder, sets, extra=()):
    command = [binary, prm, '--quiet', '--set', 'Output/Folder=' + folder]
    for s in list(sets) + list(extra):
        command += ['--set', s]
    return kolsky(command)


def summary(folder):
    with open(os.path.join(folder, 'summary.json')) as f:
        return flatten(json.load(f))


def series(folder):
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        rows = {name: {c: group[c][()] for c in group} for name, group in f['series'].items()}
        cracks = {c: f['dem/cracks'][c][()] for c in f['dem/cracks']} if 'dem/cracks' in f else {}
    return rows, cracks


def refused(done, words):
    failures = []
    if done.returncode != 2:
        failures.append('exit code %d, expected 2 (bad input)' % done.returncode)
    lines = [l for l in done.stderr.splitlines() if l.strip()]
    if len(lines) != 1:
        failures.append('stderr holds %d lines, expected one' % len(lines))
    for w in words:
        if w not in done.stderr:
            failures.append('the message does not say "%s"' % w)
    return failures


def same_run(binary, prm, first, checkpoint, workdir, sets, restart):
    restarted = os.path.join(workdir, 'restarted')
    done = run(binary, prm, restarted, sets, [restart + checkpoint])
    if done.returncode != 0:
        return ['the restart exited with %d' % done.returncode]
    failures = []
    a, b = summary(first), summary(restarted)
    start = b.get('restart.time_s')
    end = a.get('run.end_time_s', a.get('time.end_s'))  # dem_lattice, the platen scenes
    if start is None or not 0 < start < end:
        failures.append('the restart does not record a start (restart.time_s) within the run')
        start = 0.0
    for key in sorted(set(a) | set(b)):
        if key in RUN_KEYS or key.startswith(('restart.', 'wall_time_s.')):
            continue
        if a.get(key) != b.get(key):
            failures.append('summary %s: %r uninterrupted, %r restarted' % (key, a.get(key), b.get(key)))
    (rows_a, cracks_a), (rows_b, cracks_b) = series(first), series(restarted)
    if set(rows_a) != set(rows_b):
        failures.append('series %s uninterrupted, %s restarted' % (sorted(rows_a), sorted(rows_b)))
    resumed = False
    for name, columns in rows_b.items():
        if name not in rows_a:
            continue
        total = len(next(iter(rows_a[name].values())))
        written = len(next(iter(columns.values())))
        if 'time' in columns and written != total:
            # the rows after the checkpoint's step (the summary prints its time to 10 digits)
            k = int(numpy.searchsorted(rows_a[name]['time'], start * (1 + 1e-9), side='right'))
        else:
            # a series without a time column (its rows a suffix of the
            # uninterrupted run's), or one written whole after the run
            k = max(0, total - written)
        resumed = resumed or 0 < written < total
        for column, values in columns.items():
            if rows_a[name][column][k:].tobytes() != values.tobytes():
                failures.append('series %s/%s: the restart\'s %d rows are not the uninterrupted run\'s last %d'
                                % (name, column, len(values), total - k))
    if not resumed:
        failures.append('no series of the restart holds fewer rows than the uninterrupted run\'s: it did not resume')
    for column in cracks_a:
        if cracks_a[column].tobytes() != cracks_b[column].tobytes():
            failures.append('crack log %s differs' % column)
    if 'theory.modulus_Pa' in b and abs(b['response.modulus_Pa'] / b['theory.modulus_Pa'] - 1) > 0.02:
        failures.append('the restart\'s modulus %g Pa is not the lattice theory\'s %g Pa'
                        % (b['response.modulus_Pa'], b['theory.modulus_Pa']))
    print('restarted at t = %g s; %d cracks' % (start, b['cracks.total']))
    return failures


def main():
    binary, prm, workdir, case, entry = sys.argv[1:6]
    sets = sys.argv[6:]
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    first = os.path.join(workdir, 'uninterrupted')
    if run(binary, prm, first, sets).returncode != 0:
        print('FAILED: the uninterrupted run failed')
        return 1
    checkpoint = os.path.join(first, 'dem_checkpoint.bin')
    if not os.path.exists(checkpoint):
        print('FAILED: the uninterrupted run left no checkpoint')
        return 1
    damaged = os.path.join(workdir, 'damaged.bin')
    shutil.copy(checkpoint, damaged)
    with open(damaged, 'r+b') as f:
        f.seek(os.path.getsize(damaged) // 2)
        f.write(b'\xde\xad\xbe\xef')
    restart = entry + '='
    if case == 'same-run':
        failures = same_run(binary, prm, first, checkpoint, workdir, sets, restart)
    elif case == 'other-lattice':
        done = run(binary, prm, os.path.join(workdir, 'other'), sets, [restart + checkpoint, 'Lattice/Columns=20'])
        failures = refused(done, [entry, 'Lattice/Columns = 30', 'this run has 20'])
    elif case.startswith('other:'):
        other = case[len('other:'):]
        done = run(binary, prm, os.path.join(workdir, 'other'), sets, [restart + checkpoint, other])
        failures = refused(done, [entry, other.split('=')[0], 'this run has'])
    elif case == 'corrupted':
        done = run(binary, prm, os.path.join(workdir, 'corrupted'), sets, [restart + damaged])
        failures = refused(done, [entry, 'damaged'])
        if os.path.exists(os.path.join(workdir, 'corrupted', 'summary.json')):
            failures.append('the refused run wrote a summary')
    elif case == 'validate':
        command = [binary, '--validate', prm] + sum([['--set', s] for s in sets], [])
        failures = refused(kolsky(command + ['--set', restart + damaged]), [entry, 'damaged'])
        if kolsky(command + ['--set', restart + checkpoint]).returncode != 0:
            failures.append('--validate refuses the intact checkpoint')
    else:
        print('unknown case ' + case)
        return 1
    if failures:
        print('FAILED:\n' + '\n'.join(failures))
        return 1
    print('1 passed, 0 failed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
