"""What the tests that stop a running scene share: starting it with fast
flushes and waiting until its run.h5 shows what the test waits for."""
import os
import shutil
import subprocess
import time

# The writer holds HDF5's file lock; a reader watching a live file must not
# ask for one (HDF5 reads this when the library starts, so before h5py loads).
os.environ['HDF5_USE_FILE_LOCKING'] = 'FALSE'


def start_and_wait(kolsky, prm, workdir, ready, timeout=300):
    """Runs `kolsky prm` into WORKDIR/results, flushing run.h5 every 0.2 s,
    until ready(path of run.h5) is true. Returns (process, results folder,
    run.h5 path), or None (with the run's output printed) when the run ended
    first."""
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    folder = os.path.join(workdir, 'results')
    run = subprocess.Popen([kolsky, prm, '--set', 'Output/Folder=' + folder, '--set', 'Output/Flush interval=0.2'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    h5 = os.path.join(folder, 'run.h5')
    deadline = time.time() + timeout
    while time.time() < deadline and run.poll() is None and not ready(h5):
        time.sleep(0.1)
    if run.poll() is not None:
        print(run.stdout.read().decode())
        return None
    return run, folder, h5
