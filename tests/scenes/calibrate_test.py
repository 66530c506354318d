#!/usr/bin/python3
"""`kolsky calibrate` against direct runs at known scales.

usage: calibrate_test.py KOLSKY DISC.prm BLOCK.prm WORKDIR

DISC.prm is a small brazilian disc, BLOCK.prm a small uniaxial block. The
targets are measured by hand on both, with every tensile strength (means and
stds, minerals and grain boundaries) x 1.25 and every modulus (minerals and
grain boundaries, linear parts and bonds) x 0.8: the disc's Brazilian
strength and the block's E. A calibration of a tensile strength scale and a
modulus scale, both started from 1, must then
- reach both targets within their tolerance (2 %) in at most four iterations;
- recover the scales used, 1.25 and 0.8, to 5 %;
- write calibrated scene files that, run directly, give the strengths of its
  last iteration (the values written in are the values run);
- report the spread over seeds 1 and 2 from the runs themselves;
- resume: run again, it keeps every run and gives the same iterations;
- with the tensile scale bounded below 1.25, stop at the bound, name the
  Brazilian strength as not reached and why, and keep E reached.
Bad calibration files are refused with one line naming the file and line,
exit 2, before any run (a target key the scene does not give: after the
first iteration, which the test takes from the resumed folder).
The block's UCS is no target here: on this 20 x 10 mm block it is no power
law of a cohesion scale (Table 3 x 1: 62.6 MPa; tensile x 1.25 and cohesions
x 0.8: 107.6 MPa, and x 1.25 and x 1.51: 107.2 MPa), so a scale that gives
a UCS is not unique.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

failures = []
TENSILE = ['Minerals/Tensile strengths', 'Minerals/Tensile strength stds', 'Intergranular/Tensile strength',
           'Intergranular/Tensile strength std']
MODULI = ['Minerals/Moduli', 'Intergranular/Linear modulus', 'Intergranular/Bond modulus']


def check(condition, message):
    if not condition:
        failures.append(message)
        print('FAILED: ' + message)
    return condition


def entries(text):
    """Sub/Entry -> value of the set statements of a parameter file."""
    path, out = [], {}
    for line in text.splitlines():
        line = line.split('#')[0].strip()
        if line.startswith('subsection '):
            path.append(line[len('subsection '):].strip())
        elif line == 'end':
            path.pop()
        elif line.startswith('set '):
            name, value = line[4:].split('=', 1)
            out['/'.join(path + [name.strip()])] = value.strip()
    return out


def resolved(kolsky, scene, prm):
    """The values a run of the file takes: the scene's defaults
    (`kolsky --print-params SCENE`) with the file's own entries over them."""
    values = entries(subprocess.run([kolsky, '--print-params', scene], capture_output=True, text=True,
                                    check=True).stdout)
    with open(prm) as f:
        values.update(entries(f.read()))
    return values


def flat(value, key=''):
    """A summary's numbers under dotted keys, as `kolsky calibrate` names them."""
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flat(v, key + '.' + k if key else k))
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        out[key] = float(value)
    return out


def scaled(values, entries, k):
    sets = []
    for e in entries:
        numbers = [float(v) * k for v in values[e].split(',')]
        sets += ['--set', e + '=' + ', '.join('%.6g' % v for v in numbers)]
    return sets


def start_runs(kolsky, runs):
    procs = []
    for prm, sets, folder in runs:
        procs.append(subprocess.Popen([kolsky, prm, '--quiet', '--set', 'Threads=1', '--set', f'Output/Folder={folder}']
                                      + sets, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True))
    out = []
    for p, (prm, sets, folder) in zip(procs, runs):
        err = p.communicate()[1]
        check(p.returncode == 0, f'direct run of {prm} exits {p.returncode}: {err[-300:]}')
        with open(os.path.join(folder, 'summary.json')) as f:
            out.append(json.load(f))
    return out


def calibration_file(path, folder, disc, block, tensile_key='static_tensile_strength_Pa', modulus=None, brazilian=None,
                     extra_parameter='', extra_exponent='', tensile_bounds='0.5, 2', seeds=True):
    with open(path, 'w') as f:
        f.write(f'''# A small calibration: two scales against a strength and a modulus.
set Folder = {folder}
set Maximum iterations = 5
{"set Seed entry = Specimen/Seed" if seeds else ""}
{"set Seeds = 1, 3" if seeds else ""}
subsection Scenes
  subsection disc
    set Parameter file = {disc}
  end
  subsection block
    set Parameter file = {block}
  end
end
subsection Parameters
  subsection Tensile strength scale
    set Start = 1
    set Bounds = {tensile_bounds}
    set Multiplies = {", ".join(TENSILE)}
  end
  subsection Modulus scale
    set Start = 1
    set Bounds = 0.5, 2
    set Multiplies = {", ".join(MODULI)}
  end
{extra_parameter}end
subsection Targets
  subsection Brazilian strength
    set Scene = disc
    set Key = {tensile_key}
    set Value = {brazilian!r}
    set Tolerance = 0.02
    set Initial exponents = Tensile strength scale: 1{extra_exponent}
  end
  subsection E
    set Scene = block
    set Key = specimen.elastic_modulus_Pa
    set Value = {modulus!r}
    set Tolerance = 0.02
    set Initial exponents = Modulus scale: 1
  end
end
''')


def refused(kolsky, path, pattern, label, cwd, after_runs=False):
    """Exit 2 and one line. A key is checked after the first iteration, whose
    progress lines come before it: then the error is the one line of
    `kolsky: error:` and the last."""
    start = time.time()
    p = subprocess.run([kolsky, 'calibrate', path], capture_output=True, text=True, cwd=cwd)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    if after_runs:
        check(bool(lines) and lines[-1].startswith('kolsky: error: '), f'{label}: the error is not the last line')
        lines = [l for l in lines if l.startswith('kolsky: error: ')]
    check(p.returncode == 2, f'{label}: exit {p.returncode}, expected 2: {p.stderr}')
    check(len(lines) == 1, f'{label}: {len(lines)} lines on stderr, expected one: {p.stderr}')
    check(bool(lines) and re.search(pattern, lines[0]) is not None,
          f'{label}: {lines[0] if lines else ""!r} does not match {pattern!r}')
    print(f'{label}: refused in {time.time() - start:.1f} s: {lines[0] if lines else ""}')


def main():
    kolsky, disc, block, work = sys.argv[1:5]
    kolsky = os.path.abspath(kolsky)
    disc, block = os.path.abspath(disc), os.path.abspath(block)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    disc_values, block_values = resolved(kolsky, 'brazilian', disc), resolved(kolsky, 'uniaxial_compression', block)

    # The targets, by hand, at known scales.
    def known(values):
        return scaled(values, TENSILE, 1.25) + scaled(values, MODULI, 0.8)
    start = time.time()
    target_disc, target_block = start_runs(kolsky, [
        (disc, known(disc_values), os.path.join(work, 'target-disc')),
        (block, known(block_values), os.path.join(work, 'target-block'))])
    brazilian = target_disc['static_tensile_strength_Pa']
    modulus = flat(target_block)['specimen.elastic_modulus_Pa']
    print(f'targets: Brazilian {brazilian / 1e6:.3f} MPa and E {modulus / 1e9:.2f} GPa (tensile x 1.25, moduli x 0.8), '
          f'{time.time() - start:.1f} s')

    folder = os.path.join(work, 'calibration')
    cal = os.path.join(work, 'calibrate.prm')
    calibration_file(cal, folder, disc, block, brazilian=brazilian, modulus=modulus)
    start = time.time()
    p = subprocess.run([kolsky, 'calibrate', cal, '--jobs', '2'], capture_output=True, text=True, cwd=work)
    elapsed = time.time() - start
    print(p.stderr)
    print(f'calibration: {elapsed:.1f} s')
    check(p.returncode == 0, f'calibrate exits {p.returncode}')
    with open(os.path.join(folder, 'calibration.json')) as f:
        result = json.load(f)
    iterations = result['iterations']
    check(result['reached'], 'targets not reached')
    check(len(iterations) <= 4, f'{len(iterations)} iterations, expected at most 4')
    last = iterations[-1]
    for name, target in (('Brazilian strength', brazilian), ('E', modulus)):
        error = last['measured'][name] / target - 1
        check(abs(error) <= 0.02, f'{name}: {last["measured"][name]} against {target}: {error:+.4f} beyond 2 %')
        check(math.isclose(last['errors'][name], error, rel_tol=1e-9, abs_tol=1e-12), f'{name}: error recorded')
    tensile, moduli = last['parameters']['Tensile strength scale'], last['parameters']['Modulus scale']
    print(f'recovered: tensile x {tensile:.4f} (1.25), moduli x {moduli:.4f} (0.8) in {len(iterations)} iterations')
    check(abs(tensile / 1.25 - 1) <= 0.05, f'tensile scale {tensile} not within 5 % of 1.25')
    check(abs(moduli / 0.8 - 1) <= 0.05, f'modulus scale {moduli} not within 5 % of 0.8')
    check(iterations[0]['parameters'] == {'Tensile strength scale': 1, 'Modulus scale': 1}, 'the start is 1, 1')

    # The seeds: seed 1 is the files' own and is the last iteration's run;
    # seed 3 ran apart, and its values are those of its summaries. (Seed 2
    # of the small block trips the energy guard at its first step.)
    seeds = result['seeds']
    check(seeds['values'] == ['1', '3'], f'seeds {seeds["values"]}')
    for name, key, scene in (('Brazilian strength', 'static_tensile_strength_Pa', 'disc'),
                             ('E', 'specimen.elastic_modulus_Pa', 'block')):
        v = seeds['targets'][name]['values']
        check(v[0] == last['measured'][name], f'{name}: seed 1 is the last iteration')
        with open(os.path.join(folder, f'seed3_{scene}', 'summary.json')) as f:
            check(v[1] == flat(json.load(f))[key], f'{name}: seed 3 from its run')
        mean = (v[0] + v[1]) / 2
        std = abs(v[0] - v[1]) / math.sqrt(2)
        check(math.isclose(seeds['targets'][name]['mean'], mean, rel_tol=1e-12), f'{name}: mean')
        check(math.isclose(seeds['targets'][name]['std'], std, rel_tol=1e-9), f'{name}: std')
        print(f'{name}: seeds 1, 3: {v[0]:.5g}, {v[1]:.5g}')

    # The calibrated files run directly give the last iteration's strengths.
    calibrated_disc = os.path.join(folder, os.path.basename(disc))
    calibrated_block = os.path.join(folder, os.path.basename(block))
    with open(calibrated_disc) as f:
        text = f.read()
    check(text.startswith('# Calibrated by `kolsky calibrate'), 'the calibrated file states its calibration')
    check('Tensile strength scale = ' in text and 'Over Specimen/Seed = 1 3' in text, 'header: scales, seeds')
    again = start_runs(kolsky, [(calibrated_disc, [], os.path.join(work, 'direct-disc')),
                                (calibrated_block, [], os.path.join(work, 'direct-block'))])
    check(again[0]['static_tensile_strength_Pa'] == last['measured']['Brazilian strength'],
          f'calibrated disc file gives {again[0]["static_tensile_strength_Pa"]}, its last iteration '
          f'{last["measured"]["Brazilian strength"]}')
    check(flat(again[1])['specimen.elastic_modulus_Pa'] == last['measured']['E'],
          f'calibrated block file gives {flat(again[1])["specimen.elastic_modulus_Pa"]}, its last iteration '
          f'{last["measured"]["E"]}')

    # Resumed: every run kept, the same iterations.
    start = time.time()
    p = subprocess.run([kolsky, 'calibrate', cal], capture_output=True, text=True, cwd=work)
    print(f'resumed calibration: {time.time() - start:.1f} s')
    check(p.returncode == 0, f'resumed calibrate exits {p.returncode}: {p.stderr}')
    check('kept' in p.stderr, f'resumed calibration keeps its runs: {p.stderr}')
    with open(os.path.join(folder, 'calibration.json')) as f:
        resumed = json.load(f)
    check(resumed['iterations'] == iterations, 'resumed iterations differ')

    # A bound in the way: the tensile scale stops at 1.1, the Brazilian
    # strength is named as not reached and why, E is reached, and the
    # calibration stops (exit 3) once the bound blocks the only parameter of
    # the target instead of trading E for it.
    bounded = os.path.join(work, 'bounded.prm')
    calibration_file(bounded, folder, disc, block, brazilian=brazilian, modulus=modulus, tensile_bounds='0.5, 1.1',
                     seeds=False)
    p = subprocess.run([kolsky, 'calibrate', bounded], capture_output=True, text=True, cwd=work)
    check(p.returncode == 3, f'bounded calibration exits {p.returncode}: {p.stderr[-500:]}')
    with open(os.path.join(folder, 'calibration.json')) as f:
        b = json.load(f)
    check(not b['reached'], 'bounded: reached')
    check(len(b['iterations']) == 2, f'bounded: {len(b["iterations"])} iterations, expected 2')
    check(b['iterations'][-1]['parameters']['Tensile strength scale'] == 1.1, 'bounded: tensile scale at 1.1')
    check(b['iterations'][-1]['within_tolerance']['E'], 'bounded: E reached')
    check([u['target'] for u in b['unreached']] == ['Brazilian strength'] and
          'held at its bound 1.1' in b['unreached'][0]['why'], f'bounded: unreached {b["unreached"]}')
    check('not reached: Brazilian strength: Parameters/Tensile strength scale is held at its bound 1.1' in p.stderr,
          'bounded: the console names the target and the bound')

    # Bad input.
    bad = os.path.join(work, 'bad.prm')
    calibration_file(bad, folder, disc, block, brazilian=brazilian, modulus=modulus, tensile_key='tensile_strength_Pa')
    refused(kolsky, bad, r'bad\.prm:\d+: Targets/Brazilian strength/Key = .tensile_strength_Pa.: scene disc gives no '
                         r'such summary key.*keys like it: .*static_tensile_strength_Pa', 'unknown key', work,
            after_runs=True)
    calibration_file(bad, os.path.join(work, 'bad'), disc, block, brazilian=brazilian, modulus=modulus,
                     tensile_bounds='1.1, 2')
    refused(kolsky, bad, r'bad\.prm:\d+: Parameters/Tensile strength scale/Bounds = .1\.1, 2.: the bounds exclude the '
                         r'start 1', 'bounds exclude the start', work)
    extra = ('  subsection Names scale\n    set Bounds = 0.5, 2\n    set Multiplies = Minerals/Names\n  end\n')
    calibration_file(bad, os.path.join(work, 'bad'), disc, block, brazilian=brazilian, modulus=modulus, extra_parameter=extra,
                     extra_exponent=', Names scale: 1')
    refused(kolsky, bad, r'bad\.prm:\d+: Parameters/Names scale/Multiplies: Minerals/Names: scene disc gives it .*not '
                         r'a number', 'non-numeric entry', work)
    extra = ('  subsection Typo scale\n    set Bounds = 0.5, 2\n    set Multiplies = Minerals/Tensil strengths\n  end\n')
    calibration_file(bad, os.path.join(work, 'bad'), disc, block, brazilian=brazilian, modulus=modulus, extra_parameter=extra,
                     extra_exponent=', Typo scale: 1')
    refused(kolsky, bad, r'bad\.prm:\d+: Parameters/Typo scale/Multiplies: Minerals/Tensil strengths: not an entry of '
                         r'scene disc', 'unknown entry', work)
    check(not os.path.exists(os.path.join(work, 'bad')), 'a refused calibration made its folder')

    if failures:
        print(f'{len(failures)} checks failed')
        sys.exit(1)
    print('all checks passed')


if __name__ == '__main__':
    main()
