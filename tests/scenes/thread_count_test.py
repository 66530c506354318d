#!/usr/bin/python3
"""Runs a scene on 1 and on 2 threads and compares the two runs bit for bit.

usage: thread_count_test.py KOLSKY PRM WORKDIR [PATH=VALUE ...]

Each PATH=VALUE is passed to both runs as --set. The summaries must hold the
same keys with the same values, apart from the thread count and the wall
times; every dataset of run.h5 outside /input (the series, the crack log, the
fragments) must hold the same bits.
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy

# Keys that say how the run went rather than what it computed.
RUN_KEYS = ('run.threads', 'run.wall_time_s', 'wall_seconds', 'packing.build_time_s', 'grains.build_time_s')
RUN_PREFIXES = ('wall_time_s.',)


def flatten(node, prefix=''):
    if isinstance(node, dict):
        out = {}
        for key, value in node.items():
            out.update(flatten(value, prefix + key + '.'))
        return out
    if isinstance(node, list):
        out = {}
        for i, value in enumerate(node):
            out.update(flatten(value, prefix + str(i) + '.'))
        return out
    return {prefix[:-1]: node}


def computed(summary):
    return {k: v for k, v in flatten(summary).items()
            if k not in RUN_KEYS and not k.startswith(RUN_PREFIXES)}


def datasets(path):
    found = {}
    with h5py.File(path, 'r') as f:
        def visit(name, item):
            if isinstance(item, h5py.Dataset) and not name.startswith('input') and name != 'summary.json':
                found[name] = item[()]
        f.visititems(visit)
    return found


def run(kolsky, prm, folder, threads, sets):
    command = [kolsky, prm, '--quiet', '--set', 'Output/Folder=' + folder, '--set', 'Threads=%d' % threads]
    for s in sets:
        command += ['--set', s]
    print('running:', ' '.join(command), flush=True)
    done = subprocess.run(command, capture_output=True, text=True)
    sys.stdout.write(done.stdout + done.stderr)
    if done.returncode != 0:
        raise SystemExit('FAILED: exit code %d on %d threads' % (done.returncode, threads))
    with open(os.path.join(folder, 'summary.json')) as f:
        return computed(json.load(f)), datasets(os.path.join(folder, 'run.h5'))


def main():
    kolsky, prm, workdir = sys.argv[1:4]
    sets = sys.argv[4:]
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    one = run(kolsky, prm, os.path.join(workdir, 'threads_1'), 1, sets)
    two = run(kolsky, prm, os.path.join(workdir, 'threads_2'), 2, sets)
    failures = []
    for key in sorted(set(one[0]) | set(two[0])):
        if one[0].get(key) != two[0].get(key):
            failures.append('summary %s: %r on 1 thread, %r on 2' % (key, one[0].get(key), two[0].get(key)))
    for name in sorted(set(one[1]) | set(two[1])):
        a, b = one[1].get(name), two[1].get(name)
        if a is None or b is None:
            failures.append('run.h5 %s exists on one thread count only' % name)
        elif numpy.asarray(a).tobytes() != numpy.asarray(b).tobytes():
            failures.append('run.h5 %s differs' % name)
    print('%d summary entries and %d datasets compared' % (len(one[0]), len(one[1])))
    if failures:
        print('FAILED:\n' + '\n'.join(failures))
        return 1
    print('1 passed, 0 failed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
