"""Signals during the FreeCAD commands: SIGTERM or SIGINT while `build` recomputes
(FreeCAD swallows exceptions in a feature's execute) ends it with 143 or 130 within a
second or two and keeps the previous results; SIGTERM during `stress` takes Gmsh or
CalculiX with it."""
import hashlib
import os
import signal
import subprocess
import sys
import time

import pytest

from .conftest import freecad

freecad()

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))



def digest(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if os.path.isfile(path):
            with open(path, "rb") as fh:
                out[name] = hashlib.sha256(fh.read()).hexdigest()
    return out


def start(*args):
    return subprocess.Popen([sys.executable, "-m", "freecad_harmonic", *args], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_during_build_ends_it_and_keeps_the_previous_results(tmp_path, sig, code):
    out = tmp_path / "out"
    began = time.monotonic()
    first = subprocess.run([sys.executable, "-m", "freecad_harmonic", "build", "--out", str(out)], cwd=ROOT,
                           capture_output=True, text=True, timeout=600)
    build = time.monotonic() - began  # a whole build of the drive on this machine, at its load now
    assert first.returncode == 0, first.stderr
    before = digest(out)
    proc = start("build", "--flexspline", "--out", str(out))
    time.sleep(3.0)  # inside the drive's recompute
    proc.send_signal(sig)
    sent = time.monotonic()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    # a build left to run would take the longer --flexspline build's rest (some 17 s);
    # ended by the signal, it takes the OCC call the signal lands in (FreeCAD's calls are
    # not interruptible: 0.09 to 1.94 s measured on the quiet machine, 2.09 s beside the
    # chroot's tests) and the process's exit
    assert time.monotonic() - sent < max(3.0, build / 3)
    assert err.strip().splitlines()[-1].endswith("nothing was written") and "Traceback" not in err
    assert digest(out) == before


def test_sigterm_during_stress_takes_its_children(tmp_path, child_pids):
    proc = start("stress", "--mesh", "coarse", "--out", str(tmp_path / "out"))
    children = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not children:  # wait for Gmsh or CalculiX to start
        time.sleep(0.2)
        children = child_pids(proc.pid)
        if proc.poll() is not None:
            pytest.fail("stress ended before its children started: " + proc.stderr.read())
    assert children, "no Gmsh or CalculiX child seen"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    time.sleep(0.5)
    for pid in children:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    assert not (tmp_path / "out").exists()
