"""core.parallel: pieces side by side give the results of one after another, in order;
the first failing piece's error in their order; an interrupt of the caller returns at
once, without waiting for the pieces still running."""
import os
import signal
import threading
import time

import pytest

from freecad_harmonic.core import parallel


def test_results_come_in_the_pieces_order_whatever_ends_first():
    def piece(i):
        time.sleep(0.02 * (5 - i))  # the last ends first
        return i * i
    jobs = [lambda i=i: piece(i) for i in range(6)]
    assert parallel.side_by_side(jobs) == [i * i for i in range(6)]
    assert parallel.side_by_side(jobs, most=1) == [i * i for i in range(6)]


def test_the_first_failing_piece_in_order_is_raised():
    def fails(text, wait):
        time.sleep(wait)
        raise ValueError(text)
    jobs = [lambda: 1, lambda: fails("second", 0.1), lambda: fails("third", 0.0)]
    with pytest.raises(ValueError, match="second"):
        parallel.side_by_side(jobs)


@pytest.mark.skipif(parallel.workers(2) < 2, reason="one core: the pieces run in the caller")
def test_an_interrupt_leaves_at_once():
    """SIGINT while the pieces run: KeyboardInterrupt in the caller within a fraction of
    a second, though each piece would take 3 s; the pieces not started never start."""
    started = []

    def slow(i):
        started.append(i)
        time.sleep(3.0)
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        parallel.side_by_side([lambda i=i: slow(i) for i in range(8)])
    assert time.monotonic() - t < 1.5
    time.sleep(3.2)  # the running pieces end; no other starts after the interrupt
    assert len(started) == parallel.workers(8)
