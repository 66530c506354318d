#!/usr/bin/python3
"""`kolsky report` on a run, a rate sweep and a sweep of another kind.

usage: report_test.py KOLSKY SHPB.prm BAR.prm SCRIPT WORKDIR

SHPB.prm (a small fracturing disc between fem1d bars) runs as a sweep of two
pulse amplitudes with particle snapshots; its first case is the run the run
report is made of. BAR.prm (a fem1d rod) runs as a sweep of two amplitudes.
Checked:
- the run's report writes every figure its run.h5, summary and snapshots
  support, each named from what the test reads in them itself, and this run
  supports all of them (it fractures, has its five stages and snapshots);
- the page's images and links all exist, every figure written is shown, and
  the summary table holds each summary key with its value;
- the rate sweep's report writes its figures, the DIF among them only with a
  fits.json (written here), whose parameters, errors and caveat the page
  prints; --x picks another abscissa and leaves the fit curves out;
- the bar sweep (not a rate sweep) draws the keys that change against the
  amplitude;
- a folder that holds neither a run nor a sweep, an unknown option and an
  --x the table lacks are refused with one line and exit 2; the script under
  an interpreter without numpy names the Debian package, exit 2.
"""
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys

import h5py

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print('FAILED: ' + message)
    return condition


def run(command, **kw):
    return subprocess.run(command, capture_output=True, text=True, **kw)


class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.links, self.cells = [], [], []
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == 'img':
            self.images.append(a.get('src'))
        if tag == 'a':
            self.links.append(a.get('href'))
        if tag == 'td':
            self._cell = ''

    def handle_endtag(self, tag):
        if tag == 'td' and self._cell is not None:
            self.cells.append(self._cell)
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def read_page(out, label):
    """The page's images and links, checked to exist; its table cells and text."""
    path = os.path.join(out, 'index.html')
    if not check(os.path.isfile(path), f'{label}: no index.html'):
        return Links(), ''
    text = open(path, encoding='utf-8').read()
    page = Links()
    page.feed(text)
    for ref in page.images + page.links:
        check(ref and not os.path.isabs(ref) and os.path.exists(os.path.join(out, ref)),
              f'{label}: the page links {ref!r}, which does not exist')
    pngs = sorted(f for f in os.listdir(out) if f.endswith('.png'))
    check(sorted(page.images) == pngs, f'{label}: the page shows {sorted(page.images)}, the folder holds {pngs}')
    for f in pngs:
        with open(os.path.join(out, f), 'rb') as png:
            head = png.read(8)
        check(head == b'\x89PNG\r\n\x1a\n' and os.path.getsize(os.path.join(out, f)) > 5000,
              f'{label}: {f} is not a drawn PNG')
    return page, text


def flatten(value, key=''):
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flatten(v, key + '.' + k if key else k))
    else:
        out[key] = value
    return out


def expected_run_figures(folder):
    """The figures a run supports, read off its files by this test."""
    summary = flatten(json.load(open(os.path.join(folder, 'summary.json'))))
    stages = [k for k in summary if re.fullmatch(r'stages\.[a-e]_[a-z]+_s', k)]
    snapshots = [f for f in os.listdir(folder) if f.startswith('particles_') and f.endswith('.vtu')]
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        expected = set()
        if 'series/three_wave' in f:
            expected |= {'stress_cracks.png', 'waves.png'}
        if 'dem/cracks/time' in f and len(f['dem/cracks/time']) > 0:
            expected.add('crack_maps.png')
        if snapshots and stages:
            expected.add('sigma_yy_maps.png')
        if 'series/dem' in f:
            expected.add('energies.png')
        if summary.get('cracks.total', 0) > 0:
            expected.add('crack_shares.png')
        if 'dem/damage/time' in f:
            expected.add('damage.png')
        if 'dem/stages' in f or 'dem/tension_crack_orientation_histogram' in f:
            expected.add('roses.png')
        if 'dem/fragments/fragment_of' in f:
            expected.add('fragments.png')
        if 'dem/fragments/sorted_size' in f:
            expected.add('fragment_sizes.png')
    return expected, summary, stages


def refused(command, label, needle=''):
    r = run(command)
    lines = r.stderr.strip().splitlines()
    check(r.returncode == 2, f'{label}: exit {r.returncode}, expected 2 ({r.stderr.strip()})')
    check(len(lines) == 1 and 'error' in r.stderr and needle in r.stderr,
          f'{label}: expected one error line naming {needle!r}, got {r.stderr!r}')


def write_sweep(path, folder, scene, entry, values, extra=''):
    sub, name = entry.split('/')
    with open(path, 'w') as f:
        f.write(f'set Parameter file = {scene}\nset Folder = {folder}\nset Jobs = 2\n{extra}'
                f'subsection Vary\n  subsection {sub}\n    set {name} = {values}\n  end\nend\n')


def main():
    kolsky, shpb_prm, bar_prm, script, work = sys.argv[1:6]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # The shpb scene with particle snapshots across its failure (the front's clock).
    scene = os.path.join(work, 'shpb_snapshots.prm')
    with open(scene, 'w') as f:
        f.write(open(shpb_prm).read() + '\nsubsection Fields\n  set Snapshot times = 25e-6, 40e-6, 60e-6\nend\n')
    sweep_prm = os.path.join(work, 'rate.prm')
    rate = os.path.join(work, 'rate')
    write_sweep(sweep_prm, rate, scene, 'Pulse/Amplitude', '70e6, 90e6')
    r = run([kolsky, 'sweep', sweep_prm])
    if not check(r.returncode == 0, f'the shpb sweep: exit {r.returncode}: {r.stderr[-2000:]}'):
        return
    table = json.load(open(os.path.join(rate, 'sweep.json')))
    case = os.path.join(rate, table['rows'][0]['case'])

    # --- the run
    r = run([kolsky, 'report', case])
    check(r.returncode == 0, f'report of a run: exit {r.returncode}: {r.stderr}')
    out = os.path.join(case, 'report')
    expected, summary, stages = expected_run_figures(case)
    written = {f for f in os.listdir(out) if f.endswith('.png')} if os.path.isdir(out) else set()
    check(written == expected, f'run: figures {sorted(written)}, the run supports {sorted(expected)}')
    check(len(expected) == 10 and len(stages) == 5,
          f'run: this fracturing run supports 10 figures and has 5 stages, found {sorted(expected)}, {stages}')
    page, text = read_page(out, 'run')
    cells = page.cells
    for key, value in summary.items():
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            shown = f'{float(value):.6g}'
            ok = key in cells and cells.index(key) + 1 < len(cells) and \
                float(cells[cells.index(key) + 1]) == float(shown)
            check(ok, f'run: the summary table does not show {key} = {shown}')
    check('dynamic_tensile_strength_Pa' in cells and
          cells[cells.index('dynamic_tensile_strength_Pa') + 2] == 'Pa', 'run: the strength is not shown in Pa')
    names = [os.path.basename(link) for link in page.links]
    check('summary.json' in names and 'run.h5' in names, 'run: the page does not link summary.json, run.h5')

    # --- the rate sweep, first without fits.json
    r = run([kolsky, 'report', rate, '--out', os.path.join(work, 'rate_no_fits')])
    check(r.returncode == 0, f'report of a sweep: exit {r.returncode}: {r.stderr}')
    rate_figures = {'strength.png', 'd50.png', 'weibull_a.png', 'weibull_b.png', 'crack_shares.png', 'energies.png'}
    written = {f for f in os.listdir(os.path.join(work, 'rate_no_fits')) if f.endswith('.png')}
    check(written == rate_figures, f'sweep without fits.json: {sorted(written)}, expected {sorted(rate_figures)}')
    _, text = read_page(os.path.join(work, 'rate_no_fits'), 'sweep without fits.json')
    check('dif.png' in text and 'fits.json' in text, 'sweep without fits.json: the page does not say why no DIF')

    # ... then with a fits.json of the lead's format, its points the table's
    x = [row['strain_rate_secant_per_s'] for row in table['rows']]
    fits = {'x_key': 'strain_rate_secant_per_s', 'fits': {
        'dif': {'law': 'DIF = 1 + (rate/rate0)^alpha', 'y_key': 'dif', 'parameters': {'rate0_per_s': 5.125,
                'alpha': 0.8125}, 'standard_errors': {'rate0_per_s': 0.375, 'alpha': 0.0625},
                'supported': False, 'caveat': 'two rates cannot determine two parameters',
                'x': x, 'y': [1.5, 1.75], 'curve': {'x': [0, max(x)], 'y': [1.0, 1.875]}},
        'd50': {'law': 'd50 = 1/(a + b rate^c)', 'y_key': 'fragments.d50_m3', 'parameters': {'a': 1.0},
                'standard_errors': {'a': 0.5}, 'supported': True, 'caveat': '',
                'x': x, 'y': [1e-9, 2e-9], 'curve': {'x': x, 'y': [1e-9, 2e-9]}}}}
    with open(os.path.join(rate, 'fits.json'), 'w') as f:
        json.dump(fits, f)
    r = run([kolsky, 'report', rate])
    check(r.returncode == 0, f'report of a sweep with fits.json: exit {r.returncode}: {r.stderr}')
    out = os.path.join(rate, 'report')
    written = {f for f in os.listdir(out) if f.endswith('.png')}
    check(written == rate_figures | {'dif.png'}, f'sweep with fits.json: {sorted(written)}')
    page, text = read_page(out, 'sweep with fits.json')
    for needle in ['rate0_per_s = 5.125 ± 0.375', 'alpha = 0.8125 ± 0.0625', 'two rates cannot determine',
                   'a = 1 ± 0.5']:
        check(needle in text, f'sweep with fits.json: the page does not print {needle!r}')
    check(all(os.path.basename(link) in ('sweep.csv', 'sweep.json', 'sweep.h5', 'fits.json')
              for link in page.links) and 'fits.json' in [os.path.basename(link) for link in page.links],
          f'sweep: links {page.links}')
    amplitudes = [row['Pulse/Amplitude'] for row in table['rows']]
    check(all(str(a) in page.cells or f'{a:.6g}' in page.cells for a in amplitudes),
          f'sweep: the table does not show the amplitudes {amplitudes}')

    # --x: another abscissa; the fits (against the strain rate) are left out
    r = run([kolsky, 'report', rate, '--x', 'Pulse/Amplitude', '--out', os.path.join(work, 'rate_by_amplitude')])
    check(r.returncode == 0 and 'fit curves' in r.stdout, f'--x Pulse/Amplitude: exit {r.returncode}: {r.stdout}')
    refused([kolsky, 'report', rate, '--x', 'no_such_key', '--out', os.path.join(work, 'bad_x')], '--x no_such_key',
            'no_such_key')

    # --- a sweep that is not a rate sweep
    bar_sweep = os.path.join(work, 'bar.prm')
    write_sweep(bar_sweep, os.path.join(work, 'bar'), bar_prm, 'Pulse/Amplitude', '50e6, 100e6')
    r = run([kolsky, 'sweep', bar_sweep])
    if check(r.returncode == 0, f'the bar sweep: exit {r.returncode}: {r.stderr[-2000:]}'):
        r = run([kolsky, 'report', os.path.join(work, 'bar')])
        out = os.path.join(work, 'bar', 'report')
        check(r.returncode == 0, f'report of the bar sweep: exit {r.returncode}: {r.stderr}')
        written = {f for f in os.listdir(out) if f.endswith('.png')} if os.path.isdir(out) else set()
        check(written == {'sweep_keys.png'}, f'bar sweep: {sorted(written)}')
        _, text = read_page(out, 'bar sweep')
        check('gauge.A.peak_strain' in text, 'bar sweep: the peak strain, which changes with the amplitude, is not '
                                             'drawn')

    # --- refusals
    empty = os.path.join(work, 'empty')
    os.makedirs(empty)
    refused([kolsky, 'report', empty], 'a folder with no results', 'neither a run')
    refused([kolsky, 'report', case, '--bogus'], 'an unknown option', '--bogus')
    refused([kolsky, 'report'], 'no folder', 'no results folder')
    check(not os.listdir(empty), 'the refused folder was written to')
    bare = shutil.which('python3')
    if bare and run([bare, '-c', 'import numpy']).returncode != 0:
        refused([bare, script, case, '--out', os.path.join(work, 'bare')], 'an interpreter without numpy',
                'python3-numpy')
    else:
        print('note: no python3 on PATH lacks numpy; the missing-module message is not exercised')


if __name__ == '__main__':
    main()
    if failures:
        print(f'{len(failures)} check(s) failed')
        sys.exit(1)
    print('report: every check passed')
