#!/usr/bin/python3
"""Element maps that are not whole images are refused with one line.

usage: truncated_image_test.py KOLSKY PRM WORKDIR

PRM is a specimen file whose grains come from the GeoMAC element maps
(params/specimen-geomac-maps.prm). Each case replaces its first map with a
broken copy in WORKDIR and expects exit code 2 and a stderr of exactly one
line, Kolsky's, naming the entry and saying what is wrong: libjpeg decodes
a truncated JPEG to a partial image padded with grey, with only a warning
of its own on stderr, and OpenCV logs its own lines for a file it cannot
decode.
"""
import os
import shutil
import subprocess
import sys


def case(kolsky, prm, workdir, name, data, expected):
    broken = os.path.join(workdir, name)
    with open(broken, 'wb') as f:
        f.write(data)
    maps = ', '.join([broken] + [os.path.join(os.path.dirname(prm), '../tests/data/geomac', m)
                                 for m in ('2-Mg.jpg', '4-Fe.jpg')])
    run = subprocess.run([kolsky, prm, '--set', 'Output/Folder=' + os.path.join(workdir, 'results'),
                          '--set', 'Grains/Element maps=' + maps], capture_output=True, text=True)
    print('%s: exit %d\n%s' % (name, run.returncode, run.stderr))
    failures = []
    if run.returncode != 2:
        failures.append('%s: exit code %d, expected 2' % (name, run.returncode))
    lines = run.stderr.splitlines()
    if len(lines) != 1:
        failures.append('%s: %d lines on stderr, expected Kolsky\'s one' % (name, len(lines)))
    for text in ['Grains/Element maps', expected]:
        if text not in run.stderr:
            failures.append('%s: stderr lacks %r' % (name, text))
    return failures


def main():
    kolsky, prm, workdir = sys.argv[1:4]
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    with open(os.path.join(os.path.dirname(prm), '../tests/data/geomac/1-Si.jpg'), 'rb') as f:
        whole = f.read()
    failures = case(kolsky, prm, workdir, 'truncated.jpg', whole[:len(whole) // 2], 'cut short')
    failures += case(kolsky, prm, workdir, 'not-an-image.jpg', b'\xff\xd8\xff' + b'no image here' * 40 + b'\xff\xd9',
                     'OpenCV cannot decode it')
    for failure in failures:
        print('FAILED:', failure)
    if not failures:
        print('broken element maps are refused with one line')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
