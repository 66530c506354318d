#!/usr/bin/python3
"""kolsky report: the figures and the HTML page of a run's or a sweep's results.

usage: kolsky report RESULTS [--out DIR] [--x KEY]   (doc/report.md)

`kolsky report` starts this script. Every number it draws or prints is read
from the C++ results (summary.json, run.h5, the VTU snapshots, sweep.json and
the sweep's fits.json), or is one of the paper's values, labelled as such;
the script selects, changes units and plots, and computes nothing physical.
A figure the results cannot support is left out, and the page says why.
"""
import html
import json
import math
import os
import re
import sys
import xml.etree.ElementTree as ElementTree

# The run may still be writing its run.h5 (doc: reading a live file).
os.environ.setdefault('HDF5_USE_FILE_LOCKING', 'FALSE')

DEBIAN_PACKAGE = {'numpy': 'python3-numpy', 'h5py': 'python3-h5py', 'matplotlib': 'python3-matplotlib'}


def fail(message, code=2):
    print('kolsky: error: report: ' + message, file=sys.stderr)
    sys.exit(code)


for _module in DEBIAN_PACKAGE:
    try:
        __import__(_module)
    except ImportError:
        fail(f'{sys.executable} lacks the Python module {_module} (install the Debian package '
             f'{DEBIAN_PACKAGE[_module]})')

import h5py  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

STAGES = [('A', 'a_initiation_s', 'initiation'), ('B', 'b_propagation_s', 'propagation'),
          ('C', 'c_coalescence_s', 'coalescence'), ('D', 'd_branching_s', 'branching'),
          ('E', 'e_crushing_s', 'crushing')]
CRACK_TYPES = [('ig_tension', 'IG tension', '#1f77b4', 'o'), ('ig_shear', 'IG shear', '#17becf', 's'),
               ('tg_tension', 'TG tension', '#d62728', 'o'), ('tg_shear', 'TG shear', '#ff7f0e', 's')]
US = 1e6  # s -> us on the time axes

# The paper's figures (granite, its 2D grain-based model), drawn beside a
# sweep's points. "static" is its Brazilian test, drawn at rate 0.
PAPER = {
    'dif': {'law': (5.0, 0.78)},  # DIF = 1 + (rate / 5.0)^0.78 (eq. 16)
    'strength_MPa': [(0.0, 13.3), (9.0, 29.5)],  # its static Brazilian strength; Test 1
    'd50_mm3': [(0.0, 104.4), (41.0, 11.2)],
    'weibull_a_us': [(5.7, 86.0), (41.0, 41.0)],
    'weibull_b': [(5.7, 8.5), (41.0, 5.3)],
    'kinetic_J': [(5.7, 149.0), (41.0, 445.0)],
    'friction_J': [(5.7, 48.0), (41.0, 205.0)],
    'share_ig_tension_pct': [(0.0, 72.0), (12.5, 51.0)],
    'share_tg_tension_pct': [(0.0, 25.0), (12.5, 46.0), (41.0, 52.0)],
}
DEFAULT_RATE_KEY = 'strain_rate_secant_per_s'  # eqs. 4-5: sigma_t / t_p over E_s, the paper's own


# --------------------------------------------------------------------------
# Reading

def flatten(value, key=''):
    """summary.json's nested objects as dotted keys, in the file's order."""
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flatten(v, key + '.' + k if key else k))
    else:
        out[key] = value
    return out


UNIT_SUFFIXES = [('_Pa_per_s', 'Pa/s'), ('_m_per_s', 'm/s'), ('_per_s', '1/s'), ('_N_s', 'N s'),
                 ('_Pa', 'Pa'), ('_GPa', 'GPa'), ('_J', 'J'), ('_m3', 'm^3'), ('_m2', 'm^2'), ('_kg', 'kg'),
                 ('_deg', 'deg'), ('_s', 's'), ('_m', 'm'), ('_N', 'N'), ('_W', 'W'), ('_K', 'K')]


def unit_of(key):
    """The unit a summary key states by its suffix (doc/model.md); '' for counts and ratios."""
    last = key.rsplit('.', 1)[-1]
    for suffix, unit in UNIT_SUFFIXES:
        if last.endswith(suffix):
            return unit
    return ''


def number(value):
    if isinstance(value, bool) or value is None:
        return None
    if isinstance(value, (int, float)) and math.isfinite(value):
        return float(value)
    return None


def read_json(path):
    try:
        with open(path, encoding='utf-8') as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f'{path}: cannot be read as JSON ({e})')


class Run:
    """A run's results folder: summary.json and run.h5, opened once."""

    def __init__(self, folder):
        self.folder = folder
        self.summary = flatten(read_json(os.path.join(folder, 'summary.json')))
        try:
            self.h5 = h5py.File(os.path.join(folder, 'run.h5'), 'r')
        except OSError as e:
            fail(f'{os.path.join(folder, "run.h5")}: cannot be read ({e})')
        self.scene = self.summary.get('run.scene') or self.h5.attrs.get('scene', '')
        if isinstance(self.scene, bytes):
            self.scene = self.scene.decode()

    def has(self, path):
        return path in self.h5

    def vector(self, path):
        return np.asarray(self.h5[path][()], dtype=float)

    def series(self, name):
        """The columns of /series/<name> as a dict, or None."""
        path = '/series/' + name
        if path not in self.h5:
            return None
        group = self.h5[path]
        columns = {k: np.asarray(group[k][()], dtype=float) for k in group.keys()}
        return columns if columns and len(next(iter(columns.values()))) > 0 else None

    def value(self, key):
        return number(self.summary.get(key))

    def stages(self):
        """[(letter, name, time from the front's arrival)] of the summary's stage points."""
        out = []
        for letter, key, name in STAGES:
            t = self.value('stages.' + key)
            if t is not None:
                out.append((letter, name, t))
        return out


def read_vtu(path):
    """TIME, the points and the point fields of a VTU file kolsky wrote (ascii DataArrays)."""
    root = ElementTree.parse(path).getroot()
    time = None
    for array in root.iter('DataArray'):
        if array.get('Name') == 'TIME':
            time = float(array.text.split()[0])
    piece = root.find('.//Piece')
    if piece is None:
        raise ValueError('no Piece')
    fields = {}

    def values(array):
        if array.get('format', 'ascii') != 'ascii':
            raise ValueError('a DataArray that is not ascii')
        data = np.array(array.text.split(), dtype=float)
        components = int(array.get('NumberOfComponents', '1'))
        return data.reshape(-1, components) if components > 1 else data

    points = values(piece.find('Points/DataArray'))
    for array in piece.findall('PointData/DataArray'):
        fields[array.get('Name')] = values(array)
    return time, points, fields


def particle_snapshots(folder):
    """[(file name, time)] of the particle snapshots, from a .pvd index when there is one."""
    names = []
    for pvd in sorted(f for f in os.listdir(folder) if f.endswith('.pvd')):
        try:
            root = ElementTree.parse(os.path.join(folder, pvd)).getroot()
        except ElementTree.ParseError:
            continue
        for data_set in root.iter('DataSet'):
            name = data_set.get('file', '')
            if os.path.basename(name).startswith('particles') and os.path.isfile(os.path.join(folder, name)):
                names.append(name)
    if not names:
        names = [f for f in os.listdir(folder) if re.fullmatch(r'particles_\d+\.vtu', f)]
        names.sort(key=lambda f: int(re.findall(r'\d+', f)[0]))
    return list(dict.fromkeys(names))


# --------------------------------------------------------------------------
# The page

class Page:
    def __init__(self, out, title):
        self.out = out
        self.title = title
        self.sections = []  # (heading, html)
        self.figures = []   # file names written
        self.notes = []     # figures left out, and why

    def figure(self, fig, name, caption):
        path = os.path.join(self.out, name)
        fig.savefig(path, dpi=110, bbox_inches='tight')
        plt.close(fig)
        self.figures.append(name)
        self.sections.append(('', f'<figure><img src="{html.escape(name)}" alt="{html.escape(name)}">'
                                  f'<figcaption><b>{html.escape(name)}</b>: {caption}</figcaption></figure>'))

    def skip(self, what, why):
        self.notes.append((what, why))

    def add(self, heading, body):
        self.sections.append((heading, body))

    def link(self, path, text=None):
        """A relative link to a file that exists, else the text alone."""
        if not os.path.exists(path):
            return html.escape(text or os.path.basename(path))
        rel = os.path.relpath(path, self.out)
        return f'<a href="{html.escape(rel)}">{html.escape(text or os.path.basename(path))}</a>'

    def write(self):
        parts = ['<!DOCTYPE html>', '<html><head><meta charset="utf-8">',
                 f'<title>{html.escape(self.title)}</title>',
                 '<style>body{font-family:sans-serif;max-width:1200px;margin:auto}'
                 'img{max-width:100%}table{border-collapse:collapse;font-size:90%}'
                 'td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}'
                 'figure{margin:1em 0}</style></head><body>',
                 f'<h1>{html.escape(self.title)}</h1>']
        for heading, body in self.sections:
            if heading:
                parts.append(f'<h2>{html.escape(heading)}</h2>')
            parts.append(body)
        if self.notes:
            parts.append('<h2>Figures left out</h2><ul>')
            parts += [f'<li><b>{html.escape(w)}</b>: {html.escape(y)}</li>' for w, y in self.notes]
            parts.append('</ul>')
        parts.append('</body></html>')
        with open(os.path.join(self.out, 'index.html'), 'w', encoding='utf-8') as f:
            f.write('\n'.join(parts) + '\n')


def fmt(value):
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return f'{value:.6g}'
    if isinstance(value, list):
        return '[' + ', '.join(fmt(v) for v in value) + ']'
    if value is None:
        return 'null'
    return str(value)


def table(header, rows):
    out = ['<table><tr>' + ''.join(f'<th>{html.escape(h)}</th>' for h in header) + '</tr>']
    for row in rows:
        out.append('<tr>' + ''.join(f'<td>{html.escape(fmt(c))}</td>' for c in row) + '</tr>')
    out.append('</table>')
    return '\n'.join(out)


def mark_stages(ax, stages, labels=True):
    for letter, _, t in stages:
        ax.axvline(t * US, color='0.4', lw=0.8, ls='--')
        if labels:
            ax.text(t * US, 1.0, letter, transform=ax.get_xaxis_transform(), ha='center', va='bottom')


# --------------------------------------------------------------------------
# A run's figures

def crack_clock(run):
    """Crack times on the front's-arrival clock: /dem/cracks/time counts from the DEM's start,
    /dem/clock_start_s, in the scene's time, whose front reaches the specimen at
    time.incident_front_at_specimen_s (shpb); the platen scenes' clocks are their own."""
    t = run.vector('/dem/cracks/time')
    if run.has('/dem/clock_start_s') and run.value('time.incident_front_at_specimen_s') is not None:
        t = t + float(run.h5['/dem/clock_start_s'][()]) - run.value('time.incident_front_at_specimen_s')
    return t


def stress_and_cracks(run, page):
    three = run.series('three_wave')
    dem = run.series('dem')
    # the platen scenes' series is named after the scene; dem_lattice's is dem_loading
    platen_name = next((n for n in (run.scene, 'dem_loading') if n != 'shpb' and run.series(n) is not None), None)
    platen = run.series(platen_name) if platen_name else None
    stages = run.stages()
    if three is None and dem is None and platen is None:
        page.skip('stress_cracks.png', 'the run holds no three-wave, DEM or platen series')
        return
    rate = run.has('/dem/crack_rate/time')
    fig, axes = plt.subplots(2 if rate else 1, 1, figsize=(8, 6.5 if rate else 4), sharex=True, squeeze=False)
    ax = axes[0, 0]
    sources = []
    if platen is not None:
        key = next((k for k in ('compressive_stress', 'tensile_stress', 'stress') if k in platen), None)
        if key:
            ax.plot(platen['time'] * US, platen[key] / 1e6, 'k', label=key.replace('_', ' '))
            sources.append(f'/series/{platen_name}/{key}')
        ax.set_xlabel('time (us)')
        counts = [('tension', platen.get('cracks_tension')), ('shear', platen.get('cracks_shear'))]
        time_counts = platen['time']
    else:
        if three is not None:
            ax.plot(three['time'] * US, three['tensile_stress'] / 1e6, 'k', label='three-wave (eq. 3)')
            sources.append('/series/three_wave/tensile_stress')
        if dem is not None and 'face_stress' in dem:
            ax.plot(dem['time_from_arrival'] * US, dem['face_stress'] / 1e6, 'C2', label="faces' forces")
            sources.append('/series/dem/face_stress')
        counts = [(label, dem.get('cracks_' + key)) for key, label, _, _ in CRACK_TYPES] if dem else []
        time_counts = dem['time_from_arrival'] if dem else None
    ax.set_ylabel('stress (MPa)' if platen is not None else 'tensile stress (MPa)')
    counts = [(label, c) for label, c in counts if c is not None]
    if counts:
        twin = ax.twinx()
        twin.stackplot(time_counts * US, *[c for _, c in counts], labels=[label for label, _ in counts],
                       colors=[c for _, _, c, _ in CRACK_TYPES][:len(counts)] if len(counts) == 4 else None,
                       alpha=0.25)
        twin.set_ylabel('cracks (stacked by type)')
        twin.legend(loc='center right', fontsize=8)
        sources.append('the crack counts of the same series')
    ax.legend(loc='upper left', fontsize=8)
    mark_stages(ax, stages)
    if rate:
        ax2 = axes[1, 0]
        ax2.plot(run.vector('/dem/crack_rate/time') * US, run.vector('/dem/crack_rate/rate') / 1e6, 'C3')
        ax2.set_ylabel('crack rate (cracks/us)')
        ax2.set_xlabel('time from the incident front at the specimen (us)')
        mark_stages(ax2, stages, labels=False)
        sources.append('/dem/crack_rate')
    elif platen is None:
        ax.set_xlabel('time from the incident front at the specimen (us)')
    caption = ('Stress and crack count against time' +
               (', the failure stages A-E (summary stages.*) marked' if stages else '') +
               '. From ' + ', '.join(sources) + '.')
    page.figure(fig, 'stress_cracks.png', html.escape(caption))
    if not stages and run.scene == 'shpb':
        page.skip('failure stages', str(run.summary.get('stages.missing', 'the summary holds no stage point')))


def circles(ax, run, colour_values, cmap, norm=None):
    """The particles at the end (/dem/fragments/particle_*) as discs of their radius, drawn on ax."""
    x, y = run.vector('/dem/fragments/particle_x'), run.vector('/dem/fragments/particle_y')
    r = run.vector('/dem/fragments/particle_radius')
    c = EllipseCollection(2 * r * 1e3, 2 * r * 1e3, np.zeros_like(r), units='xy', offsets=np.c_[x, y] * 1e3,
                          offset_transform=ax.transData, cmap=cmap, norm=norm)
    c.set_array(np.asarray(colour_values, dtype=float))
    ax.add_collection(c)
    return c


def crack_maps(run, page):
    if not run.has('/dem/cracks/time') or len(run.h5['/dem/cracks/time']) == 0:
        page.skip('crack_maps.png', 'the run holds no cracks (/dem/cracks)')
        return
    t = crack_clock(run)
    x, y = run.vector('/dem/cracks/x') * 1e3, run.vector('/dem/cracks/y') * 1e3
    tg = run.vector('/dem/cracks/transgranular').astype(int)
    shear = run.vector('/dem/cracks/shear').astype(int)
    stages = run.stages()
    panels = [(f'{letter} ({name}), {tt * US:.1f} us', tt) for letter, name, tt in stages] or \
             [('end of the run', float('inf'))]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.3 * len(panels), 3.6), squeeze=False)
    for ax, (title, until) in zip(axes[0], panels):
        if run.has('/dem/fragments/particle_x'):
            circles(ax, run, np.zeros(len(run.h5['/dem/fragments/particle_x'])), 'Greys',
                    matplotlib.colors.Normalize(-1, 6))
        for k, (_, label, colour, marker) in enumerate(CRACK_TYPES):
            sel = (t <= until) & (tg * 2 + shear == k)
            ax.plot(x[sel], y[sel], marker, color=colour, ms=2.2, ls='', label=f'{label} ({sel.sum()})')
        ax.set_title(title, fontsize=9)
        ax.set_aspect('equal')
        ax.autoscale_view()
        ax.set_xlabel('x (mm)')
        ax.legend(fontsize=6, loc='lower left', markerscale=2)
    axes[0, 0].set_ylabel('y (mm)')
    page.figure(fig, 'crack_maps.png', html.escape(
        'The cracks so far at each failure stage, by class and mode (/dem/cracks: x, y, time, transgranular, '
        'shear; crack times put on the front\'s clock with /dem/clock_start_s and '
        'time.incident_front_at_specimen_s), over the particles at the end (/dem/fragments/particle_*).'
        if stages else 'Every crack of the run by class and mode (/dem/cracks), over the particles at the end.'))


def stress_maps(run, page):
    names = particle_snapshots(run.folder)
    stages = run.stages()
    if not names:
        page.skip('sigma_yy_maps.png', 'the run wrote no particle snapshots (shpb: Fields/Snapshot times)')
        return
    if not stages:
        page.skip('sigma_yy_maps.png', 'the run holds no failure stage to pick snapshots at')
        return
    arrival = run.value('time.incident_front_at_specimen_s') or 0.0
    snapshots = []
    for name in names:
        try:
            time, points, fields = read_vtu(os.path.join(run.folder, name))
        except (ElementTree.ParseError, ValueError, OSError) as e:
            page.skip('sigma_yy_maps.png: ' + name, f'cannot be read ({e})')
            continue
        if 'stress' not in fields or time is None:
            page.skip('sigma_yy_maps.png: ' + name, 'holds no stress field or no TIME')
            continue
        snapshots.append((time - arrival, name, points, fields))
    if not snapshots:
        return
    picks = []
    for letter, stage_name, ts in stages:
        nearest = min(snapshots, key=lambda s: abs(s[0] - ts))
        picks.append((letter, stage_name, ts, nearest))
    syy = np.concatenate([p[3][3]['stress'][:, 4] for p in picks]) / 1e6
    limit = max(np.percentile(np.abs(syy), 99), 1e-9)
    fig, axes = plt.subplots(1, len(picks), figsize=(3.3 * len(picks) + 1, 3.6), squeeze=False)
    for ax, (letter, stage_name, ts, (tsnap, name, points, fields)) in zip(axes[0], picks):
        r = fields.get('radius', np.full(len(points), 1e-4))
        c = EllipseCollection(2 * r * 1e3, 2 * r * 1e3, np.zeros_like(r), units='xy',
                              offsets=points[:, :2] * 1e3, offset_transform=ax.transData, cmap='RdBu_r',
                              norm=matplotlib.colors.Normalize(-limit, limit))
        c.set_array(fields['stress'][:, 4] / 1e6)
        ax.add_collection(c)
        ax.set_aspect('equal')
        ax.autoscale_view()
        ax.set_title(f'{name}: t = {tsnap * US:.1f} us\n(stage {letter} at {ts * US:.1f} us)', fontsize=8)
        ax.set_xlabel('x (mm)')
    axes[0, 0].set_ylabel('y (mm)')
    fig.colorbar(c, ax=list(axes[0]), label='sigma_yy (MPa)', shrink=0.8)
    page.figure(fig, 'sigma_yy_maps.png', html.escape(
        'sigma_yy of the particles (the stress field of the snapshot nearest each failure stage, titled with its '
        'own time from the front\'s arrival: the snapshot\'s TIME less time.incident_front_at_specimen_s).'))


ENERGY_COLUMNS = [('kinetic_translational', 'kinetic (translational)'), ('kinetic_rotational', 'kinetic (rotational)'),
                  ('kinetic', 'kinetic'), ('strain_linear', 'strain (linear contacts)'),
                  ('strain_bond', 'strain (bonds)'), ('strain', 'strain'), ('slip_work', 'slip (friction) work'),
                  ('damping_work', 'damping work'), ('broken_bond_energy', 'breakage (broken bonds)'),
                  ('work_incident_face', 'work through the incident face'),
                  ('work_transmitted_face', 'work through the transmitted face'),
                  ('input_work', 'work of the platens'), ('external_work', 'work of the load'),
                  ('dashpot_absorbed', 'absorbed by the dashpot'), ('energy_residual', 'residual (closure error)'),
                  ('residual', 'residual (closure error)')]


def energies(run, page):
    name = next((n for n in ('dem', run.scene, 'dem_energy', 'energy')
                 if run.series(n) is not None and any(k in run.series(n) for k, _ in ENERGY_COLUMNS)), None)
    s = run.series(name) if name else None
    if s is None:
        page.skip('energies.png', 'the run holds no energy series')
        return
    t = s['time_from_arrival'] if 'time_from_arrival' in s else s['time']
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for key, label in ENERGY_COLUMNS:
        if key in s:
            ax.plot(t * US, s[key], label=label, ls=':' if 'residual' in key else '-')
    mark_stages(ax, run.stages())
    ax.set_xlabel('time from the incident front at the specimen (us)' if 'time_from_arrival' in s else 'time (us)')
    ax.set_ylabel('energy (J, of the 2D model of its thickness)')
    ax.legend(fontsize=7, ncol=2)
    page.figure(fig, 'energies.png', html.escape(f'The energy partition against time (/series/{name}).'))


def crack_shares(run, page):
    shares = [(label, run.value(f'cracks.{key}_share')) for key, label, _, _ in CRACK_TYPES]
    if any(v is None for _, v in shares) or not run.value('cracks.total'):
        page.skip('crack_shares.png', 'the summary holds no crack shares (cracks.*_share) or no cracks')
        return
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.bar([label for label, _ in shares], [100 * v for _, v in shares], color=[c for _, _, c, _ in CRACK_TYPES])
    for i, (_, v) in enumerate(shares):
        ax.text(i, 100 * v, f'{100 * v:.1f} %', ha='center', va='bottom')
    ax.set_ylabel('share of the cracks (%)')
    ax.set_title(f'{int(run.value("cracks.total"))} cracks')
    page.figure(fig, 'crack_shares.png', 'Crack shares by class and mode (summary cracks.*_share, cracks.total).')


def damage(run, page):
    if not run.has('/dem/damage/time'):
        page.skip('damage.png', 'the run holds no damage curve (/dem/damage)')
        return
    t, omega = run.vector('/dem/damage/time'), run.vector('/dem/damage/omega')
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t * US, omega, 'k', label='omega(t) (/dem/damage)')
    a, b = run.value('damage.weibull_a_s'), run.value('damage.weibull_b')
    caption = 'Damage omega(t) (eq. 13, /dem/damage)'
    if a is not None and b is not None and a > 0 and b > 0:
        ts = np.linspace(0, t[-1], 400)
        # eq. 14 with the summary's two parameters
        ax.plot(ts * US, 1 - np.exp(-(ts / a) ** b / b), 'C3--',
                label=f'Weibull fit a = {a * US:.1f} us, b = {b:.2f}')
        caption += ' and its Weibull fit 1 - exp(-(t/a)^b / b) (eq. 14, summary damage.weibull_a_s, weibull_b)'
    else:
        page.skip('the Weibull fit in damage.png', str(run.summary.get('damage.weibull_fit', 'no fit in the summary')))
    mark_stages(ax, run.stages())
    ax.set_xlabel('time from the incident front at the specimen (us)')
    ax.set_ylabel('omega')
    ax.legend(fontsize=8)
    page.figure(fig, 'damage.png', html.escape(caption + '.'))


def rose(ax, counts, colour):
    counts = np.asarray(counts, dtype=float)
    width = math.pi / len(counts)
    centres = (np.arange(len(counts)) + 0.5) * width
    # a crack line has no sense: each bin drawn at theta and theta + 180 deg
    ax.bar(np.r_[centres, centres + math.pi], np.r_[counts, counts], width=width, color=colour,
           edgecolor='k', lw=0.3)
    ax.set_xticks(np.radians([0, 45, 90, 135, 180, 225, 270, 315]))
    ax.set_xticklabels(['0', '', '90', '', '', '', '', ''], fontsize=6)
    ax.set_yticklabels([])  # the count is in the title; the rings are the scale
    if counts.sum() == 0:
        ax.set_ylim(0, 1)


def roses(run, page):
    letters = [s for s in 'ABCDE' if run.has(f'/dem/stages/{s}/orientation_ig_tension')]
    if letters:
        fig, axes = plt.subplots(len(letters), 4, figsize=(9, 2.3 * len(letters)),
                                 subplot_kw={'projection': 'polar'}, squeeze=False)
        for row, letter in enumerate(letters):
            ts = float(run.h5[f'/dem/stages/{letter}/time'][()])
            for col, (key, label, colour, _) in enumerate(CRACK_TYPES):
                counts = run.vector(f'/dem/stages/{letter}/orientation_{key}')
                rose(axes[row, col], counts, colour)
                axes[row, col].set_title(f'{letter} {ts * US:.1f} us: {label} ({int(counts.sum())})', fontsize=7)
        page.figure(fig, 'roses.png', html.escape(
            'Crack orientations (the crack line from the loading axis, x, per 10 degrees) of the cracks so far '
            'at each stage, by type (/dem/stages/<A-E>/orientation_*).'))
    elif run.has('/dem/tension_crack_orientation_histogram'):
        fig, ax = plt.subplots(figsize=(3.5, 3.5), subplot_kw={'projection': 'polar'})
        rose(ax, run.vector('/dem/tension_crack_orientation_histogram'), '#1f77b4')
        ax.set_title('tensile cracks at the end', fontsize=8)
        page.figure(fig, 'roses.png', 'Tensile crack orientations at the end of the run, per 10 degrees from '
                                      'the loading axis (/dem/tension_crack_orientation_histogram).')
        page.skip('roses by type and stage', 'the run holds no /dem/stages (no failure stages)')
    else:
        page.skip('roses.png', 'the run holds no crack orientation histograms')


def fragments(run, page):
    if run.has('/dem/fragments/fragment_of'):
        ids = run.vector('/dem/fragments/fragment_of')
        fig, ax = plt.subplots(figsize=(5.5, 5))
        circles(ax, run, np.mod(ids, 20), 'tab20', matplotlib.colors.Normalize(0, 20))
        ax.set_aspect('equal')
        ax.autoscale_view()
        ax.set_xlabel('x (mm)')
        ax.set_ylabel('y (mm)')
        ax.set_title(f'{run.summary.get("fragments.count", "?")} fragments')
        page.figure(fig, 'fragments.png', 'The particles at the end coloured by fragment id (ids count from the '
                                          'largest; 20 colours, repeating), /dem/fragments/particle_x, particle_y, '
                                          'particle_radius, fragment_of.')
    elif run.has('/dem/fragments/sorted_size'):
        page.skip('fragments.png', 'run.h5 holds no particle fragment ids (/dem/fragments/fragment_of): a run of '
                                   'an older kolsky')
    if not run.has('/dem/fragments/sorted_size'):
        page.skip('fragment_sizes.png', 'the run holds no fragments (/dem/fragments)')
        return
    history = run.has('/dem/fragments/history/time')
    fig, axes = plt.subplots(1, 2 if history else 1, figsize=(10 if history else 5.5, 4), squeeze=False)
    ax = axes[0, 0]
    size = run.vector('/dem/fragments/sorted_size') * 1e9
    ax.step(size, 100 * run.vector('/dem/fragments/passing_fraction'), where='post', color='k')
    d50 = run.value('fragments.d50_m3')
    if d50:
        ax.axvline(d50 * 1e9, color='C3', ls='--', label=f'd50 = {d50 * 1e9:.3g} mm^3')
        ax.legend(fontsize=8)
    ax.set_xscale('log')
    ax.set_xlabel('fragment volume (mm^3)')
    ax.set_ylabel('passing (% of the volume)')
    caption = ('The fragment size distribution at the end (/dem/fragments/sorted_size, passing_fraction; '
               'summary fragments.d50_m3)')
    if history:
        ax2 = axes[0, 1]
        th = run.vector('/dem/fragments/history/time') * US
        ax2.plot(th, run.vector('/dem/fragments/history/count'), 'k', label='count')
        ax2.set_xlabel('time from the incident front at the specimen (us)')
        ax2.set_ylabel('fragments')
        twin = ax2.twinx()
        twin.plot(th, run.vector('/dem/fragments/history/d50') * 1e9, 'C3', label='d50')
        twin.set_ylabel('d50 (mm^3)', color='C3')
        twin.set_yscale('log')
        mark_stages(ax2, run.stages())
        caption += ' and the count and d50 over time (/dem/fragments/history)'
    page.figure(fig, 'fragment_sizes.png', html.escape(caption + '.'))


def waves(run, page):
    three = run.series('three_wave')
    if three is None:
        return
    fig, ax = plt.subplots(figsize=(8, 3.8))
    for key, label in [('incident_strain', 'incident'), ('reflected_strain', 'reflected'),
                       ('transmitted_strain', 'transmitted')]:
        ax.plot(three['time'] * US, three[key] * 1e6, label=label)
    ax.set_xlabel('time from the incident front at the specimen (us)')
    ax.set_ylabel('bar strain (microstrain)')
    ax.legend(fontsize=8)
    page.figure(fig, 'waves.png', 'The three waves at the specimen faces (/series/three_wave).')


def face_forces(run, page):
    three = run.series('three_wave')
    if three is None:
        return
    fig, ax = plt.subplots(figsize=(8, 3.8))
    ax.plot(three['time'] * US, three['force_incident_face'] / 1e3, label='P1 (incident face)')
    ax.plot(three['time'] * US, three['force_transmitted_face'] / 1e3, label='P2 (transmitted face)')
    window = run.summary.get('equilibrium_window_s')
    window = [number(w) for w in window] if isinstance(window, list) and len(window) == 2 else [None]
    if None not in window:
        ax.axvspan(window[0] * US, window[1] * US, color='0.9', label='equilibrium window')
    ax.set_xlabel('time from the incident front at the specimen (us)')
    ax.set_ylabel('force (kN), compression positive')
    ax.legend(fontsize=8)
    page.figure(fig, 'forces.png', 'The faces\' forces P1 and P2 and the equilibrium window around the stress peak '
                                   '(/series/three_wave, summary equilibrium_window_s).')


def specimen_curve(run, page):
    """A cylinder's stress-strain curves by the 1-, 2- and 3-wave relations,
    or a disc's stress over time."""
    three = run.series('three_wave')
    if three is None:
        return
    fig, ax = plt.subplots(figsize=(8, 3.8))
    if 'stress_3wave' in three:
        for form, label in (('1wave', '1-wave'), ('2wave', '2-wave'), ('3wave', '3-wave')):
            ax.plot(three['strain_' + form], three['stress_' + form] / 1e6, label=label)
        ax.set_xlabel('engineering strain, compression positive')
        ax.set_ylabel('stress (MPa)')
        ax.legend(fontsize=8)
        page.figure(fig, 'stress_strain.png', 'The cylinder\'s stress against its strain by the 1-, 2- and 3-wave '
                                              'relations (/series/three_wave/stress_*, strain_*).')
    else:
        ax.plot(three['time'] * US, three['tensile_stress'] / 1e6, 'k')
        ax.set_xlabel('time from the incident front at the specimen (us)')
        ax.set_ylabel('tensile stress at the centre (MPa)')
        page.figure(fig, 'stress_time.png', 'The disc\'s tensile stress at its centre from the three-wave forces '
                                            '(/series/three_wave/tensile_stress).')


def bar_gauges(run, page):
    gauges = sorted(k[len('gauge_'):] for k in run.h5.get('/series', {}).keys() if k.startswith('gauge_'))
    if not gauges:
        return
    fig, axes = plt.subplots(len(gauges), 1, figsize=(8, 2.6 * len(gauges)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], gauges):
        s = run.series('gauge_' + name)
        ax.plot(s['time'] * US, s['strain'] * 1e6, 'k', label='simulated')
        if 'model_theory_strain' in s:
            ax.plot(s['time'] * US, s['model_theory_strain'] * 1e6, 'C3--', lw=1, label="the model's theory")
        if 'rod_theory_strain' in s:
            ax.plot(s['time'] * US, s['rod_theory_strain'] * 1e6, 'C0:', lw=1, label='1D rod theory')
        ax.set_ylabel(f'gauge {name} (microstrain)')
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel('time (us)')
    page.figure(fig, 'gauges.png', 'The bar gauge signals against their theories (/series/gauge_*).')


def run_report(run, page):
    page.add('Run', f'<p>{html.escape(run.folder)}: scene <b>{html.escape(str(run.scene))}</b>, status '
                    f'{html.escape(str(run.summary.get("run.status", "?")))}. Files: '
                    f'{page.link(os.path.join(run.folder, "summary.json"))}, '
                    f'{page.link(os.path.join(run.folder, "run.h5"))}.</p>')
    page.add('Figures', '')
    if run.scene == 'bar_wave':
        bar_gauges(run, page)
        energies(run, page)
    elif run.scene == 'analyze_shpb':
        waves(run, page)
        face_forces(run, page)
        specimen_curve(run, page)
    else:
        stress_and_cracks(run, page)
        waves(run, page)
        crack_maps(run, page)
        stress_maps(run, page)
        energies(run, page)
        crack_shares(run, page)
        damage(run, page)
        roses(run, page)
        fragments(run, page)
        bar_gauges(run, page)
    if not page.figures:
        page.skip('every figure', f'the run of scene {run.scene} holds none of the series the figures draw')
    rows = [(k, fmt(v), unit_of(k)) for k, v in run.summary.items()]
    page.add('Summary', table(['key', 'value', 'unit'], rows))


# --------------------------------------------------------------------------
# A sweep's figures

class Sweep:
    def __init__(self, folder):
        self.folder = folder
        data = read_json(os.path.join(folder, 'sweep.json'))
        self.columns, self.rows = data.get('columns', []), data.get('rows', [])
        if 'exit_code' in self.columns:
            self.varied = self.columns[1:self.columns.index('exit_code')]
        else:
            self.varied = []
        self.seed_entry = None
        prm = os.path.join(folder, 'sweep.prm')
        if os.path.isfile(prm):
            with open(prm, encoding='utf-8') as f:
                m = re.search(r'^\s*set\s+Seed entry\s*=\s*(\S+)', f.read(), re.M)
            if m and m.group(1) in self.varied:
                self.seed_entry = m.group(1)
        fits_path = os.path.join(folder, 'fits.json')
        self.fits = read_json(fits_path) if os.path.isfile(fits_path) else None
        self.scene = ''
        for row in self.rows:
            summary = os.path.join(folder, str(row.get('case', '')), 'summary.json')
            if os.path.isfile(summary):
                self.scene = read_json(summary).get('run', {}).get('scene', '')
                break

    def column(self, key):
        """The column as floats (NaN where a case lacks it), or None when no case has it."""
        values = []
        for row in self.rows:
            v = row.get(key)
            if isinstance(v, str):
                try:
                    v = float(v)
                except ValueError:
                    v = None
            v = number(v)
            values.append(float('nan') if v is None else v)
        values = np.array(values, dtype=float)
        return values if np.isfinite(values).any() else None

    def seeds(self):
        if self.seed_entry is None:
            return [None] * len(self.rows)
        return [row.get(self.seed_entry) for row in self.rows]


MARKERS = 'osD^vP*X'

# (figure, y columns [(key, label, scale)], y label, fit names, paper drawing, log y)
RATE_FIGURES = [
    ('strength.png', [('dynamic_tensile_strength_Pa', 'dynamic tensile strength', 1e-6)], 'strength (MPa)', [],
     [('strength_MPa', 'static Brazilian and Test 1 strengths', 0)], False),
    ('d50.png', [('fragments.d50_m3', 'd50', 1e9)], 'd50 (mm^3)', ['d50'], [('d50_mm3', 'd50', 0)], True),
    ('weibull_a.png', [('damage.weibull_a_s', 'Weibull a', 1e6)], 'Weibull a (us)', ['weibull_a'],
     [('weibull_a_us', 'a', 0)], False),
    ('weibull_b.png', [('damage.weibull_b', 'Weibull b', 1.0)], 'Weibull b', ['weibull_b'], [('weibull_b', 'b', 0)],
     False),
    ('crack_shares.png', [('cracks.ig_tension_share', 'IG tension', 100), ('cracks.ig_shear_share', 'IG shear', 100),
                          ('cracks.tg_tension_share', 'TG tension', 100), ('cracks.tg_shear_share', 'TG shear', 100)],
     'share of the cracks (%)', ['share_ig_tension', 'share_ig_shear', 'share_tg_tension', 'share_tg_shear'],
     [('share_ig_tension_pct', 'IG tension', 0), ('share_tg_tension_pct', 'TG tension', 2)], False),
    ('energies.png', [('energy.kinetic_J', 'kinetic', 1.0), ('energy.slip_work_J', 'slip (friction) work', 1.0)],
     'energy at the end (J)', ['kinetic_energy', 'slip_energy'],
     [('kinetic_J', 'kinetic', 0), ('friction_J', 'friction', 1)], True),
]


def scatter_points(ax, x, y, seeds, colour, label):
    distinct = list(dict.fromkeys(seeds))
    for k, seed in enumerate(distinct):
        sel = np.array([s == seed for s in seeds]) & np.isfinite(x) & np.isfinite(y)
        if not sel.any():
            continue
        name = label + ('' if seed is None else f', seed {seed}')
        ax.plot(x[sel], y[sel], MARKERS[k % len(MARKERS)], color=colour, ls='', label=name)


def draw_fit(ax, fit, scale, colour):
    curve = fit.get('curve') or {}
    cx, cy = np.asarray(curve.get('x', []), dtype=float), np.asarray(curve.get('y', []), dtype=float)
    if len(cx) and len(cx) == len(cy):
        ax.plot(cx, cy * scale, '-', color=colour, lw=1.2,
                label='fit' + ('' if fit.get('supported', True) else ' (not supported)'))
        return True
    return False


def sweep_rate_figures(sweep, page, xkey, x, fits_usable):
    seeds = sweep.seeds()
    fits = (sweep.fits or {}).get('fits', {}) if fits_usable else {}
    xlabel = f'{xkey} ({unit_of(xkey) or "1"})'
    # DIF needs the static strength: its points come from fits.json's dif.
    dif = fits.get('dif')
    fig, ax = plt.subplots(figsize=(6, 4))
    drawn = False
    if dif and dif.get('x') and dif.get('y'):
        ax.plot(np.asarray(dif['x'], float), np.asarray(dif['y'], float), 'ko', label='DIF (fits.json points)')
        drawn = draw_fit(ax, dif, 1.0, 'k') or True
    elif 'dif' in sweep.columns:
        scatter_points(ax, x, sweep.column('dif'), seeds, 'k', 'DIF')
        drawn = True
    if drawn:
        xs = np.linspace(0, max(45.0, np.nanmax(x) if np.isfinite(x).any() else 45.0), 200)
        rate0, alpha = PAPER['dif']['law']
        ax.plot(xs, 1 + (xs / rate0) ** alpha, 'C7--', label="paper: DIF = 1 + (rate/5.0)^0.78")
        ax.set_xlabel(xlabel)
        ax.set_ylabel('DIF')
        ax.legend(fontsize=7)
        page.figure(fig, 'dif.png', html.escape('DIF against the strain rate: the points and fit of fits.json "dif" '
                                                '(sigma_td over the static strength), the paper\'s eq. 16 beside.'))
    else:
        plt.close(fig)
        if sweep.fits is not None and not fits_usable:
            why = f'fits.json\'s "dif" is against {sweep.fits.get("x_key")}, the figures against {xkey}'
        else:
            why = 'DIF needs the static strength, which the sweep\'s fits.json "dif" supplies; this sweep has none'
        page.skip('dif.png', why)
    for name, ys, ylabel, fit_names, paper, logy in RATE_FIGURES:
        present = [(k, label, scale, sweep.column(k)) for k, label, scale in ys]
        present = [p for p in present if p[3] is not None]
        if not present:
            page.skip(name, 'no case of the sweep holds ' + ', '.join(k for k, _, _ in ys))
            continue
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        sources = []
        for i, (key, label, scale, y) in enumerate(present):
            scatter_points(ax, x, y * scale, seeds, f'C{i}', label)
            sources.append(key)
            fit_name = fit_names[[k for k, _, _ in ys].index(key)] if fit_names else None
            if fit_name and fit_name in fits:
                draw_fit(ax, fits[fit_name], scale, f'C{i}')
                sources.append(f'fits.json "{fit_name}"')
        for paper_key, label, series in paper or []:
            px, py = zip(*PAPER[paper_key])
            ax.plot(px, py, 'x--', color=f'C{series}', alpha=0.6, ms=9, lw=1,
                    label=f"paper: {label}" + (' (static at 0)' if px[0] == 0 else '') +
                          (" (its 2D model, per its own thickness)" if paper_key.endswith('_J') else ''))
        if logy:
            ax.set_yscale('log')
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=6)
        page.figure(fig, name, html.escape(f'{ylabel} against {xkey}: ' + ', '.join(sources) +
                                           ('; the paper\'s values beside' if paper else '') + '.'))


SWEEP_BOOKKEEPING = re.compile(r'(wall|build_time|time_step|threads|seconds|^case$|exit_code|version|'
                               r'packing\.|relaxation|iterations)')


def sweep_other_figures(sweep, page, xkey, x):
    keys = []
    for key in sweep.columns:
        if key in sweep.varied or SWEEP_BOOKKEEPING.search(key):
            continue
        y = sweep.column(key)
        if y is None:
            continue
        finite = y[np.isfinite(y)]
        if len(finite) > 1 and np.ptp(finite) > 1e-12 * max(1.0, np.max(np.abs(finite))):
            keys.append(key)
    if not keys:
        page.skip('sweep figures', f'no numeric key of the table changes across the cases against {xkey}')
        return
    shown = keys[:16]
    if len(keys) > len(shown):
        page.skip(f'{len(keys) - len(shown)} more keys', 'the figure draws the first 16 keys that change across '
                                                         'the cases; sweep.csv holds every one')
    cols = 4 if len(shown) > 4 else len(shown)
    rows = (len(shown) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.7 * rows), squeeze=False)
    seeds = sweep.seeds()
    for ax, key in zip(axes.flat, shown):
        scatter_points(ax, x, sweep.column(key), seeds, 'C0', '')
        ax.set_title(f'{key} ({unit_of(key) or "1"})', fontsize=7)
        ax.tick_params(labelsize=6)
    for ax in list(axes.flat)[len(shown):]:
        ax.axis('off')
    for ax in axes[-1]:
        ax.set_xlabel(xkey, fontsize=7)
    fig.tight_layout()
    page.figure(fig, 'sweep_keys.png', html.escape(
        f'The numeric keys of the table that change across the cases, against {xkey} (sweep.json): ' +
        ', '.join(shown) + '.'))


def sweep_report(sweep, page, xkey_asked):
    fits_key = (sweep.fits or {}).get('x_key')
    candidates = [xkey_asked] if xkey_asked else [k for k in (fits_key, DEFAULT_RATE_KEY) if k]
    xkey = next((k for k in candidates if k in sweep.columns and sweep.column(k) is not None), None)
    if xkey_asked and xkey is None:
        fail(f'--x {xkey_asked}: the table of {sweep.folder} has no numeric column of that name')
    rate_sweep = xkey is not None
    if xkey is None:
        xkey = next((k for k in sweep.varied if k != sweep.seed_entry and sweep.column(k) is not None), None)
    page.add('Sweep', f'<p>{html.escape(sweep.folder)}: {len(sweep.rows)} cases of scene '
                      f'<b>{html.escape(str(sweep.scene))}</b>, varying {html.escape(", ".join(sweep.varied))}. '
                      f'Files: {page.link(os.path.join(sweep.folder, "sweep.csv"))}, '
                      f'{page.link(os.path.join(sweep.folder, "sweep.json"))}, '
                      f'{page.link(os.path.join(sweep.folder, "sweep.h5"))}, '
                      f'{page.link(os.path.join(sweep.folder, "fits.json"))}.</p>')
    page.add('Figures', '')
    fits_usable = sweep.fits is not None and (fits_key is None or fits_key == xkey)
    if sweep.fits is not None and not fits_usable:
        page.skip('the fit curves', f'fits.json fits against {fits_key}, the figures draw against {xkey}')
    if not sweep.rows:
        page.skip('every figure', 'the sweep\'s table has no case')
    elif xkey is None:
        page.skip('every figure', 'no varied entry of the sweep is numeric, and the table has no strain rate column')
    elif rate_sweep:
        sweep_rate_figures(sweep, page, xkey, sweep.column(xkey), fits_usable)
    else:
        sweep_other_figures(sweep, page, xkey, sweep.column(xkey))
    if sweep.fits is not None:
        rows = []
        for name, fit in (sweep.fits.get('fits') or {}).items():
            params, errors = fit.get('parameters', {}), fit.get('standard_errors', {})
            rows.append((name, fit.get('law', ''), fit.get('y_key', ''),
                         '; '.join(f'{k} = {fmt(v)} ± {fmt(errors.get(k))}' for k, v in params.items()),
                         fmt(fit.get('supported')), fit.get('caveat', '')))
        page.add('Fits (fits.json)', f'<p>against {html.escape(str(fits_key))}</p>' +
                 table(['fit', 'law', 'y', 'parameters ± standard errors', 'supported', 'caveat'], rows))
    shown = ['case'] + sweep.varied + ['status'] + [k for k in sweep.columns if k in DRAWN_KEYS or k == xkey]
    shown = list(dict.fromkeys(k for k in shown if k in sweep.columns))
    rows = [[row.get(k) for k in shown] for row in sweep.rows]
    page.add('Table', '<p>the drawn columns; ' + page.link(os.path.join(sweep.folder, 'sweep.csv')) +
             ' holds every one</p>' + table([f'{k} ({unit_of(k)})' if unit_of(k) else k for k in shown], rows))


DRAWN_KEYS = {k for _, ys, *_ in RATE_FIGURES for k, _, _ in ys} | {'dif'}


# --------------------------------------------------------------------------

def main(argv):
    args = argv[1:]
    results, out, xkey = None, None, None
    i = 0
    while i < len(args):
        if args[i] in ('--out', '--x') and i + 1 < len(args):
            if args[i] == '--out':
                out = args[i + 1]
            else:
                xkey = args[i + 1]
            i += 2
        elif args[i].startswith('--'):
            fail(f"unknown option '{args[i]}'; expected --out DIR or --x KEY")
        elif results is None:
            results, i = args[i], i + 1
        else:
            fail(f"a second results folder '{args[i]}'; give one")
    if results is None:
        fail('no results folder given: kolsky report RESULTS [--out DIR] [--x KEY]')
    results = os.path.abspath(results)
    is_run = all(os.path.isfile(os.path.join(results, f)) for f in ('summary.json', 'run.h5'))
    is_sweep = os.path.isfile(os.path.join(results, 'sweep.json'))
    if not is_run and not is_sweep:
        fail(f"'{results}' holds neither a run (summary.json and run.h5) nor a sweep (sweep.json)")
    out = os.path.abspath(out or os.path.join(results, 'report'))
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        fail(f'--out {out}: cannot be made ({e})')
    page = Page(out, f'kolsky report: {results}')
    if is_sweep:
        sweep_report(Sweep(results), page, xkey)
    else:
        if xkey:
            fail('--x chooses the abscissa of a sweep; ' + results + ' holds a run')
        run_report(Run(results), page)
    page.write()
    print(f'report: {len(page.figures)} figure{"" if len(page.figures) == 1 else "s"}, {os.path.join(out, "index.html")}')
    for what, why in page.notes:
        print(f'  left out {what}: {why}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
