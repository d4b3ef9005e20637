"""Evaluate many designs: on a process pool over all cores (the default), in this
process (``workers=1``), or on a Dask cluster (``scheduler="tcp://host:8786"``).

Results come back in the order of the inputs whichever way they ran, and every
evaluation is deterministic, so a study or an optimisation gives identical numbers
on one core, on a pool or on a cluster.

Inside FreeCAD (``sys.executable`` is FreeCAD, not Python) the pool starts its
workers with the matching Python interpreter (multiprocessing's ``spawn`` method):
forking a running Qt application is unsafe. Plain Python forks (fast start).
"""
import os
import sys
import time
from contextlib import contextmanager, nullcontext

from . import parallel
from .errors import Cancelled, DesignError  # noqa: F401  (Cancelled: callers import it from here too)
from .parallel import cores  # noqa: F401  (studies and the optimiser import it from here)


def _python():
    """The Python interpreter matching this one (for spawned workers), or None."""
    name = f"python{sys.version_info.major}.{sys.version_info.minor}"
    for folder in (os.path.join(sys.base_exec_prefix, "bin"), "/usr/bin", "/usr/local/bin"):
        path = os.path.join(folder, name)
        if os.access(path, os.X_OK):
            return path
    return None


def _in_python():
    return os.path.basename(sys.executable).startswith("python")


@contextmanager
def _no_main_file():
    """Spawned workers re-run the parent's main script unless it has none (inside
    FreeCAD that script is a macro): hide it while workers start."""
    main = sys.modules.get("__main__")
    saved = getattr(main, "__file__", None)
    if saved is not None:
        del main.__file__
    try:
        yield
    finally:
        if saved is not None:
            main.__file__ = saved


def die_with_parent():
    """A pool worker's start (Linux): the kernel sends it SIGTERM when the process that
    started it dies, even by SIGKILL, so that no worker outlives a killed study; and its
    engine runs one thread (:func:`.parallel.single`: the pool is a worker a core)."""
    parallel.single()
    try:
        import ctypes
        import signal as signals

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, int(signals.SIGTERM))  # PR_SET_PDEATHSIG
        signals.signal(signals.SIGTERM, signals.SIG_DFL)
    except (OSError, AttributeError):
        pass


#: the most processes a local pool may start, per core of the machine
MAX_WORKERS_PER_CORE = 4


class Runner:
    """``map(fn, items)`` in order; ``fn`` must be a module-level function (it is
    pickled). Use as a context manager: the pool or the client is closed on exit.

    progress(done, total), when given, is called as results arrive; cancel(), when
    given and returning True, stops the work (raises :class:`Cancelled`).
    """

    def __init__(self, workers=None, scheduler=None):
        most = MAX_WORKERS_PER_CORE * cores()
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                    or not 1 <= workers <= most):
            raise DesignError("workers", f"{workers!r}: allowed an integer from 1 to {most} ({MAX_WORKERS_PER_CORE} "
                              f"per core; default: all {cores()} cores)")
        self.scheduler = scheduler
        self.workers = workers or cores()
        self._pool = self._client = None
        self.kind = "dask" if scheduler else ("serial" if self.workers == 1 else "pool")

    @property
    def parallel(self):
        """Designs this runner evaluates at once: 1 serial, the workers up to the
        cores in a pool, the workers asked for on a Dask cluster."""
        if self.kind == "pool":
            return min(self.workers, cores())
        return 1 if self.kind == "serial" else self.workers

    def describe(self):
        if self.kind == "dask":
            return f"Dask cluster at {self.scheduler}"
        return "1 process" if self.kind == "serial" else f"a pool of {self.workers} processes"

    # ---- lifetime -----------------------------------------------------------------
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None

    # ---- work ---------------------------------------------------------------------
    def map(self, fn, items, progress=None, cancel=None):
        items = list(items)
        if not items:
            return []
        if self.kind == "serial":
            out = []
            for i, item in enumerate(items):
                if cancel and cancel():
                    raise Cancelled()
                out.append(fn(item))
                if progress:
                    progress(i + 1, len(items))
            return out
        if self.kind == "dask":
            return self._map_dask(fn, items, progress, cancel)
        return self._map_pool(fn, items, progress, cancel)

    def _map_pool(self, fn, items, progress, cancel):
        import concurrent.futures as cf
        import multiprocessing

        with nullcontext() if _in_python() else _no_main_file():
            if self._pool is None:
                if _in_python():
                    ctx = multiprocessing.get_context("fork")
                else:
                    ctx = multiprocessing.get_context("spawn")
                    python = _python()
                    if python is None:  # no interpreter to spawn: run here
                        self.kind = "serial"
                        return self.map(fn, items, progress, cancel)
                    ctx.set_executable(python)
                self._pool = cf.ProcessPoolExecutor(max_workers=min(self.workers, 61), mp_context=ctx,
                                                    initializer=die_with_parent)
            futures = {self._pool.submit(fn, item): i for i, item in enumerate(items)}
            return self._collect(futures, cf.FIRST_COMPLETED, cf.wait, len(items), progress, cancel,
                                 lambda fs: [f.cancel() for f in fs])

    def _map_dask(self, fn, items, progress, cancel):
        client = self._connect()
        futures = client.map(fn, items, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        from distributed import wait

        def dask_wait(pending, timeout, return_when):
            try:
                done, rest = wait(list(pending), timeout=timeout, return_when=return_when)
            except Exception:  # distributed raises its TimeoutError when nothing finished
                return set(), pending
            return set(done), set(rest)

        return self._collect({f: index[f.key] for f in futures}, "FIRST_COMPLETED", dask_wait, len(items),
                             progress, cancel, lambda fs: client.cancel(list(fs)))

    @staticmethod
    def _collect(futures, first, wait, total, progress, cancel, stop):
        out = [None] * total
        pending = set(futures)
        while pending:
            if cancel and cancel():
                stop(pending)
                raise Cancelled()
            done, pending = wait(pending, timeout=0.2, return_when=first)
            for f in done:
                out[futures[f]] = f.result()
            if done and progress:
                progress(total - len(pending), total)
        return out

    def _connect(self):
        if self._client is None:
            try:
                from distributed import Client
            except ImportError:
                raise DesignError("scheduler", "Dask is not installed: apt-get install python3-distributed "
                                  "(or pip install distributed)") from None
            try:
                self._client = Client(self.scheduler, timeout=10)
            except (OSError, TimeoutError, ValueError) as exc:
                raise DesignError("scheduler", f"cannot reach the Dask scheduler at {self.scheduler}: {exc}") \
                    from None
            _ship_package(self._client)
        return self._client


def _ship_package(client):
    """Make this package importable on the cluster's workers: where a worker cannot
    import it, upload it (a zip of freecad_harmonic, added to the worker's path)."""
    # the question goes as a builtin (eval) and a string: a function of this package
    # would be sent by reference to its module, which such a worker cannot import
    missing = client.run(eval, LACKS_PACKAGE)
    if not any(missing.values()):
        return
    import shutil
    import tempfile

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with tempfile.TemporaryDirectory() as tmp:
        base = os.path.join(tmp, f"freecad_harmonic_{int(time.time())}")
        path = shutil.make_archive(base, "zip", root, "freecad_harmonic")
        client.upload_file(path)


#: evaluated on each worker: True where this package cannot be imported
LACKS_PACKAGE = "__import__('importlib.util').util.find_spec('freecad_harmonic') is None"
