"""core.parallel: pieces side by side give the results of one after another, in order;
the first failing piece's error in their order; an interrupt of the caller returns at
once, without waiting for the pieces still running."""
import os
import signal
import threading
import time

import pytest

from freecad_harmonic.core import parallel


@pytest.fixture
def two_cores(monkeypatch):
    """Two spare cores whatever the machine's load (the threads' path under test)."""
    monkeypatch.setattr(parallel, "spare_cores", lambda: 2)


def test_results_come_in_the_pieces_order_whatever_ends_first(two_cores):
    def piece(i):
        time.sleep(0.02 * (5 - i))  # the last ends first
        return i * i
    jobs = [lambda i=i: piece(i) for i in range(6)]
    assert parallel.side_by_side(jobs) == [i * i for i in range(6)]
    assert parallel.side_by_side(jobs, most=1) == [i * i for i in range(6)]


def test_the_first_failing_piece_in_order_is_raised(two_cores):
    def fails(text, wait):
        time.sleep(wait)
        raise ValueError(text)
    jobs = [lambda: 1, lambda: fails("second", 0.1), lambda: fails("third", 0.0)]
    with pytest.raises(ValueError, match="second"):
        parallel.side_by_side(jobs)


def test_an_interrupt_leaves_at_once(two_cores):
    """SIGINT while the pieces run: KeyboardInterrupt in the caller within a fraction of
    a second, though each piece would take 3 s; the pieces not started never start."""
    started = []

    def slow(i):
        started.append(i)
        time.sleep(3.0)
    # Python's own SIGINT handler and an open mask, whatever the tests before left
    handler = signal.signal(signal.SIGINT, signal.default_int_handler)
    mask = signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])
    try:
        timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        t = time.monotonic()
        with pytest.raises(KeyboardInterrupt):
            parallel.side_by_side([lambda i=i: slow(i) for i in range(8)])
        assert time.monotonic() - t < 1.5
    finally:
        signal.signal(signal.SIGINT, handler)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    time.sleep(3.2)  # the running pieces end; no other starts after the interrupt
    assert len(started) == 2


def test_busy_cores_and_pool_workers_take_one_thread(monkeypatch):
    """The cores' load leaves no spare core: one thread; a pool worker (single) one."""
    import os
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1})
    monkeypatch.setattr(os, "getloadavg", lambda: (2.0, 2.0, 2.0))
    assert parallel.spare_cores() == 1 and parallel.workers(5) == 1
    monkeypatch.setattr(os, "getloadavg", lambda: (0.2, 0.5, 0.5))
    assert parallel.spare_cores() == 2 and parallel.workers(5) == 2 and parallel.workers(5, most=1) == 1
    monkeypatch.setattr(parallel, "MOST", None)
    parallel.single()
    assert parallel.workers(5) == 1
