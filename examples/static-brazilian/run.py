#!/usr/bin/python3
"""The granite disc's static Brazilian strength, and the bond-strength
calibration of the main job.

Runs params/brazilian-granite-static.prm (the main job's disc, plain, between
rigid platens under local damping) twice: with its calibrated bond strengths
and with Table 3's strengths as printed. The DEM model is positively
homogeneous in force: scaling every bond strength (tensile and cohesion,
means and stds, IG and TG) by k scales every force of a quasi-static path by
k (linear springs, Coulomb friction, local damping). A Brazilian disc fails
in tension, so scaling the tensile strengths alone does nearly the same: the
file's tensile strengths are Table 3's times k = 13.3 MPa / (the strength with
Table 3's values), and its cohesions are scaled for the UCS. The calibrated
run checks it: it must give 13.3 MPa within the scatter the non-homogeneous
parts (contacts that form during loading, the finite platen speed) leave. --velocities adds runs at other platen speeds: the strength
must not depend on the speed when the loading is quasi-static.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--velocities 0.05,0.25] [--threads N]
                               [--report-only]

Writes FOLDER/static.md and FOLDER/static.csv.
"""
import argparse
import csv
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import TABLE3_STRENGTHS, find_kolsky, run_kolsky  # noqa: E402
STATIC = os.path.join(HERE, '../../params/brazilian-granite-static.prm')
PAPER_STATIC_PA = 13.3e6

def static_file_value(section, entry):
    """A number the static file sets: `set ENTRY = VALUE` in subsection SECTION."""
    subsection = None
    with open(STATIC) as f:
        for raw in f:
            words = raw.split('#', 1)[0].split()
            if words[:1] == ['subsection']:
                subsection = ' '.join(words[1:])
            elif words[:1] == ['end']:
                subsection = None
            elif subsection == section and words[:1] == ['set'] and ' '.join(words[1:]).split('=')[0].strip() == entry:
                return float(words[-1])
    sys.exit('run.py: %s sets no %s/%s' % (STATIC, section, entry))


def calibrated_scale():
    """The calibrated file's tensile-strength scale: its intergranular tensile
    strength over Table 3's 23 MPa (its cohesions are scaled for the UCS)."""
    return static_file_value('Intergranular', 'Tensile strength') / 23e6


def speed_overrides(velocity):
    """Platen speed, and a maximum time scaled with the closing it allows: the
    file's maximum time is for its own speed."""
    file_velocity = static_file_value('Platens', 'Velocity')
    file_time = static_file_value('Integration', 'Maximum time')
    return ['Platens/Velocity=%g' % velocity, 'Integration/Maximum time=%g' % (file_time * file_velocity / velocity)]


def collect(folder, name, velocity):
    with open(os.path.join(folder, 'summary.json')) as f:
        s = json.load(f)
    c = s.get('cracks', {})
    return {
        'case': name, 'velocity_m_s': velocity,
        'strength_MPa': s['static_tensile_strength_Pa'] / 1e6,
        'failed': s['disc_failed'],
        'displacement_at_peak_um': s['platen_displacement_at_peak_m'] * 1e6,
        'time_of_peak_us': s['time_of_peak_s'] * 1e6,
        'eta_at_peak': s['quasi_static']['equilibrium_factor_at_peak'],
        'kinetic_share_at_peak': s['quasi_static']['kinetic_share_of_input_work_at_peak'],
        'E_GPa': s.get('specimen', {}).get('elastic_modulus_Pa', float('nan')) / 1e9,
        'nu': s.get('specimen', {}).get('poisson_ratio', float('nan')),
        'cracks': c.get('total', 0),
        'ig_tension': c.get('ig_tension_share', float('nan')),
        'tg_tension': c.get('tg_tension_share', float('nan')),
        'shear': c.get('ig_shear_share', 0) + c.get('tg_shear_share', 0),
        'within_30deg': c.get('tension_within_30deg_of_axis_share', float('nan')),
        'contact_zone_cracks': c.get('contact_zone_count', 0),
        'central_tension_cracks': c.get('central_tension_count', 0),
        'splitting_start_x_mm': c.get('splitting_initiation_x_m', float('nan')) * 1e3,
        'd50_mm3': s.get('fragments', {}).get('d50_m3', float('nan')) * 1e9,
        'wall_s': s['run']['wall_time_s'],
    }


COLUMNS = [('velocity_m_s', 'platen speed [m/s]', '%.2f'), ('strength_MPa', 'strength [MPa]', '%.2f'),
           ('failed', 'failed', '%s'), ('displacement_at_peak_um', 'closing at peak [um]', '%.0f'),
           ('time_of_peak_us', 'peak at [us]', '%.0f'), ('eta_at_peak', 'eta at peak', '%.3f'),
           ('kinetic_share_at_peak', 'kinetic / work at peak', '%.1e'), ('E_GPa', 'E (SG1) [GPa]', '%.1f'),
           ('nu', 'nu (SG1)', '%.2f'), ('cracks', 'cracks', '%d'), ('ig_tension', 'IG tension', '%.2f'),
           ('tg_tension', 'TG tension', '%.2f'), ('shear', 'shear', '%.2f'),
           ('within_30deg', 'tension within 30 deg of axis', '%.2f'),
           ('contact_zone_cracks', 'contact-zone cracks', '%d'), ('central_tension_cracks', 'central tension', '%d'),
           ('splitting_start_x_mm', 'splitting starts at x [mm]', '%.1f'), ('d50_mm3', 'd50 [mm^3]', '%.1f'),
           ('wall_s', 'wall [s]', '%.0f')]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=os.path.join(HERE, 'output'))
    ap.add_argument('--velocities', default='0.05', help='platen speeds of the calibrated disc, m/s')
    ap.add_argument('--threads', type=int, default=0)
    ap.add_argument('--report-only', action='store_true')
    args = ap.parse_args()
    try:
        velocities = [float(v) for v in args.velocities.split(',') if v]
    except ValueError:
        sys.exit('run.py: --velocities: expected comma-separated speeds in m/s, e.g. 0.25,0.05')
    kolsky = None if args.report_only else find_kolsky(args.kolsky)
    cases = [('table3-strengths', velocities[0], TABLE3_STRENGTHS)]
    cases += [('calibrated', v, []) for v in velocities]
    rows = []
    for name, v, overrides in cases:
        folder = os.path.join(args.out, 'runs', '%s-v%g' % (name, v))
        if kolsky:
            run_kolsky(kolsky, STATIC, folder, overrides + speed_overrides(v), args.threads)
        rows.append(collect(folder, name, v))

    table3 = rows[0]['strength_MPa']
    factor = PAPER_STATIC_PA / 1e6 / table3
    lines = ['# Static Brazilian strength of the main job\'s disc', '',
             'Paper: 13.3 MPa (lab, 50 mm disc, flat platens), E = 42.3 GPa, nu = 0.21; static IG/TG tension '
             'shares 0.72/0.25, shear under 5 %, tensile cracks within 30 deg of the axis, d50 104.4 mm^3.', '',
             '| case | ' + ' | '.join(c[1] for c in COLUMNS) + ' |',
             '|---|' + '---|' * len(COLUMNS)]
    for r in rows:
        lines.append('| %s | ' % r['case'] + ' | '.join(fmt % r[key] for key, _, fmt in COLUMNS) + ' |')
    lines += ['', 'Force homogeneity predicts the factor k = 13.3 MPa / %.2f MPa = %.3f; the calibrated file uses '
              'Table 3 x %.3f.' % (table3, factor, calibrated_scale())]
    text = '\n'.join(lines) + '\n'
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'static.md'), 'w') as f:
        f.write(text)
    with open(os.path.join(args.out, 'static.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print(text)


if __name__ == '__main__':
    main()
