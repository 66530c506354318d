#!/usr/bin/python3
"""Runs one scene and checks its summary against expected numbers.

usage: check_scene.py KOLSKY PRM EXPECTED WORKDIR

EXPECTED holds one check a line ('#' starts a comment):
    <summary.key>  <   LIMIT            the value is below LIMIT
    <summary.key>  >   LIMIT            the value is above LIMIT
    <summary.key>  ~   VALUE  RELTOL    |value - VALUE| <= RELTOL * |VALUE|
    <summary.key>  ==  VALUE  ABSTOL    |value - VALUE| <= ABSTOL
    <summary.key>  is  TEXT             a string (or true/false) equals TEXT
    <summary.key>  absent              the summary has no such key
    (list elements are key.0, key.1, ...)
    exit           CODE                 the run's exit code (default 0)
    stderr         TEXT...              stderr contains TEXT (the rest of the line)
    set            PATH=VALUE           passed as --set PATH=VALUE
    option         --OPTION             passed as is (--validate)
The expected values come from theory or an independent reference, never from
an earlier output of the code itself; each file says where its numbers come
from.
"""
import json
import os
import shutil
import subprocess
import sys


def lookup(summary, key):
    node = summary
    for part in key.split('.'):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]  # a list element: key.0, key.1, ...
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise KeyError(key)
    return node


def main():
    kolsky, prm, expected, workdir = sys.argv[1:5]
    checks, sets, options, want_exit, want_stderr = [], [], [], 0, []
    with open(expected) as f:
        for number, raw in enumerate(f, 1):
            line = raw.split('#', 1)[0].strip()
            if not line:
                continue
            words = line.split()
            if words[0] == 'exit':
                want_exit = int(words[1])
            elif words[0] == 'stderr':
                want_stderr.append(line.split(None, 1)[1])
            elif words[0] == 'set':
                sets.append(line.split(None, 1)[1])
            elif words[0] == 'option':
                options.append(words[1])
            else:
                checks.append((number, words))

    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    command = [kolsky, prm, '--set', 'Output/Folder=' + os.path.join(workdir, 'results')]
    for s in sets:
        command += ['--set', s]
    command += options
    print('running:', ' '.join(command), flush=True)
    run = subprocess.run(command, capture_output=True, text=True)
    sys.stdout.write(run.stdout)
    sys.stdout.write(run.stderr)
    failures = []
    if run.returncode != want_exit:
        failures.append('exit code %d, expected %d' % (run.returncode, want_exit))
    for text in want_stderr:
        if text not in run.stderr:
            failures.append('stderr lacks: %s' % text)

    if checks:
        path = os.path.join(workdir, 'results', 'summary.json')
        try:
            with open(path) as f:
                summary = json.load(f)
        except (OSError, ValueError) as e:
            failures.append('cannot read %s: %s' % (path, e))
            summary = None
        for number, words in checks:
            if summary is None:
                break
            key, op = words[0], words[1]
            if op == 'absent':
                try:
                    lookup(summary, key)
                    ok = False
                except KeyError:
                    ok = True
                print(('ok    ' if ok else 'FAIL  ') + '%s absent' % key)
                if not ok:
                    failures.append('line %d: the summary has %s, expected none' % (number, key))
                continue
            try:
                value = lookup(summary, key)
            except KeyError:
                failures.append('line %d: summary has no key %s' % (number, key))
                continue
            if op == 'is':
                ok = str(value).lower() == ' '.join(words[2:]).lower() if isinstance(value, bool) \
                    else str(value) == ' '.join(words[2:])
                detail = '%s is %r' % (key, value)
            else:
                if value is None:
                    failures.append('line %d: %s is not a number (null)' % (number, key))
                    continue
                ref = float(words[2])
                if op == '<':
                    ok = value < ref
                elif op == '>':
                    ok = value > ref
                elif op == '~':
                    ok = abs(value - ref) <= float(words[3]) * abs(ref)
                elif op == '==':
                    ok = abs(value - ref) <= float(words[3])
                else:
                    failures.append('line %d: unknown check %r' % (number, op))
                    continue
                detail = '%s = %.9g (%s %s)' % (key, value, op, ' '.join(words[2:]))
            print(('ok    ' if ok else 'FAIL  ') + detail)
            if not ok:
                failures.append('line %d: %s' % (number, detail))

    if failures:
        print('\n'.join(['FAILED:'] + failures))
        return 1
    print('all %d checks passed' % (len(checks) + len(want_stderr) + 1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
