"""The differential evolution (core.evolution): it finds what a brute-force grid
finds, keeps the start design as given, stops when asked, and its draws come from
numpy's frozen RandomState stream alone (no other generator is touched), so a seed is
the same designs on every numpy and scipy."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from freecad_harmonic.core import evolution


def batch(f, log=None):
    def evaluate(xs):
        if log is not None:
            log.append([tuple(x) for x in xs])
        return [f(np.asarray(x)) for x in xs]
    return evaluate


#: the ripple's amplitude in test_it_finds_the_minimum_a_brute_force_grid_finds
RIPPLE = 0.03


@settings(max_examples=25, deadline=None)
@given(st.floats(-2, 2), st.floats(-2, 2), st.integers(0, 10_000))
def test_it_finds_the_minimum_a_brute_force_grid_finds(cx, cy, seed):
    """A rippled bowl with its lowest point anywhere in the box: the evolution's best
    within 1e-3 of the best of a 401 x 401 grid (spacing 0.0125: the grid's own error
    is below 1e-3 there), and never worse than the start. The ripple leaves the bowl
    convex (f_xx = 2 + 50 RIPPLE cos 10x > 0), so it has one minimum, which is what
    the evolution owes; a ripple of 0.05 makes local minima, and one held it 1.2e-3
    above the grid's best (cx 0.311, cy 0, seed 7008)."""
    def f(x):
        return (x[0] - cx) ** 2 + 2 * (x[1] - cy) ** 2 + RIPPLE * np.sin(5 * x[0]) ** 2

    g = np.linspace(-2.5, 2.5, 401)
    gx, gy = np.meshgrid(g, g)
    brute = ((gx - cx) ** 2 + 2 * (gy - cy) ** 2 + RIPPLE * np.sin(5 * gx) ** 2).min()
    x0 = [2.4, -2.4]
    x, value, done = evolution.evolve(batch(f), [(-2.5, 2.5), (-2.5, 2.5)], x0, seed=seed, popsize=10, maxiter=40)
    assert done == 40
    assert value == pytest.approx(f(np.asarray(x)))
    assert value <= brute + 1e-3 and value <= f(np.asarray(x0))


def test_the_start_is_evaluated_as_given_and_the_batches_are_generations():
    log = []
    x0 = [0.1 + 1e-17, 0.7]  # exactly this, not a round trip through the unit cube
    evolution.evolve(batch(lambda x: float(np.sum(x ** 2)), log), [(0.0, 0.3), (0.5, 2.0)], x0, popsize=4,
                     maxiter=3)
    assert len(log) == 4 and all(len(b) == 8 for b in log)  # the first population, then 3 generations
    assert log[0][0] == tuple(x0)
    pts = np.array([p for b in log for p in b])
    assert (pts >= [0.0, 0.5]).all() and (pts <= [0.3, 2.0]).all()
    first = np.array(log[0][1:])  # a Latin hypercube: one point in each eighth of each coordinate
    for j, (lo, hi) in enumerate([(0.0, 0.3), (0.5, 2.0)]):
        strata = np.floor((np.array(log[0])[:, j] - lo) / (hi - lo) * 8).astype(int)
        assert len(set(strata[1:])) == len(first)


def test_a_seed_is_its_designs_and_only_randomstate_draws(monkeypatch):
    """The same seed twice: the same batches; another seed: others. The global
    generators are untouched (their next draws unchanged), so nothing but the seeded
    RandomState decides."""
    def f(x):
        return float((x[0] - 0.3) ** 2 + np.cos(3 * x[1]))

    runs = []
    for seed in (5, 5, 6):
        log = []
        np.random.seed(123)
        evolution.evolve(batch(f, log), [(0, 1), (0, 2)], [0.5, 0.5], seed=seed, popsize=5, maxiter=4)
        runs.append((log, np.random.random_sample()))
    assert runs[0][0] == runs[1][0] and runs[0][0] != runs[2][0]
    np.random.seed(123)
    assert runs[0][1] == runs[2][1] == np.random.random_sample()


def test_a_callback_stops_it():
    calls = []
    _, _, done = evolution.evolve(batch(lambda x: float(x[0])), [(0, 1)], [0.5], popsize=5, maxiter=10,
                                  callback=lambda: calls.append(1) or len(calls) >= 3)
    assert done == 2 and len(calls) == 3
