#!/usr/bin/python3
"""The paper's Test 1, figure by figure: runs the main job
(params/shpb-granite-test1.prm, Table 3 calibrated to the granite's E, nu,
static Brazilian strength and UCS, flattened disc) and variants that undo one choice
at a time, then sets every case beside the paper.

usage: /usr/bin/python3 run.py [--kolsky PATH] [--out FOLDER] [--cases a,b,...] [--threads N]
                               [--report-only]

Writes FOLDER/reproduction.md (the table), FOLDER/reproduction.csv and
FOLDER/stress.png (sigma(t) of every case). --report-only rebuilds the report
from runs already in FOLDER/runs.
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
from kolsky_examples import TABLE3_STRENGTHS, find_kolsky, pyplot, run_kolsky  # noqa: E402
MAIN_JOB = os.path.join(HERE, '../../params/shpb-granite-test1.prm')

# Table 3 as printed (the code's defaults): its IG moduli, which the main job
# calibrates, and for the `table3` case a plain disc and a slower pulse.
TABLE3_IG_MODULI = ['Intergranular/Linear modulus=0.2e9', 'Intergranular/Bond modulus=0.2e9']
PLAIN = ['Specimen source/Flattening angle=0']
RAMP_150 = ['Pulse/Amplitude=150e6', 'Pulse/Rise=100e-6']
# name -> (what changes, --set overrides on top of the main job)
CASES = {
    'main': ('the main job: Table 3 with bonded contacts elastic in shear (eq. 9), IG moduli (9 GPa), tensile '
             'strengths (x 0.93) and cohesions (x 0.75) calibrated to the granite\'s E = 42.3 GPa, nu = 0.21, '
             'static Brazilian strength 13.3 MPa and UCS 129.6 MPa, the paper\'s force-only bond stresses '
             '(Beta = 0), a flattened disc (2 alpha = 20 deg) packed from near its rim, smooth ramp of 215 MPa '
             'rising in 40 us (the paper\'s 9 /s by its eqs. 4-5)', []),
    'main-rise70': ('a slower pulse: a smooth ramp of 130 MPa rising in 70 us (the paper\'s 78 us to the peak, '
                    'but 5.6 /s by eqs. 4-5)', ['Pulse/Amplitude=130e6', 'Pulse/Rise=70e-6']),
    'main-seed2': ('the main job with packing, grains and strengths drawn from seed 2', ['Specimen/Seed=2']),
    'main-centre-start': ('the packing\'s front started at the centre (the code\'s default): a '
                          'stiffer, ordered core', ['Specimen/Front origin=0, 0']),
    'main-flat40': ('a flattened disc with 2 alpha = 40 deg, where the elastic stretch across the axis peaks at '
                    'the centre (elastic_stretch.py)', ['Specimen source/Flattening angle=40']),
    'main-plain': ('the paper\'s plain disc, loaded on a line', PLAIN),
    'main-plain-450MPa': ('the plain disc under a 450 MPa ramp', PLAIN + ['Pulse/Amplitude=450e6']),
    'main-beta1': ('bond stresses with the bending moment (Beta = 1, the code\'s default, PFC\'s parallel bond)',
                   ['Intergranular/Beta=1']),
    'main-bonded-slip': ('the linear part of a bonded contact slides at mu |F_n| under its intact bond, as in PFC\'s '
                         'linear parallel bond (Bonded contacts slide = true; the paper\'s eq. 9 keeps it elastic)',
                         ['Intergranular/Bonded contacts slide=true']),
    'main-damped': ('PFC\'s quasi-static local damping 0.7 on the disc\'s particles (Integration/Local damping; '
                    'none by default in a dynamic test), as PFC studies of SHPB tests often keep it',
                    ['Integration/Local damping=0.7']),
    'main-table3-strengths': ('Table 3\'s bond strengths as printed (the main job\'s tensile strengths / 0.93, '
                              'cohesions / 0.75)',
                              TABLE3_STRENGTHS),
    'table3': ('Table 3 as printed (IG moduli 0.2 GPa, E = 2.9 GPa, and its strengths), the plain disc, 150 MPa '
               'ramp rising in 100 us', TABLE3_IG_MODULI + TABLE3_STRENGTHS +
               PLAIN + RAMP_150),
}

# The paper's rates are its eqs. 4-5, peak over time of peak (29.5 MPa / 78 us),
# so they sit in the secant rows, not in the 10-90 % fit's.
PAPER = {'particles': 68693, 'grains': 2052, 'peak_MPa': 29.5, 'time_of_peak_us': 78,
         'stress_rate_secant_GPa_s': 378, 'strain_rate_secant_s': 9.0,
         'xi_window_us': '50-106', 'sg1_rupture_us': 80, 'sg2_rupture_us': 91, 'sg3_rupture_us': 91,
         'crack_velocity_m_s': 1136, 'ig_tension_share': '0.72 static, 0.51 at 12.5 /s',
         'tg_tension_share': '0.25 static, 0.46 at 12.5 /s',
         'splitting_start_x_mm': 'near 0 ("initiated from the middle part")'}


def xi_window(window):
    """A |xi| <= 5 % window in us, or 'none' when there is none (around the
    peak: the faces disagreed there)."""
    if not window or None in window:
        return 'none'
    return '%.0f-%.0f' % tuple(x * 1e6 for x in window)


def disc_transit(folder):
    """Time from the incident face's first load to the transmitted face's (s),
    both at 2 % of the incident face's peak force, and that peak (N)."""
    import h5py
    import numpy as np
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        t = f['/series/dem/time_from_arrival'][:]
        f_in = np.abs(f['/series/dem/force_incident_face'][:])
        f_out = np.abs(f['/series/dem/force_transmitted_face'][:])
    level = 0.02 * f_in.max()
    if not (f_out > level).any():
        return float('nan'), float(f_in.max())
    return float(t[np.argmax(f_out > level)] - t[np.argmax(f_in > level)]), float(f_in.max())


def gauge_time(s, g, key):
    """A specimen gauge's time in us, NaN when the run did not find it."""
    value = s.get('specimen_gauges', {}).get('SG%d' % g, {}).get(key)
    return value * 1e6 if isinstance(value, (int, float)) else float('nan')


def collect(folder, name, what):
    with open(os.path.join(folder, 'summary.json')) as f:
        s = json.load(f)
    transit, f_in_max = disc_transit(folder)
    cracks = s.get('cracks', {})
    macro = cracks.get('macro_crack')  # a sentence when the disc did not split
    macro = macro if isinstance(macro, dict) else {}
    diameter = s['specimen']['diameter_m']
    return {
        'case': name, 'what': what,
        'particles': s['specimen']['particles'], 'grains': s['specimen']['grains'],
        'peak_MPa': s['dynamic_tensile_strength_Pa'] / 1e6,
        'time_of_peak_us': s['time_of_peak_s'] * 1e6,
        'stress_rate_GPa_s': s['stress_rate_Pa_per_s'] / 1e9,
        'strain_rate_s': s['strain_rate_per_s'],
        'stress_rate_secant_GPa_s': s['stress_rate_secant_Pa_per_s'] / 1e9,
        'strain_rate_secant_s': s['strain_rate_secant_per_s'],
        'xi_window_us': xi_window(s.get('equilibrium_window_xi_s')),
        'xi_longest_us': xi_window(s.get('three_wave', {}).get('longest_equilibrium_window_xi_s')),
        'crack_velocity_m_s': s.get('crack_velocity_m_per_s', float('nan')),
        'crack_velocity_sg3_m_s': s.get('crack_velocity_sg1_sg3_m_per_s', float('nan')),
        'crack_velocity_cracks_m_s': s.get('crack_velocity_from_first_cracks_m_per_s', float('nan')),
        'crack_velocity_macro_m_s': s.get('crack_velocity_from_macro_crack_m_per_s', float('nan')),
        **{'sg%d_rupture_us' % g: gauge_time(s, g, 'rupture_time_s') for g in (1, 2, 3)},
        'gauge_warning': 'yes' if 'warning' in s.get('specimen_gauges', {}) else 'no',
        'ig_tension_share': cracks.get('ig_tension_share', float('nan')),
        'tg_tension_share': cracks.get('tg_tension_share', float('nan')),
        'cracks': cracks.get('total', 0),
        'first_crack_from_centre_mm': cracks.get('first_distance_from_centre_m', float('nan')) * 1e3,
        'contact_zone_cracks': cracks.get('contact_zone_count', 0),
        'central_tension_cracks': cracks.get('central_tension_count', 0),
        'splitting_start_x_mm': cracks.get('splitting_initiation_x_m', float('nan')) * 1e3,
        'splitting_early_abs_x_mm': cracks.get('splitting_early_median_abs_x_m', float('nan')) * 1e3,
        'macro_first_x_mm': macro.get('first_x_m', float('nan')) * 1e3,
        'macro_nucleation_abs_x_mm': macro.get('nucleation_median_abs_x_m', float('nan')) * 1e3,
        'axial_band_concentration': cracks.get('axial_band_concentration', float('nan')),
        'reflected_peak_ratio': s['three_wave']['reflected_peak_ratio'],
        'face_force_peak_kN': f_in_max / 1e3,
        'transit_speed_m_s': diameter / transit if transit == transit and transit > 0 else float('nan'),
        'warning': s.get('three_wave', {}).get('warning', ''),
        'wall_s': s['run']['wall_time_s'],
        'dem_s': s['wall_time_s']['dem'],
    }


COLUMNS = [('particles', 'particles', '%d'), ('grains', 'grains', '%d'), ('peak_MPa', 'peak sigma [MPa]', '%.2f'), ('time_of_peak_us', 'time of peak [us]', '%.1f'),
           ('stress_rate_secant_GPa_s', 'stress rate, peak / time of peak (eq. 4) [GPa/s]', '%.1f'),
           ('strain_rate_secant_s', 'strain rate, the same / E_s (eq. 5) [1/s]', '%.2f'),
           ('stress_rate_GPa_s', 'stress rate, 10-90 % fit [GPa/s]', '%.1f'),
           ('strain_rate_s', 'strain rate, 10-90 % fit / E_s [1/s]', '%.2f'),
           ('xi_window_us', 'window of xi within 5 % around the peak [us]', '%s'),
           ('xi_longest_us', 'longest window of xi within 5 % [us]', '%s'),
           ('sg1_rupture_us', 'SG1 (centre) ruptures at [us]', '%.1f'), ('sg2_rupture_us', 'SG2 (x = +12.5 mm) ruptures at [us]', '%.1f'),
           ('sg3_rupture_us', 'SG3 (x = -12.5 mm) ruptures at [us]', '%.1f'),
           ('crack_velocity_m_s', 'crack velocity SG1-SG2 [m/s]', '%.0f'), ('crack_velocity_sg3_m_s', 'crack velocity SG1-SG3 [m/s]', '%.0f'),
           ('crack_velocity_cracks_m_s', 'SG1-SG2 from the first tensile cracks inside the gauges [m/s]', '%.0f'),
           ('crack_velocity_macro_m_s', 'SG1-SG2 from the macro crack\'s arrival inside the gauges [m/s]', '%.0f'),
           ('gauge_warning', 'a gauge left its elastic response with no bond inside it broken (the run warns)', '%s'),
           ('ig_tension_share', 'IG tension share', '%.2f'), ('tg_tension_share', 'TG tension share', '%.2f'),
           ('cracks', 'micro-cracks', '%d'), ('first_crack_from_centre_mm', 'first crack from centre [mm]', '%.1f'),
           ('contact_zone_cracks', 'cracks in the contact zones (within D/10 of a face)', '%d'),
           ('central_tension_cracks', 'tensile cracks within R/2 of the centre', '%d'),
           ('splitting_start_x_mm', 'splitting crack starts at x [mm] (first tensile crack outside the zones)', '%.1f'),
           ('splitting_early_abs_x_mm', 'median abs(x) of its first tenth [mm]', '%.1f'),
           ('macro_first_x_mm', 'macro crack (between the two halves): first broken bond at x [mm]', '%.1f'),
           ('macro_nucleation_abs_x_mm', 'median abs(x) of the macro crack\'s first tenth [mm]', '%.1f'),
           ('axial_band_concentration', 'tensile cracks in abs(y) < D/10 over its area share', '%.2f'),
           ('reflected_peak_ratio', 'reflected / incident peak', '%.3f'),
           ('face_force_peak_kN', 'incident face force peak [kN]', '%.2f'),
           ('transit_speed_m_s', 'load transit speed across the disc [m/s]', '%.0f'),
           ('wall_s', 'wall time [s]', '%.0f'), ('dem_s', 'of which DEM [s]', '%.0f')]


def fmt(pattern, value):
    if isinstance(value, str):
        return value
    if value is None or value != value:
        return '-'
    try:
        return pattern % value
    except TypeError:
        return str(value)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kolsky')
    ap.add_argument('--out', default=os.path.join(HERE, 'output'))
    ap.add_argument('--cases', default=','.join(CASES))
    ap.add_argument('--threads', type=int, default=0)
    ap.add_argument('--report-only', action='store_true')
    args = ap.parse_args()
    names = [c for c in args.cases.split(',') if c]
    for n in names:
        if n not in CASES:
            sys.exit('run.py: unknown case %r; expected one of %s' % (n, ', '.join(CASES)))
    kolsky = None if args.report_only else find_kolsky(args.kolsky)
    rows = []
    for n in names:
        folder = os.path.join(args.out, 'runs', n)
        if not args.report_only:
            run_kolsky(kolsky, MAIN_JOB, folder, CASES[n][1], args.threads)
        if os.path.exists(os.path.join(folder, 'summary.json')):
            rows.append(collect(folder, n, CASES[n][0]))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'reproduction.csv'), 'w') as f:
        f.write('case,' + ','.join(c[0] for c in COLUMNS) + '\n')
        for r in rows:
            f.write(r['case'] + ',' + ','.join(fmt(c[2], r[c[0]]) for c in COLUMNS) + '\n')
    with open(os.path.join(args.out, 'reproduction.md'), 'w') as f:
        f.write('| quantity | paper | ' + ' | '.join(r['case'] for r in rows) + ' |\n')
        f.write('|---|---|' + '---|' * len(rows) + '\n')
        for key, label, pattern in COLUMNS:
            f.write('| %s | %s | %s |\n' % (label, PAPER.get(key, ''), ' | '.join(fmt(pattern, r[key]) for r in rows)))
        f.write('\nCases:\n\n')
        for r in rows:
            f.write('- `%s`: %s%s\n' % (r['case'], r['what'], ('; analysis warning: ' + r['warning']) if r['warning'] else ''))
    print(open(os.path.join(args.out, 'reproduction.md')).read())
    import h5py  # collect() has read the runs with it already
    plt = pyplot()
    if plt is None:
        return 0
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for r in rows:
        with h5py.File(os.path.join(args.out, 'runs', r['case'], 'run.h5'), 'r') as h:
            t = h['/series/three_wave/time'][:]
            sigma = h['/series/three_wave/tensile_stress'][:]
        ax.plot(t * 1e6, sigma / 1e6, label=r['case'])
    ax.plot([PAPER['time_of_peak_us']], [PAPER['peak_MPa']], 'k*', markersize=12, label='paper Test 1 peak')
    ax.set_xlabel('time from the incident front at the specimen [us]')
    ax.set_ylabel('tensile stress 2P/(pi D t) [MPa]')
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'stress.png'), dpi=120)
    print('wrote', os.path.join(args.out, 'reproduction.md'), 'and stress.png')
    return 0


if __name__ == '__main__':
    sys.exit(main())
