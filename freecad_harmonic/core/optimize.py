"""The tooth optimiser: the design that best meets a goal under constraints.

Variables: any subset of the study keys (:func:`.study.keys`): the tooth form's
parameters (``tooth.r1``, ...), ``omega_star``, ``neutral_offset``, ... each within
bounds (default :func:`default_bounds`). Goals (one figure of :mod:`.figures`):

- ``pairs``: most tooth pairs in contact (the weaker flank's, both waves);
- ``range``: widest contact range (deg of wave-generator angle);
- ``depth``: deepest mesh (meshing depth, mm);
- ``gap``: smallest largest meshing-out gap (mm);
- ``rated``: largest rated torque (N m, :mod:`.ratings`: ratcheting, buckling,
  fatigue and contact pressure, the smallest);
- ``stiffness``: stiffest mesh (N m/rad, the secant between 9 and 30 N m).

Constraints (a design that breaks one is never preferred to one that keeps all):
true minimum clearance >= ``min_clearance`` mm (default: the design's backlash),
tip clearance at the minor axis >= ``tip_clearance`` m (default: the verdict's
``tip_clearance_min``), meshing depth >= ``depth`` m (default: the verdict's
``depth_min`` h, h the tooth height), and when asked ratcheting torque >=
``min_ratcheting`` N m and rated torque >= ``min_rated`` N m. Designs the engine
refuses are worst.

Method: differential evolution (:mod:`.evolution`: DE/best/1/bin with scipy's
defaults, every draw from one seeded stream, so that a seed gives the same designs
with every numpy and scipy; deferred updating, so that the result does not depend on
how many processes evaluate a generation; the starting design is a member of the
first population), then a bounded Nelder-Mead polish of the best (scipy). The objective is

    J = -goal (or +gap) for a feasible design,
    J = PENALTY (1 + sum of the constraint violations in m) otherwise,
    J = 2 PENALTY for a refused design.

Every generation is evaluated by a :class:`~.runner.Runner` (all cores, or Dask).
"""
import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import evolution, ratings, study
from . import verdict as verdicts
from .design import OMEGA_WINDOW
from .errors import DesignError
from .runner import Cancelled, Runner, cores

GOALS = {
    # name: (figure, sign (+1 maximise), unit, words)
    "pairs": ("teeth_in_contact", 1.0, "pairs", "most tooth pairs in contact"),
    "range": ("contact_width_deg", 1.0, "deg", "widest contact range"),
    "depth": ("meshing_depth", 1.0, "mm", "deepest mesh"),
    "gap": ("max_meshing_out_gap", -1.0, "mm", "smallest meshing-out gap"),
    "rated": ("rated_torque_Nm", 1.0, "N m", "largest rated torque"),
    "stiffness": ("stiffness_Nm_per_rad", 1.0, "N m/rad", "stiffest mesh (K2, 9 to 30 N m)"),
}
#: the goals' figures in words (the study's column heads, and the two load figures)
FIGURE_WORDS = {**{key: head for key, head, *_ in study.COLUMNS},
                "rated_torque_Nm": "rated torque", "stiffness_Nm_per_rad": "mesh stiffness K2"}
PENALTY = 1e6
#: differential-evolution defaults: population = POPSIZE x variables, generations
POPSIZE = 10
MAXITER = 20
SEED = 1
#: the polish's evaluations per variable
POLISH_PER_VARIABLE = 15
#: the candidates table holds this many best distinct designs
CANDIDATES = 10


def default_bounds(design, key):
    """Bounds of a variable: omega* over the recommended window, the neutral offset
    from 0 to 3 m (and below r_F / 2), a tooth parameter v within
    v -+ max(|v| / 2, 0.25) in its own units, all inside the parameter's range."""
    spec = study._spec(design, key)
    if key == "omega_star":
        return OMEGA_WINDOW
    if key == "neutral_offset":
        return 0.0, min(3.0 * design.module, 0.49 * design.r_f)
    value = study.value_of(design, key)
    half = max(abs(value) / 2, 0.25)
    lo, hi = value - half, value + half
    if spec.low is not None:
        lo = max(lo, spec.low + (1e-9 if spec.low_open else 0.0))
    if spec.high is not None:
        hi = min(hi, spec.high)
    return float(lo), float(hi)


@dataclass
class Problem:
    """What to optimise: the base design, variables with bounds, goal, constraints."""
    design: object
    variables: list                      # [(key, lo, hi)]
    goal: str = "pairs"
    min_clearance: float = None          # mm
    tip_clearance: float = None          # multiples of m
    depth: float = None                  # multiples of m
    limits: dict = field(default_factory=dict)
    min_ratcheting: float = None         # N m
    min_rated: float = None              # N m

    def __post_init__(self):
        if self.goal not in GOALS:
            raise DesignError("goal", f"{self.goal!r}: one of " + ", ".join(GOALS))
        if not self.variables:
            raise DesignError("variables", "choose at least one variable: " + ", ".join(study.keys(self.design)))
        seen, out = set(), []
        for item in self.variables:
            key, lo, hi = item if len(item) == 3 else (item[0], None, None)
            spec = study._spec(self.design, key)
            if key in seen:
                raise DesignError("variables", f"{key} is given twice")
            if spec.kind is int:
                raise DesignError(key, "integer parameters cannot be optimised (study them with sweep)")
            if spec.choices:
                raise DesignError(key, "a choice cannot be optimised: give it in the design and optimise each one "
                                  "(or compare them with sweep)")
            seen.add(key)
            if lo is None or hi is None:
                dlo, dhi = default_bounds(self.design, key)
                lo, hi = dlo if lo is None else lo, dhi if hi is None else hi
            lo, hi = float(lo), float(hi)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise DesignError(key, f"bounds {lo:g}..{hi:g}: the lower bound must be below the upper")
            for v in (lo, hi):
                spec.check(v)  # inside the parameter's own range
            out.append((key, lo, hi))
        self.variables = out
        for name in ("min_ratcheting", "min_rated"):
            value = getattr(self, name)
            if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise DesignError(name, f"{value!r}: allowed a torque > 0 N m")
        self.limits = verdicts.thresholds(self.limits)
        if self.min_clearance is None:
            self.min_clearance = self.design.backlash + self.limits["min_clearance"] * self.design.module
        if self.tip_clearance is None:
            self.tip_clearance = self.limits["tip_clearance_min"]

    @property
    def keys(self):
        return [v[0] for v in self.variables]

    @property
    def bounds(self):
        return [(v[1], v[2]) for v in self.variables]

    def start(self):
        """The base design's values, clipped into the bounds."""
        vals = [study.value_of(self.design, k) for k in self.keys]
        return np.clip(vals, [b[0] for b in self.bounds], [b[1] for b in self.bounds])

    def design_dict(self, x):
        data = self.design.to_dict()
        for key, value in zip(self.keys, x):
            data = study.vary(data, key, float(value))
        return data

    def violations(self, row):
        """Constraint violations of an accepted row, in multiples of m (0: kept)."""
        f, m = row["figures"], self.design.module
        # default: the verdict's jumping threshold, depth_min h (h the tooth height)
        depth = self.depth * m if self.depth is not None else self.limits["depth_min"] * f["flexspline_tooth_height"]
        out = {"min_clearance": max(self.min_clearance - f["min_clearance"], 0.0) / m,
               "tip_clearance": max(self.tip_clearance * m - f["tip_clearance_minor"], 0.0) / m,
               "depth": max(depth - f["meshing_depth"], 0.0) / m}
        # torque constraints: the shortfall as a share of the torque asked (None: never limited)
        for name, key in (("min_ratcheting", "ratcheting_torque_Nm"), ("min_rated", "rated_torque_Nm")):
            need = getattr(self, name)
            if need is not None:
                have = f.get(key)
                out[name] = 0.0 if have is None else max(need - have, 0.0) / need
        return out

    def goal_value(self, row):
        """The goal's figure of a row, or None for a refused design; tooth pairs and
        meshing depth are the worst over the omega* band (the wave generator's
        tolerance) when the row has it."""
        if not row["figures"]:
            return None
        key, sign = GOALS[self.goal][:2]
        value = row["figures"][key]
        if value is None:  # a rated torque no limit reaches below ratings.CEILING, or no stiffness
            return ratings.CEILING / 1e3 if self.goal == "rated" else 0.0
        band = row["figures"].get(f"band_{key}")
        if band is not None:
            value = min(value, band) if sign > 0 else max(value, band)
        return value

    def objective(self, row):
        if row["figures"] is None:
            return 2 * PENALTY
        excess = sum(self.violations(row).values())
        if excess > 0:
            return PENALTY * (1 + excess)
        return -GOALS[self.goal][1] * self.goal_value(row)


@dataclass
class Optimum:
    problem: Problem
    best: dict             # design dict, ready for envelope / build
    best_row: dict         # its study row (figures, verdict, findings)
    start_row: dict        # the base design's row
    candidates: list       # [(x, objective, row)], best first, distinct
    history: list          # per generation: (evaluations, best objective, best goal value or None)
    evaluations: int
    seconds: float
    status: str            # converged / generations done / cancelled
    evaluated: list = field(default_factory=list)  # each design run, in order: (goal value or None, objective)

    def goal_value(self, row):
        return self.problem.goal_value(row)


def designs(problem, popsize=POPSIZE, maxiter=MAXITER, polish=True):
    """The most designs an optimisation evaluates: popsize x n x (maxiter + 1) and the
    polish's POLISH_PER_VARIABLE x n (n variables)."""
    n = len(problem.variables)
    return popsize * n * (maxiter + 1) + (POLISH_PER_VARIABLE * n if polish else 0)


def optimize(problem, runner=None, progress=None, cancel=None, popsize=POPSIZE, maxiter=MAXITER, seed=SEED,
             polish=True, budget=None):
    """Optimise ``problem`` (a :class:`Problem`); returns an :class:`Optimum`.

    progress(fraction, message) after every batch, the message with the time left;
    cancel() returning True stops at the next batch and returns the best so far; with
    ``budget`` (s) the run is first estimated from its start design
    (:func:`.study.check_budget`) and refused beyond it.
    """
    from scipy.optimize import minimize

    n = len(problem.variables)
    total = designs(problem, popsize, maxiter, polish)
    x0 = problem.start()
    start_key = tuple(float(v) for v in x0)
    timed = None
    if budget is not None:
        timed = study.check_budget(problem.design_dict(x0), problem.limits, total,
                                   runner.parallel if runner else cores(), budget)
    seen = {}  # x tuple -> (objective, row)
    history, evaluated = [], []
    clock = time.perf_counter()
    state = {"evals": 0, "stopped": None, "phase": "evolution", "marks": []}
    polish_n = POLISH_PER_VARIABLE * n if polish else 0
    if timed:  # the start design was run to time it: counted once, never run again
        seen[start_key] = (problem.objective(timed[2]), timed[2])
        state["evals"] = 1
    own = runner is None
    runner = runner or Runner()

    def evaluate(xs):
        xs = [tuple(float(v) for v in x) for x in xs]
        todo = [x for x in dict.fromkeys(xs) if x not in seen]
        tasks = [(problem.design_dict(x), problem.limits, False) for x in todo]

        def step(done, count):
            if progress:
                k = state["evals"] + done
                elapsed = time.perf_counter() - clock
                progress(min(k / total, 1.0), f"{k} designs evaluated, {time_left(k, elapsed)}")

        rows = runner.map(study.evaluate, tasks, step, cancel)
        for x, row in zip(todo, rows):
            seen[x] = (problem.objective(row), row)
            evaluated.append((problem.goal_value(row), seen[x][0]))
        state["evals"] += len(todo)
        return [seen[x][0] for x in xs]

    def time_left(k, elapsed):
        """The time left at the recent pace (the last few batches, not the mean since the
        start): the evolution's designs run side by side on the pool (it runs all its
        generations: tol 0), the polish's one after another (each then takes the pool's
        width times as long; the polish may stop early, so its figure is a bound)."""
        marks = state["marks"]
        marks.append((elapsed, k))
        del marks[:-8]
        t0, k0 = marks[0]
        pace = (elapsed - t0) / (k - k0) if k > k0 else elapsed / max(k, 1)  # s per design
        if state["phase"] == "polish":  # Nelder-Mead may stop before its last design: a bound
            return f"at most about {max(total - k, 0) * pace:.0f} s left (polishing the best)"
        return f"about {max(total - polish_n - k, 0) * pace + polish_n * pace * runner.parallel:.0f} s left"

    def generation(xk, convergence=None):
        best = min(seen.values(), key=lambda v: v[0])
        history.append((state["evals"], best[0], problem.goal_value(best[1])))
        if cancel and cancel():
            state["stopped"] = "cancelled"
            return True
        return False

    try:
        try:
            x, _, generations = evolution.evolve(evaluate, problem.bounds, x0, seed, popsize, maxiter,
                                                 callback=lambda: generation(None))
            status = state["stopped"] or f"{generations} generations done"
            best_x = tuple(x)
        except Cancelled:
            status, best_x = "cancelled", None
        if polish and status != "cancelled" and seen[best_x][0] < PENALTY:
            state["phase"], state["marks"] = "polish", []
            try:
                minimize(lambda x: evaluate([np.clip(x, *np.array(problem.bounds).T)])[0], np.array(best_x),
                         method="Nelder-Mead", bounds=problem.bounds,
                         options={"maxfev": POLISH_PER_VARIABLE * n, "xatol": 1e-4, "fatol": 1e-4,
                                  "initial_simplex": _simplex(best_x, problem.bounds)})
                generation(None)
            except Cancelled:
                status = "cancelled"
        start = seen.get(start_key)
        start_row = start[1] if start else study.evaluate((problem.design_dict(x0), problem.limits, False))
    finally:
        if own:
            runner.close()
    if not seen:  # cancelled before one design was evaluated
        raise Cancelled()
    ranked = sorted(seen.items(), key=lambda kv: (kv[1][0], kv[0]))
    best_x, (best_j, best_row) = ranked[0]
    candidates = [(x, j, row) for x, (j, row) in ranked[:CANDIDATES]]
    return Optimum(problem, problem.design_dict(best_x), best_row, start_row, candidates, history,
                   state["evals"], time.perf_counter() - clock, status, evaluated)


def _simplex(x, bounds):
    """A starting simplex of 5 % of each bound's width about x."""
    x = np.asarray(x, dtype=float)
    lo, hi = np.array(bounds).T
    pts = [x]
    for i in range(len(x)):
        p = x.copy()
        step = 0.05 * (hi[i] - lo[i])
        p[i] = p[i] + step if p[i] + step <= hi[i] else p[i] - step
        pts.append(p)
    return np.array(pts)


def feasible(optimum):
    """True when the best design keeps every constraint (and the engine accepted it)."""
    return optimum.candidates[0][1] < PENALTY


#: the variables when the user names none: the parameters that shape the flank
SHAPE_KEYS = {"double_arc": ("r1", "c1", "e1", "r2", "c2", "e2"), "tri_arc": ("r1", "c1", "e1", "r2", "c2", "e2"),
              "involute": ("pressure_angle",), "s_tooth": ("kappa",)}


def default_variables(design):
    """``tooth.KEY`` of the form's shape parameters; omega* and the neutral offset for
    a custom outline."""
    keys = SHAPE_KEYS.get(design.tooth["form"])
    return ["tooth." + k for k in keys] if keys else ["omega_star", "neutral_offset"]
