#!/usr/bin/python3
"""A specimen saved by the specimen scene and loaded by the shpb scene is the
specimen the shpb scene builds itself: same particles, same bonds, and, on
one thread, the same run to round-off. A loaded disc with a flattening angle
is cut at its flats.

usage: specimen_file_test.py KOLSKY SPLITTING_PRM WORKDIR

SPLITTING_PRM is tests/scenes/shpb_splitting.prm: its Specimen, Minerals and
Intergranular subsections are copied into a specimen-scene file, so both
paths start from one recipe.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys


def run(kolsky, prm, folder, overrides=()):
    command = [kolsky, prm, '--set', 'Output/Folder=' + folder, '--set', 'Threads=1']
    for o in overrides:
        command += ['--set', o]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit('FAILED: %s exited with %d:\n%s%s' % (' '.join(command), result.returncode, result.stdout,
                                                      result.stderr))
    with open(os.path.join(folder, 'summary.json')) as f:
        return json.load(f), result.stdout


def recipe_subsections(prm_text):
    """The Specimen, Minerals and Intergranular subsections of a parameter file, as text."""
    blocks = re.findall(r'^subsection (?:Specimen|Minerals|Intergranular)\n.*?^end\n', prm_text, re.M | re.S)
    if len(blocks) < 2:
        sys.exit('FAILED: expected Specimen and Minerals subsections in the splitting test file')
    return ''.join(blocks)


def main():
    kolsky, splitting_prm, workdir = sys.argv[1:4]
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    with open(splitting_prm) as f:
        recipe = recipe_subsections(f.read())
    specimen_prm = os.path.join(workdir, 'specimen.prm')
    with open(specimen_prm, 'w') as f:
        f.write('set Scene = specimen\n' + recipe)
    failures = []

    def check(name, ok, detail):
        print('%s  %s: %s' % ('ok  ' if ok else 'FAIL', name, detail))
        if not ok:
            failures.append(name)

    run(kolsky, specimen_prm, os.path.join(workdir, 'made'))
    specimen_file = os.path.join(workdir, 'made', 'specimen.h5')
    check('specimen file written', os.path.isfile(specimen_file), specimen_file)

    # Both round: the specimen scene saves the round disc the recipe packs,
    # whatever flattening the splitting test itself asks for.
    round_disc = ['Specimen source/Flattening angle=0']
    built, _ = run(kolsky, splitting_prm, os.path.join(workdir, 'built'), round_disc)
    loaded, _ = run(kolsky, splitting_prm, os.path.join(workdir, 'loaded'),
                    round_disc + ['Specimen source/Source=file', 'Specimen source/File=' + specimen_file])
    for key in ('particles', 'bonds', 'grains'):
        check('specimen.' + key, built['specimen'][key] == loaded['specimen'][key],
              'built %s, loaded %s' % (built['specimen'][key], loaded['specimen'][key]))
    # One thread, the same particles, bonds and strengths: the same arithmetic.
    for key in ('dynamic_tensile_strength_Pa', 'time_of_peak_s'):
        a, b = built[key], loaded[key]
        check(key, abs(a - b) <= 1e-12 * abs(a), 'built %.12g, loaded %.12g' % (a, b))
    check('cracks.total', built['cracks']['total'] == loaded['cracks']['total'],
          'built %d, loaded %d' % (built['cracks']['total'], loaded['cracks']['total']))

    # The loaded disc cut at flats of loading angle 20 deg: the particles
    # wholly inside |x| <= R cos(10 deg) stay, so each face lies at most that
    # far from the centre and less than a largest particle diameter inside.
    cut, stdout = run(kolsky, splitting_prm, os.path.join(workdir, 'cut'),
                      ['Specimen source/Source=file', 'Specimen source/File=' + specimen_file,
                       'Specimen source/Flattening angle=20'])
    radius = 0.5 * built['specimen']['diameter_m']
    r_min = float(re.search(r'set Minimum radius\s*=\s*(\S+)', recipe).group(1))
    ratio = re.search(r'set Radius ratio\s*=\s*(\S+)', recipe)
    r_max = r_min * (float(ratio.group(1)) if ratio else 1.66)  # 1.66: the Radius ratio default
    limit = 2 * radius * math.cos(math.radians(10))
    between = cut['specimen']['distance_between_faces_m']
    check('particles cut by the flats', cut['specimen']['particles_cut_by_flats'] > 0,
          str(cut['specimen']['particles_cut_by_flats']))
    check('particles kept', cut['specimen']['particles'] + cut['specimen']['particles_cut_by_flats'] ==
          built['specimen']['particles'], '%d + %d against %d' % (
              cut['specimen']['particles'], cut['specimen']['particles_cut_by_flats'], built['specimen']['particles']))
    check('distance between the flats', limit - 4 * r_max < between <= limit * (1 + 1e-12),
          '%.6g m, flats at %.6g m apart' % (between, limit))
    # The run says when a face rests on less than half its flat.
    for face in ('incident', 'transmitted'):
        span = cut['specimen'][face + '_face_contact_span_m']
        warned = ('the %s face rests on' % face) in stdout
        half_width = radius * math.sin(math.radians(10))
        check(face + ' face warning', warned == (span < half_width),
              'span %.3g mm of a %.3g mm flat, warned: %s' % (span * 1e3, 2e3 * half_width, warned))
    if failures:
        sys.exit('FAILED: ' + ', '.join(failures))
    print('all checks passed')


if __name__ == '__main__':
    main()
