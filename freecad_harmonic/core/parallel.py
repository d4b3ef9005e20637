"""Independent pieces of work side by side in threads.

The engine's heavy steps are numpy on large arrays and scipy's KD-tree queries, which
release the GIL: pieces that need nothing from each other (the sweeps after the nominal
section, the coned sections' profile search, the transmission error's groups of
wave-generator positions) run faster in threads on a machine with cores to spare, with
the same results bitwise (each piece is computed as it would be alone). Measured in
docs/BENCHMARKS.md (session 23).

The threads are daemons and the caller waits on them only while nothing goes wrong:
an interrupt (Ctrl-C, SIGTERM's handler) or an error in the calling thread leaves at
once, the threads start no further piece, and the process's exit does not wait for the
piece they are in (a pool's workers would be joined at exit). The threads block
SIGINT and SIGTERM, so that the kernel gives them to the calling thread, and the caller
wakes every WAKE s while it waits, so that a signal is handled at once wherever it
landed.
"""
import os
import signal
import threading

#: the signals the threads leave to the calling thread
HELD = (signal.SIGINT, signal.SIGTERM)
#: how often (s) the caller wakes while it waits for the threads
WAKE = 0.05
#: the most threads any piece of work takes in this process (None: the spare cores);
#: a study's pool workers are one design a core already and set it to 1 (:func:`single`)
MOST = None


def single():
    """From now on this process runs its pieces one after another (a pool worker)."""
    global MOST
    MOST = 1


def cores():
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def spare_cores():
    """The cores this process may use that other work is not using: its cores less the
    load average of the last minute, at least one (the cores are busy when two test
    runs, or a study's workers, already fill them; threads then only contend)."""
    mine = cores()
    try:
        busy = os.getloadavg()[0]
    except (AttributeError, OSError):
        busy = 0.0
    return max(1, min(mine, int(mine - busy + 1)))  # this process's own share counts as spare


def workers(count, most=None):
    """Threads for ``count`` pieces: no more than the pieces, the spare cores
    (:func:`spare_cores`), MOST and ``most`` (None: no limit of its own)."""
    limit = spare_cores()
    for cap in (MOST, most):
        if cap is not None:
            limit = min(limit, cap)
    return max(1, min(count, limit))


def side_by_side(jobs, most=None):
    """The results of the callables ``jobs``, in their order, computed on
    :func:`workers` threads (one after another in this thread when that is 1); the
    exception of the first piece, in their order, that raised one is raised here once
    every piece has ended."""
    jobs = list(jobs)
    n = workers(len(jobs), most)
    if n < 2:
        return [job() for job in jobs]
    results, errors = [None] * len(jobs), [None] * len(jobs)
    queue = iter(range(len(jobs)))
    lock = threading.Lock()
    stop = threading.Event()

    def work():
        if hasattr(signal, "pthread_sigmask"):  # the process's SIGINT and SIGTERM go to the caller's thread
            signal.pthread_sigmask(signal.SIG_BLOCK, HELD)
        while not stop.is_set():
            with lock:
                i = next(queue, None)
            if i is None:
                return
            try:
                results[i] = jobs[i]()
            except BaseException as exc:  # handed to the caller, in the pieces' order
                errors[i] = exc

    threads = [threading.Thread(target=work, daemon=True, name=f"freecad-harmonic-{k}") for k in range(n)]
    try:
        for t in threads:
            t.start()
        for t in threads:
            while t.is_alive():
                t.join(WAKE)  # a signal handled within WAKE s, whichever thread the kernel gave it to
    finally:
        stop.set()  # on an interrupt here: no piece after the running ones
    for exc in errors:
        if exc is not None:
            raise exc
    return results
