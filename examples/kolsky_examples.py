"""What the example studies share: finding the kolsky executable and a
headless pyplot. Each study's run.py puts this folder on sys.path."""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def find_kolsky(given):
    """The executable given, else kolsky on PATH, else the build tree's."""
    candidates = [given] if given else []
    candidates += [shutil.which('kolsky') or '', os.path.join(HERE, '../build/src/kolsky')]
    for c in candidates:
        if c and os.access(c, os.X_OK):
            return c
    sys.exit('run.py: no kolsky executable found; pass --kolsky PATH')


def pyplot():
    """matplotlib.pyplot on the Agg backend, or None (with a message) when
    matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        print('run.py: matplotlib missing, no plot')
        return None
    return plt


# Table 3's bond strengths as printed (the code's defaults), for studies on top
# of the main job, whose strengths are calibrated.
TABLE3_STRENGTHS = ['Minerals/Cohesions=196e6, 142e6, 116e6, 25e6', 'Minerals/Cohesion stds=42e6, 28e6, 22e6, 0',
                    'Minerals/Tensile strengths=105e6, 90e6, 72e6, 12e6',
                    'Minerals/Tensile strength stds=22e6, 18e6, 14e6, 0', 'Intergranular/Cohesion=50e6',
                    'Intergranular/Tensile strength=23e6']


def run_kolsky(kolsky, prm, folder, overrides, threads=0):
    """Runs `kolsky prm` into `folder` with --set overrides; exits with the
    run's output when it fails."""
    command = [kolsky, prm, '--set', 'Output/Folder=' + folder]
    if threads:
        command += ['--set', 'Threads=%d' % threads]
    for o in overrides:
        command += ['--set', o]
    print('run.py:', ' '.join(command), flush=True)
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit('run.py: %s failed (exit %d):\n%s%s' % (' '.join(command), result.returncode, result.stdout,
                                                       result.stderr))
