#!/usr/bin/python3
"""Field snapshots and their ParaView indexes (.pvd).

usage: snapshot_test.py KOLSKY CASE PRM WORKDIR

CASE is one of
  bar-wave      a fem1d bar_wave run with two snapshot times: bar.pvd lists
                exactly the VTU files in the folder, at the times of the
                steps that reached the requested ones, each file parses, and
                the bar's axial stress along it is d'Alembert's, the pulse
                shifted by c0 t: sigma(x, t) = -p(t - x / c0) (the pulse p
                compression positive, the stress tension positive);
  none          the same run without `Snapshot times` writes no .vtu and no .pvd;
  dem-lattice   a dem_lattice run that breaks bonds: particles.pvd and
                cracks.pvd list their files, the cracks of a snapshot are the
                crack log's up to its time, each particle's broken_bonds sum
                to twice the cracks and its damage is broken_bonds over a
                whole number of first bonds (at most 6 in a hexagonal lattice);
  brazilian     the same of a brazilian run, whose last requested time lies
                beyond its end: the indexes list the snapshots it reached;
  particle-bars the particle bars of shpb in contact: the transmitted bar's
                disks carry the whole pulse at its place, the incident bar's
                none, 60 us after the front reached the contact;
  shpb-killed   an shpb run killed by SIGKILL once it has written a checkpoint
                leaves a valid index of the snapshots written so far; the
                restart from that checkpoint into the same folder, and one
                into another folder, end with the index and the files of an
                uninterrupted run, byte for byte.
"""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import numpy


def kolsky(binary, prm, folder, sets):
    command = [binary, prm, '--quiet', '--set', 'Output/Folder=' + folder]
    for s in sets:
        command += ['--set', s]
    print('running:', ' '.join(command), flush=True)
    done = subprocess.run(command, capture_output=True, text=True)
    sys.stdout.write(done.stdout + done.stderr)
    return done


def read_index(path):
    root = ET.parse(path).getroot()
    assert root.get('type') == 'Collection', path + ' is not a VTK collection'
    return [(float(d.get('timestep')), d.get('file')) for d in root.iter('DataSet')]


def read_vtu(path):
    """Points (n x 3), the point data by name, and the TIME field."""
    root = ET.parse(path).getroot()
    piece = root.find('UnstructuredGrid/Piece')
    n = int(piece.get('NumberOfPoints'))
    points = numpy.array(piece.find('Points/DataArray').text.split() if n else [], float).reshape(n, 3)
    data = {}
    for array in piece.find('PointData'):
        values = numpy.array(array.text.split() if n else [], float)
        components = int(array.get('NumberOfComponents', '1'))
        data[array.get('Name')] = values.reshape(n, components) if components > 1 else values
    stamp = float(root.find('UnstructuredGrid/FieldData/DataArray').text)
    return points, data, stamp


def check_series(folder, name, requested, failures):
    """The index of `name` lists exactly its VTU files in the folder, each at
    the time it holds, which is the first step at or after a requested time."""
    index = os.path.join(folder, name + '.pvd')
    if not os.path.exists(index):
        failures.append('no %s.pvd' % name)
        return []
    entries = read_index(index)
    listed = sorted(f for _, f in entries)
    present = sorted(f for f in os.listdir(folder) if f.startswith(name + '_') and f.endswith('.vtu'))
    if listed != present:
        failures.append('%s.pvd lists %s, the folder holds %s' % (name, listed, present))
    if len(entries) != len(requested):
        failures.append('%s.pvd lists %d snapshots, %d were asked for' % (name, len(entries), len(requested)))
    for (t, f), want in zip(entries, requested):
        _, _, stamp = read_vtu(os.path.join(folder, f))
        if stamp != t:
            failures.append('%s holds TIME %r, its index %r' % (f, stamp, t))
        if not want <= t < want + 1e-6:
            failures.append('%s at t = %g s for the requested %g s' % (f, t, want))
    if any(f.endswith('.partial') for f in os.listdir(folder)):
        failures.append('a temporary .partial file is left in ' + folder)
    return entries


def bar_wave(binary, prm, workdir):
    folder = os.path.join(workdir, 'bar_wave')
    times = [30e-6, 70e-6]
    if kolsky(binary, prm, folder, ['Fields/Snapshot times=%g, %g' % tuple(times),
                                    'Run/End time=1e-4']).returncode != 0:
        return ['the run failed']
    failures = []
    entries = check_series(folder, 'bar', times, failures)
    # bar_wave_fem1d.prm: steel, E = 210 GPa, rho = 7800 kg/m^3; a 100 MPa,
    # 50 us half-sine; the dashpot far end at 0.5 m reflects nothing.
    c0 = math.sqrt(210e9 / 7800)
    for t, f in entries:
        points, data, _ = read_vtu(os.path.join(folder, f))
        x = points[:, 0]
        s = t - x / c0
        theory = numpy.where((s > 0) & (s < 50e-6), -100e6 * numpy.sin(math.pi * s / 50e-6), 0.0)
        error = numpy.sqrt(numpy.sum((data['axial_stress'] - theory) ** 2) / numpy.sum(theory ** 2))
        peak = abs(data['axial_stress'].min() / theory.min() - 1)
        print('%s: t = %.4g s, %d nodes, stress relative L2 error %.3g, peak error %.3g'
              % (f, t, len(x), error, peak))
        # the gauge at 0.25 m meets the same theory within 1 % (bar_wave_fem1d.expected)
        if not error < 0.01 or not peak < 0.01:
            failures.append('%s: the axial stress is %.3g (L2) and %.3g (peak) from d\'Alembert, more than 1 %%'
                            % (f, error, peak))
        # both written to 9 digits
        if not numpy.allclose(data['axial_stress'], 210e9 * data['axial_strain'], rtol=1e-8, atol=0):
            failures.append('%s: axial_stress is not E axial_strain' % f)
    return failures


def none(binary, prm, workdir):
    folder = os.path.join(workdir, 'none')
    if kolsky(binary, prm, folder, ['Run/End time=1e-4']).returncode != 0:
        return ['the run failed']
    written = [f for f in os.listdir(folder) if f.endswith(('.vtu', '.pvd', '.partial'))]
    return ['a run without Snapshot times wrote %s' % written] if written else []


def dem_lattice(binary, prm, workdir):
    folder = os.path.join(workdir, 'dem_lattice')
    times = [5e-5, 1.2e-4]
    if kolsky(binary, prm, folder, ['Fields/Snapshot times=%g, %g' % tuple(times),
                                    'Integration/Stop after failure=false',
                                    'Integration/End time=1.3e-4']).returncode != 0:
        return ['the run failed']
    return dem_fields(folder, times, 6)


def brazilian(binary, prm, workdir):
    folder = os.path.join(workdir, 'brazilian')
    # the disc fails at 280 us with platens at 0.2 m/s (restart tests); the
    # third time lies beyond the run's end and is never reached
    times = [1e-4, 2.5e-4]
    if kolsky(binary, prm, folder, ['Platens/Velocity=0.2',
                                    'Fields/Snapshot times=%g, %g, 1' % tuple(times)]).returncode != 0:
        return ['the run failed']
    return dem_fields(folder, times, None)


def dem_fields(folder, times, most_first_bonds):
    """The DEM series of a run: the cracks of each snapshot are the crack
    log's up to its time, broken_bonds sum to twice the cracks, and damage
    is broken_bonds over a whole number of first bonds (at most
    `most_first_bonds` when given)."""
    failures = []
    particles = check_series(folder, 'particles', times, failures)
    cracks = check_series(folder, 'cracks', times, failures)
    with h5py.File(os.path.join(folder, 'run.h5'), 'r') as f:
        crack_time = f['dem/cracks/time'][()]
    for (t, pf), (_, cf) in zip(particles, cracks):
        _, p, _ = read_vtu(os.path.join(folder, pf))
        points, c, _ = read_vtu(os.path.join(folder, cf))
        logged = int(numpy.sum(crack_time <= t))
        broken = p['broken_bonds']
        print('%s: %d cracks (the log: %d by then), %d damaged particles, %d fragments'
              % (cf, len(points), logged, int(numpy.sum(broken > 0)), int(p['fragment'].max()) + 1))
        if len(points) != logged or (len(points) and not numpy.all(c['time'] <= t)):
            failures.append('%s holds %d cracks, the crack log %d up to t = %g s' % (cf, len(points), logged, t))
        if broken.sum() != 2 * len(points):
            failures.append('%s: broken_bonds sum to %g, twice the cracks is %d' % (pf, broken.sum(), 2 * len(points)))
        hit = broken > 0
        first = broken[hit] / p['damage'][hit]
        # damage is written to 9 digits
        whole = numpy.all(numpy.abs(first - numpy.round(first)) < 1e-6) and numpy.all(first >= broken[hit] - 1e-6)
        if not whole or (most_first_bonds and not numpy.all(first <= most_first_bonds + 1e-6)):
            failures.append('%s: damage is not broken_bonds over a whole number of first bonds (at most %s)'
                            % (pf, most_first_bonds))
        if numpy.any(p['damage'][~hit] != 0):
            failures.append('%s: particles without a broken bond have damage' % pf)
        if p['stress'].shape != (len(broken), 9):
            failures.append('%s: the stress is not a tensor a particle' % pf)
    if cracks and len(read_vtu(os.path.join(folder, cracks[-1][1]))[0]) == 0:
        failures.append('no bond broke by the last snapshot: the case checks nothing about cracks')
    return failures


def particle_bars(binary, prm, workdir):
    folder = os.path.join(workdir, 'particle_bars')
    if kolsky(binary, prm, folder, ['Fields/Snapshot times=60e-6']).returncode != 0:
        return ['the run failed']
    failures = []
    for name in ('incident_bar', 'transmitted_bar'):
        check_series(folder, name, [60e-6], failures)
    if failures:
        return failures
    with open(os.path.join(folder, 'summary.json')) as f:
        c = json.load(f)['bars']['transmitted']['c_compression_m_per_s']
    # shpb_particle_bars_in_contact.prm: two bars of one impedance in contact
    # at x = 0 pass the whole 100 MPa, 60 us half-sine on; 60 us after its
    # front reached the contact it has left the incident bar, and its peak
    # (30 us into it) is c t = 30 us c inside the transmitted bar.
    _, incident, _ = read_vtu(os.path.join(folder, 'incident_bar_0.vtu'))
    points, transmitted, _ = read_vtu(os.path.join(folder, 'transmitted_bar_0.vtu'))
    t = read_index(os.path.join(folder, 'transmitted_bar.pvd'))[0][0]
    stress = transmitted['axial_stress']
    peak, at = stress.min(), points[numpy.argmin(stress), 0]
    left = numpy.abs(incident['axial_stress']).max()
    print('transmitted bar: peak %.4g MPa at x = %.4g m (theory -100 MPa at %.4g m); incident bar: |stress| <= %.3g MPa'
          % (peak / 1e6, at, c * (t - 30e-6), left / 1e6))
    if abs(peak / -100e6 - 1) > 0.01:
        failures.append('the transmitted pulse\'s peak is %g Pa, not -100 MPa within 1 %%' % peak)
    if abs(at - c * (t - 30e-6)) > 2e-3:  # two disk diameters
        failures.append('the transmitted peak is at x = %g m, theory %g m' % (at, c * (t - 30e-6)))
    if left > 2e6:
        failures.append('the incident bar still holds %g Pa, more than 2 %% of the pulse' % left)
    return failures


def shpb_killed(binary, prm, workdir):
    times = [10e-6, 55e-6]
    sets = ['Integration/Specimen time=60e-6', 'Checkpoints/Interval=2.2e-4', 'Threads=1',
            'Fields/Snapshot times=%g, %g' % tuple(times)]
    series = ['particles', 'cracks', 'incident_bar', 'transmitted_bar']
    whole = os.path.join(workdir, 'uninterrupted')
    if kolsky(binary, prm, whole, sets).returncode != 0:
        return ['the uninterrupted run failed']
    failures = []
    for name in series:
        check_series(whole, name, times, failures)

    killed = os.path.join(workdir, 'killed')
    command = [binary, prm, '--quiet', '--set', 'Output/Folder=' + killed] + sum([['--set', s] for s in sets], [])
    run = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = os.path.join(killed, 'dem_checkpoint.bin')
    while run.poll() is None and not os.path.exists(checkpoint):
        time.sleep(0.02)
    run.send_signal(signal.SIGKILL)
    run.wait()
    if not os.path.exists(checkpoint):
        return failures + ['the run ended before its checkpoint']
    for name in series:
        entries = read_index(os.path.join(killed, name + '.pvd'))
        for _, f in entries:
            read_vtu(os.path.join(killed, f))
        print('killed run: %s.pvd lists %d snapshot(s), all of which parse' % (name, len(entries)))
        if len(entries) >= len(times):
            failures.append('the run was killed after its last snapshot: nothing was left to restart')
    elsewhere = os.path.join(workdir, 'restarted_elsewhere')
    for folder in (killed, elsewhere):
        if kolsky(binary, prm, folder, sets + ['Checkpoints/Restart from=' + os.path.abspath(checkpoint)]).returncode != 0:
            failures.append('the restart into %s failed' % folder)
            continue
        for name in series:
            mine = read_index(os.path.join(folder, name + '.pvd'))
            if mine != read_index(os.path.join(whole, name + '.pvd')):
                failures.append('%s/%s.pvd differs from the uninterrupted run\'s' % (folder, name))
            for _, f in mine:
                with open(os.path.join(folder, f), 'rb') as a, open(os.path.join(whole, f), 'rb') as b:
                    if a.read() != b.read():
                        failures.append('%s/%s differs from the uninterrupted run\'s' % (folder, f))
        print('restarted into %s: the indexes and files are the uninterrupted run\'s' % folder)
    return failures


def main():
    binary, case, prm, workdir = sys.argv[1:5]
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    cases = {'bar-wave': bar_wave, 'none': none, 'dem-lattice': dem_lattice, 'brazilian': brazilian,
             'particle-bars': particle_bars, 'shpb-killed': shpb_killed}
    failures = cases[case](binary, prm, workdir)
    if failures:
        print('FAILED:\n' + '\n'.join(failures))
        return 1
    print('1 passed, 0 failed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
