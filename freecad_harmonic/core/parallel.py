"""Independent pieces of work side by side in threads.

The engine's heavy steps are numpy on large arrays and scipy's KD-tree queries, which
release the GIL: pieces that need nothing from each other (the sweeps after the nominal
section, the transmission error's groups of wave-generator positions) run faster in
threads on a machine with cores to spare, with the same results bitwise (each piece is
computed as it would be alone). Measured in docs/BENCHMARKS.md (session 23).
"""
import concurrent.futures
import os


def workers(count, most=None):
    """Threads for ``count`` pieces: no more than the pieces, the machine's cores and
    ``most`` (None: no limit of its own)."""
    limit = os.cpu_count() or 1
    if most is not None:
        limit = min(limit, most)
    return max(1, min(count, limit))


def side_by_side(jobs, most=None):
    """The results of the callables ``jobs``, in their order, computed on
    :func:`workers` threads (one after another when that is 1); the first exception
    raised is raised here, after the pieces already running have ended."""
    jobs = list(jobs)
    n = workers(len(jobs), most)
    if n < 2:
        return [job() for job in jobs]
    with concurrent.futures.ThreadPoolExecutor(n) as pool:
        futures = [pool.submit(job) for job in jobs]
        return [f.result() for f in futures]
