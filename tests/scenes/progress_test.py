#!/usr/bin/python3
"""Runs a scene with stderr not a terminal and checks the progress lines.

usage: progress_test.py KOLSKY PRM SCENE WORKDIR

Without --quiet, stderr must hold at least one progress line of SCENE (its
phase, the simulated time against the end, the share done and the wall time),
each a line of its own with no carriage return; stdout must hold none. With
--quiet, stderr must hold none. Both runs must finish with exit code 0.
"""
import os
import re
import subprocess
import sys

LINE = re.compile(r'^(\S+): [^,]+, t = [0-9.]+ (us|ms) of [0-9.]+ (us|ms) \([0-9]+ %\), wall [0-9]+ s')


def run(kolsky, prm, folder, extra):
    result = subprocess.run([kolsky, prm, '--set', 'Output/Folder=' + folder] + extra,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=600)
    return result.returncode, result.stdout.decode(), result.stderr.decode()


def progress_lines(text, scene):
    return [line for line in text.split('\n') if LINE.match(line) and line.startswith(scene + ':')]


def main():
    kolsky, prm, scene, workdir = sys.argv[1:5]
    failures = []
    code, out, err = run(kolsky, prm, os.path.join(workdir, 'shown'), [])
    print('stderr of the run without --quiet:\n' + err)
    if code != 0:
        failures.append('exit code %d without --quiet' % code)
    if not progress_lines(err, scene):
        failures.append('no progress line of %s on stderr' % scene)
    if '\r' in err:
        failures.append('a carriage return on stderr, which is not a terminal')
    if progress_lines(out, scene):
        failures.append('a progress line on stdout')
    code, out, err = run(kolsky, prm, os.path.join(workdir, 'quiet'), ['--quiet'])
    if code != 0:
        failures.append('exit code %d with --quiet' % code)
    if progress_lines(err, scene):
        failures.append('progress lines on stderr with --quiet: ' + err)
    for f in failures:
        print('FAILED: ' + f)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
