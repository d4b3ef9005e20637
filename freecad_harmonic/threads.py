"""One thread for the linear algebra.

Every matrix this project solves or multiplies is small (a bearing's balls in contact,
a fit's knots: at most a few hundred rows), where OpenBLAS's threads cost more than
they give, and on a busy machine (a study's workers, two test runs side by side) far
more: a 30 x 30 ``numpy.linalg.solve`` took 8.8 ms with OpenBLAS's threads while
another two processes ran, against 0.009 ms on one thread (docs/BENCHMARKS.md).

:func:`single_threaded` sets VARIABLES to 1 where the user has not set them. The BLAS
reads them once, when numpy is first imported, so the package calls it before it
imports anything else. Where numpy came first (FreeCAD's own start-up may import it),
threadpoolctl (Debian's python3-threadpoolctl), when installed, limits the BLAS that
is already loaded; without it that process keeps the BLAS's own thread count.
"""
import os
import sys

#: the BLAS thread counts numpy's builds read (OpenBLAS, MKL, BLIS)
VARIABLES = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS")

_limits = []  # the threadpoolctl limit in force (kept: dropping it would not undo it, but keeps it findable)


def single_threaded():
    """Set the BLAS to one thread for this process and the programs it starts, unless
    the user chose a count (any of VARIABLES set); returns how: "environment" (numpy
    not yet imported), "threadpoolctl", "user" or "unchanged" (numpy loaded first and
    no threadpoolctl)."""
    if any(name in os.environ for name in VARIABLES):
        return "user"
    for name in VARIABLES:
        os.environ[name] = "1"
    if "numpy" not in sys.modules:
        return "environment"
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return "unchanged"
    _limits.append(threadpool_limits(limits=1, user_api="blas"))
    return "threadpoolctl"
