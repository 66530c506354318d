"""What the example studies share: finding the kolsky executable and a
headless pyplot. Each study's run.py puts this folder on sys.path."""
import os
import shutil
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
