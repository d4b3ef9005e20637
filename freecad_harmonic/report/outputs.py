"""Result folders that are never half-written.

:func:`target` checks an output folder before any computation (one DesignError
naming ``out``). :class:`Staging` gives a fresh hidden folder beside the target;
everything is written there, and only when all of it is complete does the staging
folder take the target's place (the previous folder is moved aside first and removed
after). A failed, interrupted or killed run removes its staging folder, or leaves an
unfinished ``.NAME.partial-*`` beside the target, never inside it: the previous
complete set of results stays as it was.
"""
import os
import shutil
import tempfile

from ..core.errors import DesignError

PARTIAL = ".partial-"


def target(path):
    """The absolute output folder, checked: a folder or nothing yet, under a folder
    that exists and can be written."""
    if not isinstance(path, str) or not path.strip():
        raise DesignError("out", "the output folder name is empty")
    full = os.path.abspath(path)
    if os.path.exists(full) and not os.path.isdir(full):
        raise DesignError("out", f"{path} exists and is not a folder")
    parent = os.path.dirname(full)
    probe = parent
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise DesignError("out", f"{path}: {probe} is a file, not a folder")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise DesignError("out", f"{path}: cannot write in {probe}")
    return full


class Staging:
    """``with Staging(out) as tmp:`` write into ``tmp``; on success it becomes ``out``."""

    def __init__(self, out):
        self.out = target(out)

    def __enter__(self):
        parent = os.path.dirname(self.out)
        os.makedirs(parent, exist_ok=True)
        self.tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(self.out)}{PARTIAL}", dir=parent)
        return self.tmp

    def __exit__(self, kind, value, trace):
        if kind is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return False
        os.chmod(self.tmp, 0o755)
        old = None
        if os.path.isdir(self.out):
            old = tempfile.mkdtemp(prefix=f".{os.path.basename(self.out)}.old-", dir=os.path.dirname(self.out))
            os.rmdir(old)
            os.rename(self.out, old)
        os.rename(self.tmp, self.out)
        if old:
            shutil.rmtree(old, ignore_errors=True)
        return False
