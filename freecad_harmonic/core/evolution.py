"""Differential evolution that gives the same designs for the same seed on every
machine: Storn and Price's DE/best/1/bin (R. Storn, K. Price, "Differential evolution:
a simple and efficient heuristic for global optimization over continuous spaces",
J. Global Optimization 11, 1997), the strategy and settings of scipy's
``differential_evolution`` defaults, with deferred updating.

Why not scipy's: its random draws changed between releases (measured: the same seed,
initial population and objective gave different designs from the first generation on
under scipy 1.10, Debian 12's FreeCAD 0.20, and 1.15, Debian 13's FreeCAD 1.0; the
optimiser then found 53.05 and 49.44 tooth pairs). Here every draw comes from
``numpy.random.RandomState(seed)``, whose stream NumPy keeps fixed across releases,
through its ``random_sample`` only.

Each generation, in the unit cube of the bounds (members u_i, the best u_b):

    mutant  v_i = u_b + F (u_r1 - u_r2),     r1 != r2 != i drawn from the population
    trial   t_ij = v_ij where rand_ij < CR or j = j_i (one coordinate from the mutant)
    a coordinate outside [0, 1] is drawn anew, uniform in [0, 1]

F is drawn once per generation, uniform in DITHER (dithering); the trials of a
generation are evaluated together (one batch: the runner's pool evaluates them side by
side), then each replaces its member when it is no worse. The first population is a
Latin hypercube (each coordinate's strata shuffled), its first member ``x0``.
"""
import numpy as np

#: scipy's defaults: the mutation factor's range (dithered per generation) and the
#: crossover probability
DITHER = (0.5, 1.0)
CROSSOVER = 0.7


def latin_hypercube(rng, count, n):
    """``count`` points in the unit cube [0, 1)^n, one in each of ``count`` strata of
    every coordinate (the strata's order shuffled per coordinate)."""
    out = np.empty((count, n))
    for j in range(n):
        order = np.argsort(rng.random_sample(count), kind="stable")  # a permutation from uniform draws
        out[:, j] = (order + rng.random_sample(count)) / count
    return out


def _two_others(rng, count, i):
    """Two distinct member indices, neither i."""
    others = [k for k in range(count) if k != i]
    a = others[int(rng.random_sample() * len(others))]
    others.remove(a)
    return a, others[int(rng.random_sample() * len(others))]


def evolve(evaluate, bounds, x0, seed=1, popsize=10, maxiter=20, callback=None):
    """Minimise over ``bounds`` [(lo, hi)] with a population of popsize x n members
    for ``maxiter`` generations; ``evaluate(xs)`` returns the objectives of a batch of
    points (lists of floats in the bounds' units). ``callback()`` after the first
    population and every generation; True stops. Returns (best x, best objective,
    generations done)."""
    rng = np.random.RandomState(seed)
    lo, hi = np.asarray(bounds, dtype=float).T
    n = len(lo)
    count = max(popsize * n, 5)

    def scaled(u):
        return lo + u * (hi - lo)

    pop = latin_hypercube(rng, count, n)
    pop[0] = (np.asarray(x0, dtype=float) - lo) / (hi - lo)
    real = scaled(pop)
    real[0] = np.asarray(x0, dtype=float)  # the start design exactly as given
    energy = np.asarray(evaluate([list(x) for x in real]), dtype=float)
    done = 0
    stop = callback is not None and callback()
    while not stop and done < maxiter:
        best = int(np.argmin(energy))
        f = DITHER[0] + rng.random_sample() * (DITHER[1] - DITHER[0])
        trials = np.empty_like(pop)
        for i in range(count):
            r1, r2 = _two_others(rng, count, i)
            mutant = pop[best] + f * (pop[r1] - pop[r2])
            cross = rng.random_sample(n) < CROSSOVER
            cross[int(rng.random_sample() * n)] = True
            trial = np.where(cross, mutant, pop[i])
            out = (trial < 0) | (trial > 1)
            trial[out] = rng.random_sample(int(out.sum()))
            trials[i] = trial
        points = scaled(trials)
        scores = np.asarray(evaluate([list(x) for x in points]), dtype=float)
        better = scores <= energy
        pop[better], real[better], energy[better] = trials[better], points[better], scores[better]
        done += 1
        stop = callback is not None and callback()
    best = int(np.argmin(energy))
    return [float(v) for v in real[best]], float(energy[best]), done
