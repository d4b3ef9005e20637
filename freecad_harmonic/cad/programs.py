"""External programs (Gmsh, CalculiX) run under control: in their own process group,
under a time limit, killed with their children when the limit passes, a signal
arrives (also one FreeCAD swallowed, :mod:`..core.interrupts`) or ``poll`` raises
(a GUI's Cancel). No FreeCAD needed.
"""
import os
import signal
import subprocess
import time

from ..core import interrupts
from ..core.errors import DesignError


def kill_group(proc):
    """Kill a program started in its own session, with its children."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def run(command, cwd, what, parameter, limit, poll=None, threads=None, hint="", env=None):
    """Run ``command`` in ``cwd`` with its output in ``cwd/what.log``, calling ``poll()``
    every 0.1 s; returns the output. Past ``limit`` seconds, or on a failing exit, one
    DesignError naming ``parameter`` (the program's last line; ``hint`` after a
    timeout). ``threads``: OMP_NUM_THREADS (default: every core); ``env``: more variables."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads or os.cpu_count() or 1), **(env or {}))
    path = os.path.join(cwd, f"{what}.log")
    with open(path, "w") as log:
        # its own process group, so that a kill takes its children (ccx's solver threads, gmsh's) too
        proc = subprocess.Popen(command, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)
        start = time.monotonic()
        try:
            while proc.poll() is None:
                if poll is not None:
                    poll()
                interrupts.check()
                if time.monotonic() - start > limit:
                    raise DesignError(parameter, f"{what} ran past its time limit of {limit:.0f} s and was stopped"
                                      + (f" ({hint})" if hint else ""))
                time.sleep(0.1)
        except BaseException:
            kill_group(proc)
            raise
    with open(path) as log:
        text = log.read()
    if proc.returncode:
        last = [line for line in text.splitlines() if line.strip()][-1:] or ["(no output)"]
        raise DesignError(parameter, f"{what} failed (exit {proc.returncode}): {last[0].strip()}")
    return text
