"""The BLAS on one thread (freecad_harmonic.threads): set before numpy loads, limited
after it where numpy came first, and left alone where the user chose a count. Each case
is a fresh interpreter; threadpoolctl reads the loaded BLAS's own thread count."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
pytest.importorskip("threadpoolctl", reason="python3-threadpoolctl is not installed")

PROBE = """
import json, sys
{first}
import freecad_harmonic, numpy
from threadpoolctl import threadpool_info
blas = [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]
print(json.dumps([freecad_harmonic.BLAS_THREADS, blas]))
"""


def _probe(first="", **env):
    clean = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    proc = subprocess.run([sys.executable, "-c", PROBE.format(first=first)], cwd=ROOT, capture_output=True,
                          text=True, env=dict(clean, **env), timeout=120)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.splitlines()[-1])


def _numpy_alone():
    """The most threads numpy's BLAS takes on its own here (0: a BLAS threadpoolctl does
    not see, such as the reference BLAS)."""
    clean = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    proc = subprocess.run([sys.executable, "-c", "import numpy; from threadpoolctl import threadpool_info; "
                           "print(max([p['num_threads'] for p in threadpool_info() if p['user_api'] == 'blas'] "
                           "or [0]))"], capture_output=True, text=True, env=clean, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return int(proc.stdout)


def test_the_blas_runs_on_one_thread_however_numpy_was_loaded():
    if _numpy_alone() < 2:  # the reference BLAS (Debian 13's default) or one core
        pytest.skip("numpy's BLAS here runs on one thread anyway")
    how, threads = _probe()
    assert how == "environment" and threads and set(threads) == {1}
    how, threads = _probe("import numpy")  # numpy first, as inside FreeCAD
    assert how == "threadpoolctl" and set(threads) == {1}


def test_a_count_the_user_chose_is_kept():
    how, threads = _probe(OPENBLAS_NUM_THREADS="2")
    assert how == "user"
    if _numpy_alone() >= 2:
        assert set(threads) == {2}
