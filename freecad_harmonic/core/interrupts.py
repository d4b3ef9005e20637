"""Ctrl-C and SIGTERM that reach the program while FreeCAD runs its code.

FreeCAD catches the exceptions a feature's ``execute`` raises (KeyboardInterrupt and
SystemExit among them) and carries on, so a signal that lands during a recompute
would be lost: the command line's handlers (:func:`handler`) therefore also record
the signal here, and the long FreeCAD steps call :func:`check` after each recompute,
which raises it again (KeyboardInterrupt for SIGINT: exit 130; SystemExit(143) for
SIGTERM).
"""
import signal

_pending = []


def record(signum):
    """Remember that ``signum`` arrived."""
    _pending.append(signum)


def handler(signum, frame):
    """A signal handler: record the signal, then raise it as Python would."""
    record(signum)
    raise_for(signum)


def raise_for(signum):
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise SystemExit(128 + signum)


def check():
    """Raise the first recorded signal (see the module docstring), if any."""
    if _pending:
        raise_for(_pending[0])
