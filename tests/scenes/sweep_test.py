#!/usr/bin/python3
"""`kolsky sweep` against direct runs of the same cases.

usage: sweep_test.py KOLSKY SCENE.prm WORKDIR [MPIEXEC]

SCENE.prm is a small bar_wave file; the sweep varies Pulse/Amplitude over
three values. Checked:
- the table's rows equal the summaries of the three cases run by hand;
- a sweep killed with SIGKILL (the sweep and its cases) after its first case,
  and run again, keeps that case and gives the same table;
- a sweep stopped with SIGTERM exits 3 without a table, and run again gives
  the same table;
- under `MPIEXEC -n 2` the table is the same;
- a case killed by a signal is reported, the others finish, the sweep exits
  4, and running it again completes it;
- bad sweep input is refused with one line naming the file, line and entry,
  before any case runs.
Wall times differ from run to run and are left out of the comparisons.
"""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

AMPLITUDES = ['50e6', '100e6', '150e6']
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print('FAILED: ' + message)
    return condition


def flatten(value, key=''):
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flatten(v, key + '.' + k if key else k))
    elif isinstance(value, bool):
        out[key] = 1.0 if value else 0.0
    elif isinstance(value, (int, float)):
        out[key] = float(value)
    return out


def comparable(key):
    return 'wall' not in key


def write_sweep(path, folder, scene, vary, jobs=2, extra=''):
    with open(path, 'w') as f:
        f.write(f'set Parameter file = {scene}\nset Folder = {folder}\nset Jobs = {jobs}\n{extra}'
                f'subsection Vary\n  subsection Pulse\n    set Amplitude = {vary}\n  end\nend\n')


def table(folder):
    with open(os.path.join(folder, 'sweep.json')) as f:
        return json.load(f)


def same_numbers(a, b):
    if a is None or b is None:
        return a is None and b is None
    return a == b or math.isclose(a, b, rel_tol=1e-12, abs_tol=0)


def same_table(t, reference, label):
    rows, ref = t['rows'], reference['rows']
    if not check(len(rows) == len(ref), f'{label}: {len(rows)} rows against {len(ref)}'):
        return
    check(t['columns'] == reference['columns'], f'{label}: columns differ')
    for row, r in zip(rows, ref):
        for key in r:
            if comparable(key) and key not in ('reason',):
                a, b = row.get(key), r[key]
                ok = same_numbers(a, b) if isinstance(b, (int, float)) or b is None else a == b
                check(ok, f'{label}: case {r["case"]}: {key} = {a} against {b}')


def case_state(folder, name_prefix):
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        if name.startswith(name_prefix):
            try:
                with open(os.path.join(folder, name, 'case.json')) as f:
                    return json.load(f)['state']
            except (OSError, ValueError, KeyError):
                return None
    return None


def wait_for(predicate, process, timeout=120):
    end = time.time() + timeout
    while time.time() < end:
        if predicate():
            return True
        if process.poll() is not None:
            return False
        time.sleep(0.02)
    return False


def case_pid(case_folder):
    """The pid of the kolsky process that runs into case_folder."""
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            with open(f'/proc/{pid}/cmdline', 'rb') as f:
                args = f.read().split(b'\0')
        except OSError:
            continue
        if ('Output/Folder=' + case_folder).encode() in args:
            return int(pid)
    return None


def main():
    kolsky, scene, work = sys.argv[1:4]
    mpiexec = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else None
    scene = os.path.abspath(scene)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # The cases by hand.
    direct = []
    for i, a in enumerate(AMPLITUDES):
        folder = os.path.join(work, f'direct-{i}')
        rc = subprocess.run([kolsky, scene, '--quiet', '--set', 'Threads=1', '--set', f'Pulse/Amplitude={a}',
                             '--set', f'Output/Folder={folder}'], capture_output=True).returncode
        check(rc == 0, f'direct run {a} exits {rc}')
        with open(os.path.join(folder, 'summary.json')) as f:
            direct.append(flatten(json.load(f)))

    # The sweep.
    ref_folder = os.path.join(work, 'sweep')
    write_sweep(os.path.join(work, 'sweep.prm'), ref_folder, scene, ', '.join(AMPLITUDES))
    start = time.time()
    p = subprocess.run([kolsky, 'sweep', os.path.join(work, 'sweep.prm')], capture_output=True, text=True)
    print(f'sweep of 3 cases, 2 at once: {time.time() - start:.1f} s')
    check(p.returncode == 0, f'sweep exits {p.returncode}: {p.stderr}')
    reference = table(ref_folder)
    check(len(reference['rows']) == 3, 'three rows')
    for row, d, a in zip(reference['rows'], direct, AMPLITUDES):
        check(row['Pulse/Amplitude'] == float(a), f'{row["case"]}: Pulse/Amplitude {row["Pulse/Amplitude"]}')
        check(row['exit_code'] == 0 and row['status'] == 'finished', f'{row["case"]}: not finished')
        numbers = 0
        for key, value in d.items():
            if comparable(key):
                numbers += 1
                check(key in row and same_numbers(row[key], value),
                      f'{row["case"]}: {key} = {row.get(key)} in the table, {value} by hand')
        check(numbers > 10, f'only {numbers} numbers compared')
        with open(os.path.join(ref_folder, row['case'], 'case.json')) as f:
            record = json.load(f)
        check(f'--set Pulse/Amplitude={a}' in record['command'] and '--set Threads=1' in record['command'],
              f'{row["case"]}: command {record["command"]}')
        check(record['values'] == {'Pulse/Amplitude': a}, f'{row["case"]}: values {record["values"]}')
    with open(os.path.join(ref_folder, 'sweep.csv')) as f:
        csv_lines = f.read().splitlines()
    check(len(csv_lines) == 4 and csv_lines[0].startswith('case,Pulse/Amplitude,exit_code,status,reason'),
          f'sweep.csv header {csv_lines[:1]}')
    import h5py
    with h5py.File(os.path.join(ref_folder, 'sweep.h5'), 'r') as f:
        names = [n.decode() if isinstance(n, bytes) else n for n in f['table/columns'][()]]
        check(names == reference['columns'], 'sweep.h5 columns are the JSON columns')
        for key in reference['columns']:
            if key.startswith('gauge') or key == 'Pulse/Amplitude':
                h5_values = list(f['table/' + key][()])
                json_values = [r[key] for r in reference['rows']]
                check(all(same_numbers(float(a), b) for a, b in zip(h5_values, json_values)),
                      f'sweep.h5 {key} {h5_values} against {json_values}')

    # Killed after its first case, then run again.
    killed = os.path.join(work, 'killed')
    write_sweep(os.path.join(work, 'killed.prm'), killed, scene, ', '.join(AMPLITUDES), jobs=1)
    p = subprocess.Popen([kolsky, 'sweep', os.path.join(work, 'killed.prm')], start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    got = wait_for(lambda: case_state(killed, '000') == 'finished' and case_state(killed, '001') == 'running', p)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    check(got, 'the sweep to kill ended before its second case')
    check(not os.path.exists(os.path.join(killed, 'sweep.json')), 'a killed sweep wrote its table')
    first = [n for n in os.listdir(killed) if n.startswith('000')][0]
    kept_mtime = os.path.getmtime(os.path.join(killed, first, 'summary.json'))
    p = subprocess.run([kolsky, 'sweep', os.path.join(work, 'killed.prm')], capture_output=True, text=True)
    check(p.returncode == 0, f'resumed sweep exits {p.returncode}: {p.stderr}')
    check('(1 kept)' in p.stderr, f'the resumed sweep keeps the first case: {p.stderr}')
    check(os.path.getmtime(os.path.join(killed, first, 'summary.json')) == kept_mtime, 'the first case ran again')
    same_table(table(killed), reference, 'killed and resumed')

    # Stopped by SIGTERM: exit 3, no table; run again.
    stopped = os.path.join(work, 'stopped')
    write_sweep(os.path.join(work, 'stopped.prm'), stopped, scene, ', '.join(AMPLITUDES), jobs=1)
    p = subprocess.Popen([kolsky, 'sweep', os.path.join(work, 'stopped.prm')], start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    got = wait_for(lambda: case_state(stopped, '001') == 'running', p)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    check(got, 'the sweep to stop ended before its second case')
    check(p.returncode == 3, f'a stopped sweep exits {p.returncode}: {err}')
    check(not os.path.exists(os.path.join(stopped, 'sweep.json')), 'a stopped sweep wrote its table')
    check(case_state(stopped, '001') == 'running', 'the stopped case is recorded as ended')
    p = subprocess.run([kolsky, 'sweep', os.path.join(work, 'stopped.prm')], capture_output=True, text=True)
    check(p.returncode == 0, f'sweep resumed after SIGTERM exits {p.returncode}: {p.stderr}')
    same_table(table(stopped), reference, 'stopped and resumed')

    # Over two MPI ranks.
    if mpiexec:
        ranks = os.path.join(work, 'mpi')
        write_sweep(os.path.join(work, 'mpi.prm'), ranks, scene, ', '.join(AMPLITUDES), jobs=1)
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1',
                   OMPI_MCA_rmaps_base_oversubscribe='1')
        start = time.time()
        p = subprocess.run([mpiexec, '-n', '2', kolsky, 'sweep', os.path.join(work, 'mpi.prm')],
                           capture_output=True, text=True, env=env)
        print(f'sweep of 3 cases over 2 ranks: {time.time() - start:.1f} s')
        check(p.returncode == 0, f'mpiexec sweep exits {p.returncode}: {p.stderr}')
        check('2 ranks' in p.stderr and 'sweep rank 1:' in p.stderr, f'two ranks ran: {p.stderr}')
        if check(os.path.exists(os.path.join(ranks, 'sweep.json')), 'mpi sweep wrote no table'):
            same_table(table(ranks), reference, 'mpiexec -n 2')
    else:
        check(False, 'no mpiexec to test the MPI sweep with')

    # A case killed by a signal: reported, the others finish.
    failing = os.path.join(work, 'failing')
    write_sweep(os.path.join(work, 'failing.prm'), failing, scene, ', '.join(AMPLITUDES), jobs=1)
    p = subprocess.Popen([kolsky, 'sweep', os.path.join(work, 'failing.prm')], start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    target = {}

    def second_case_running():
        if case_state(failing, '001') != 'running':
            return False
        name = [n for n in os.listdir(failing) if n.startswith('001')][0]
        target['pid'] = case_pid(os.path.join(failing, name))
        return target['pid'] is not None

    got = wait_for(second_case_running, p)
    if check(got, 'no second case to kill'):
        os.kill(target['pid'], signal.SIGKILL)
    _, err = p.communicate(timeout=300)
    check(p.returncode == 4, f'a sweep with a failed case exits {p.returncode}')
    check('case 001' in err and 'killed by signal 9' in err, f'the failed case is reported: {err}')
    rows = table(failing)['rows']
    check([r['status'] for r in rows] == ['finished', 'failed', 'finished'], f'states {[r["status"] for r in rows]}')
    check(rows[1]['exit_code'] == 128 + 9, f'exit code of the killed case {rows[1]["exit_code"]}')
    for i in (0, 2):
        for key, value in direct[i].items():
            if comparable(key):
                check(same_numbers(rows[i].get(key), value), f'failing sweep case {i}: {key}')
    p = subprocess.run([kolsky, 'sweep', os.path.join(work, 'failing.prm')], capture_output=True, text=True)
    check(p.returncode == 0 and '(2 kept)' in p.stderr, f'the failed case reruns: {p.returncode} {p.stderr}')
    same_table(table(failing), reference, 'failed case rerun')

    # Bad input: one line, file:line and entry, nothing run.
    bad = [('unknown', 'Amplitud', '1e6, 2e6', 'Vary/Pulse/Amplitud'),
           ('empty', 'Amplitude', '', 'Vary/Pulse/Amplitude'),
           ('refused', 'Amplitude', '1e6, fast', 'Vary/Pulse/Amplitude = \'fast\'')]
    for label, entry, values, expected in bad:
        folder = os.path.join(work, 'bad-' + label)
        path = os.path.join(work, f'bad-{label}.prm')
        with open(path, 'w') as f:
            f.write(f'set Parameter file = {scene}\nset Folder = {folder}\n'
                    f'subsection Vary\n  subsection Pulse\n    set {entry} = {values}\n  end\nend\n')
        p = subprocess.run([kolsky, 'sweep', path], capture_output=True, text=True)
        lines = p.stderr.strip().splitlines()
        print(f'{label}: {p.stderr.strip()}')
        check(p.returncode == 2, f'{label}: exit {p.returncode}')
        check(len(lines) == 1 and f'bad-{label}.prm:5: ' in lines[0] and expected in lines[0],
              f'{label}: message {lines}')
        ran = [n for n in os.listdir(folder) if n[:1].isdigit()] if os.path.isdir(folder) else []
        check(not ran, f'{label}: cases ran: {ran}')

    if failures:
        print(f'{len(failures)} checks failed')
        return 1
    print('sweep: all checks passed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
