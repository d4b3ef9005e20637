"""Design studies: one design with one parameter varied (curves), or two (a map).

Any design key can be varied (``module``, ``omega_star``, ``neutral_offset``, ...)
and any parameter of the tooth form as ``tooth.KEY`` (``tooth.r1``, ...). Varying
``z_flex`` keeps Z_R - Z_F (so that every value is a valid gear). Each design is
run through the whole engine and its verdict (:mod:`.verdict`); a design the engine
refuses, or that is not allowed, is a row that fails with its reason and no figures.

Rows hold the measured figures a designer compares (meshing depth, contact range of
the weaker flank, positions forming the envelope, tooth pairs in contact,
clearances, true minimum clearance, largest meshing-out gap) with the verdict and
its findings. The designs are evaluated by a :class:`~.runner.Runner` (all cores by
default, or a Dask cluster); the rows are identical whichever way they ran.
"""
import math
import time
import warnings

import numpy as np

from . import ratings
from . import verdict as verdicts
from .design import PARAMS, Design
from .errors import DesignError, DesignWarning
from .pipeline import run_design
from .runner import Runner, cores
from .teeth import FORMS

DEFAULT_OMEGAS = (0.8, 1.0, 1.2)
#: the wall-clock time (s) a study or an optimisation may be estimated to need before
#: it is refused (the command line's --budget raises it)
BUDGET = 3600.0
#: the most designs one study runs, and the time one design takes on one core of the
#: reference machine (docs/BENCHMARKS.md: about 0.5 s for the default ring)
MAX_DESIGNS = 20000
SECONDS_PER_DESIGN = 0.5
#: every how many points the shapes (envelope, final profile) are kept in a row
SHAPE_EVERY = 4
#: the last bits of a float differ between processes and even between two runs in one
#: process (numpy's vector loops start where the memory alignment lets them), and a
#: clearance of 0.1 µm is the difference of two radii of 20 mm, so its noise is some
#: 1e-14 mm: 4e-11 of its value. Figures are therefore rounded far below the engine's
#: 1e-5 m accuracy, lengths to an absolute quantum of 1e-11 r_G (2e-10 mm at r_G = 20 mm),
#: angles and tooth pairs to DIGITS significant digits, shapes to 1e-9 mm, so that a
#: study is identical wherever it ran
DIGITS = 10
LENGTH_QUANTUM = 1e-11

COLUMNS = [
    # key, header (in words: the study window's columns), unit, scale (mm -> µm)
    ("meshing_depth", "meshing depth", "µm", 1e3),
    ("contact_width_deg", "contact width", "°", 1.0),
    ("contact_positions", "contact curves", "", 1.0),
    ("teeth_in_contact", "tooth pairs in contact", "", 1.0),
    ("root_clearance_major", "root clearance, major axis", "µm", 1e3),
    ("tip_clearance_minor", "tip clearance, minor axis", "µm", 1e3),
    ("min_clearance", "smallest clearance", "µm", 1e3),
    ("max_meshing_out_gap", "meshing-out gap", "µm", 1e3),
]
#: the figures a map can show, with their titles
MAP_FIGURES = ("teeth_in_contact", "meshing_depth", "min_clearance", "max_meshing_out_gap")


#: the choice keys a study can vary (their values are names, shown in their order)
CHOICE_KEYS = ("wave_generator",)


def keys(design):
    """Every key a study can vary for this design (its tooth form's keys included)."""
    out = [p.key for p in PARAMS if p.choices is None or p.key in CHOICE_KEYS]
    return out + ["tooth." + p.key for p in FORMS[_form(design)].PARAMS]


def _form(design):
    """The tooth form of a Design or of its dict (a study's base)."""
    return (design["tooth"] if isinstance(design, dict) else design.tooth)["form"]


def label(design, key):
    """What the GUI calls a study key: its parameter's label, words and unit (e.g.
    "Radial deformation coefficient omega* = w0 / m" for omega_star); ``design`` a
    Design or its dict."""
    return _spec(design, key).label()


def _spec(design, key):
    if key.startswith("tooth."):
        specs = {p.key: p for p in FORMS[_form(design)].PARAMS}
        spec = specs.get(key[6:])
    else:
        spec = {p.key: p for p in PARAMS}.get(key)
    if spec is None or (spec.choices is not None and key not in CHOICE_KEYS):
        raise DesignError("param", f"{key!r} cannot be varied for a {_form(design)} tooth: one of "
                          + ", ".join(keys(design)))
    return spec


def check_values(design, key, values):
    """The values of ``key`` as numbers of its kind (ints rounded, repeats dropped);
    DesignError names the key when one is not a number."""
    spec = _spec(design, key)
    out = []
    if spec.choices:  # names: each one of the choices, repeats dropped
        for v in values:
            spec.check(v)
            if v not in out:
                out.append(v)
        if not out:
            raise DesignError(key, "no values to study")
        return out
    for v in values:
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise DesignError(key, f"{v!r} is not a number") from None
        if not math.isfinite(x):
            raise DesignError(key, f"{v!r} is not a finite number")
        x = int(round(x)) if spec.kind is int else x
        if x not in out:
            out.append(x)
    if not out:
        raise DesignError(key, "no values to study")
    return out


def span(start, stop, count):
    """``count`` evenly spaced values from start to stop (a range option)."""
    if not isinstance(count, int) or not 1 <= count <= MAX_DESIGNS:
        raise DesignError("range", f"{count!r} values: allowed an integer from 1 to {MAX_DESIGNS} (about "
                          f"{MAX_DESIGNS * SECONDS_PER_DESIGN / 3600:.0f} core-hours at {SECONDS_PER_DESIGN} s a design)")
    if not (math.isfinite(float(start)) and math.isfinite(float(stop))):
        raise DesignError("range", f"{start!r} to {stop!r}: finite numbers are needed")
    return np.linspace(float(start), float(stop), count).tolist()


def value_of(design, key):
    """The value of a study key in a :class:`Design` (``tooth.KEY`` from its tooth)."""
    return design.tooth[key[6:]] if key.startswith("tooth.") else getattr(design, key)


def vary(data, key, value):
    """The design dict ``data`` with ``key`` set to ``value`` (not yet validated)."""
    data = dict(data, tooth=dict(data["tooth"]))
    if key.startswith("tooth."):
        data["tooth"][key[6:]] = value
    elif key == "neutral_offset":  # a study of e sets e: the rim is made to match it
        data["neutral_offset"] = value
        data["neutral_layer"] = "offset"
    elif key == "z_flex":
        data["z_circular"] = data["z_circular"] - data["z_flex"] + value
        data["z_flex"] = value
    else:
        data[key] = value
    return data


def rounded(figures, r_g):
    """The figures rounded (see DIGITS): lengths (mm) to the decimal place of the power
    of ten at or below LENGTH_QUANTUM r_G, angles (``*_deg``), tooth pairs and omega*
    to DIGITS significant digits; the nested band and workshop figures alike (the same
    design gives the same row in any process: the last bits of a float are not the
    same in every process)."""
    places = -math.floor(math.log10(LENGTH_QUANTUM * r_g))

    def one(key, v):
        if isinstance(v, dict):  # the omega* band and the workshop figures, rounded alike
            return {k: one(k, x) for k, x in v.items()}
        if isinstance(v, list) and key == "ends":
            return [one(key, x) for x in v]
        if not isinstance(v, float):
            return v
        if key.endswith("_deg") or key.endswith("teeth_in_contact") or "pairs" in key or key == "omega_star":
            return float(f"{v:.{DIGITS}g}")
        return round(v, places)

    return {k: one(k, v) for k, v in figures.items()}


def figures_row(figures):
    """The study's columns of a design's (rounded) figures (mm, deg), and the tooth
    height h that the jumping thresholds scale with."""
    positions = min(fl["contact_positions"] for fl in figures["flanks"].values())
    worst = (figures.get("band") or {}).get("worst") or {}
    shop = figures.get("workshop") or {}
    return {**{key: figures[key] for key, *_ in COLUMNS if key != "contact_positions"},
            "contact_positions": positions, "flexspline_tooth_height": figures["flexspline_tooth_height"],
            **{f"band_{k}": v for k, v in worst.items()},
            **{k: shop[k] for k in ("pairs_within_1_tolerance", "edge_contact_pairs") if k in shop}}


#: the load figures of a row (:mod:`.ratings`; N m, N m/rad), rounded to DIGITS
LOAD_FIGURES = ("rated_torque_Nm", "ratcheting_torque_Nm", "stiffness_Nm_per_rad")


def load_row(result):
    """The load figures of a design (None where the teeth carry nothing): its rated
    torque and what limits it, its ratcheting torque, and the mesh's secant stiffness
    between ratings.STIFFNESS_TORQUES (at the wave generator's angle 0)."""
    try:
        mesh = ratings.mesh_of(result)
        rating = mesh.rating()
        stiffness = mesh.stiffness()
    except DesignError:
        return {**{k: None for k in LOAD_FIGURES}, "limited_by": None}
    values = (rating["rated_torque"], rating["ratcheting_torque"], stiffness)  # N mm, N mm / rad
    out = {k: (float(f"{v / 1e3:.{DIGITS}g}") if v is not None else None) for k, v in zip(LOAD_FIGURES, values)}
    return {**out, "limited_by": rating["limited_by"]}


def evaluate(task):
    """Run one design of a study (a module-level function: workers pickle it).

    task = (design dict, thresholds dict, keep shapes); returns the row: "figures"
    (or None), "verdict" (good / warnings / fails), "findings" (dicts), "summary",
    and with shapes the envelope and final profile (every SHAPE_EVERY-th point, mm).
    """
    data, limits, shapes = task
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DesignWarning)  # the verdict says it
            design = Design.from_dict(data)
            result = run_design(design)
    except DesignError as exc:
        v = verdicts.refused(exc)
        return {"figures": None, **_verdict(v), "reason": str(exc)}
    figures = rounded(result.figures, design.r_g)
    v = verdicts.assess(design, figures, limits)
    row = {"figures": {**figures_row(figures), **load_row(result)}, **_verdict(v), "reason": None}
    if shapes:
        row["envelope"] = np.round(result.envelope_points()[::SHAPE_EVERY], 9).tolist()
        row["profile"] = np.round(result.profile[::SHAPE_EVERY], 9).tolist()
        row["r_g"] = design.r_g
    return row


def _verdict(v):
    return {"verdict": v.overall, "findings": verdicts.as_dict(v)["findings"], "summary": verdicts.summary(v)}


class Study:
    """A finished study: ``param`` (and ``param2``) with their values and one row per
    design (for a map: ``values2`` outer, ``values`` inner, row i = (i % n1, i // n1))."""

    def __init__(self, base, param, values, rows, param2=None, values2=None, limits=None):
        self.base, self.param, self.values, self.rows = base, param, list(values), rows
        self.limits = verdicts.thresholds(limits)
        self.param2, self.values2 = param2, (list(values2) if values2 is not None else None)

    @property
    def is_map(self):
        return self.param2 is not None

    def grid(self, key):
        """(n2, n1) array of a figure over a map (NaN where refused)."""
        vals = [r["figures"][key] if r["figures"] else np.nan for r in self.rows]
        return np.array(vals, dtype=float).reshape(len(self.values2), len(self.values))

    def verdict_grid(self):
        """(n2, n1) array: 0 good, 1 warnings, 2 fails."""
        code = {verdicts.GOOD: 0, verdicts.WARNINGS: 1, verdicts.FAILS: 2}
        return np.array([code[r["verdict"]] for r in self.rows]).reshape(len(self.values2), len(self.values))

    def table_rows(self):
        """Flat rows for CSV/JSON and the text table: the varied values, the figures,
        the verdict, its findings' text and the refusal reason."""
        out = []
        for i, r in enumerate(self.rows):
            row = {self.param: self.values[i % len(self.values)]}
            if self.is_map:
                row[self.param2] = self.values2[i // len(self.values)]
            f = r["figures"] or {}
            row.update({key: f.get(key) for key, *_ in COLUMNS})
            row["verdict"] = r["verdict"]
            row["findings"] = "; ".join(x["text"] for x in r["findings"])
            out.append(row)
        return out

    def to_json(self):
        return {"base": self.base, "param": self.param, "values": self.values, "param2": self.param2,
                "values2": self.values2, "columns": [c[0] for c in COLUMNS],
                "thresholds": self.limits,
                "rows": [{k: v for k, v in r.items() if k not in ("envelope", "profile")} for r in self.rows]}


def run(design, param, values, param2=None, values2=None, limits=None, runner=None, progress=None,
        cancel=None, shapes=True, budget=None):
    """Run a study of ``design`` (a :class:`Design`): returns a :class:`Study`.

    ``runner`` (a :class:`Runner`, default: a pool over all cores) evaluates the
    designs; progress(done, total) and cancel() as for :meth:`Runner.map`; with
    ``budget`` (s) the study is first estimated (:func:`check_budget`) and refused
    beyond it.
    """
    limits = verdicts.thresholds(limits)
    values = check_values(design, param, values)
    if param2 is not None:
        if param2 == param:
            raise DesignError("param2", f"{param2!r} is already the first parameter")
        values2 = check_values(design, param2, values2 or [])
    total = len(values) * (len(values2) if param2 is not None else 1)
    if total > MAX_DESIGNS:
        raise DesignError("values", f"{total} designs: a study runs at most {MAX_DESIGNS} (about "
                          f"{total * SECONDS_PER_DESIGN / 3600:.1f} core-hours asked at {SECONDS_PER_DESIGN} s a "
                          "design); split it")
    base = design.to_dict()
    tasks = []
    for v2 in (values2 if param2 is not None else [None]):
        for v in values:
            data = vary(base, param, v)
            if param2 is not None:
                data = vary(data, param2, v2)
            tasks.append((data, limits, shapes and param2 is None))
    timed = None
    if budget is not None:
        timed = check_budget(tasks[0][0], limits, total, runner.parallel if runner else cores(), budget,
                             tasks[0][2])
    own = runner is None
    runner = runner or Runner()
    try:
        if timed:  # the first design was run to time it: its row is kept, the rest follow
            rows = [timed[2]] + runner.map(evaluate, tasks[1:], progress and (
                lambda done, count: progress(done + 1, total)), cancel)
        else:
            rows = runner.map(evaluate, tasks, progress, cancel)
    finally:
        if own:
            runner.close()
    return Study(base, param, values, rows, param2, values2, limits)


def table(study):
    """The study as fixed-width text (one line per design)."""
    params = [study.param] + ([study.param2] if study.is_map else [])
    heads = params + [f"{h}[{u}]" if u else h for _, h, u, _ in COLUMNS]
    width = [max(12, len(h)) for h in heads]
    lines = ["  ".join(f"{h:>{w}}" for h, w in zip(heads, width)) + "  verdict"]
    for r in study.table_rows():
        cells = [f"{r[p]:>{w}}" if isinstance(r[p], str) else f"{r[p]:>{w}.6g}" for p, w in zip(params, width)]
        for (key, _, _, scale), w in zip(COLUMNS, width[len(params):]):
            if r[key] is None:
                cells.append(f"{'-':>{w}}")
            elif key == "contact_positions":
                cells.append(f"{int(r[key]):{w}d}")
            else:
                cells.append(f"{r[key] * scale:{w}.3f}")
        lines.append("  ".join(cells) + "  " + (r["verdict"] if not r["findings"] else
                                                f"{r['verdict']}: {r['findings']}"))
    return "\n".join(lines)


def estimate(data, limits, total, parallel, shapes=False):
    """(seconds, seconds per design, row): the wall-clock time of ``total`` designs like
    the design dict ``data`` on ``parallel`` processes, total x t / parallel, t one
    evaluation of ``data`` timed here (a refused design times its refusal), and that
    evaluation's row (:func:`evaluate`), which the caller keeps instead of running the
    design again."""
    start = time.perf_counter()
    row = evaluate((data, limits, shapes))
    per = time.perf_counter() - start
    return total * per / max(1, parallel), per, row


def check_budget(data, limits, total, parallel, budget, shapes=False):
    """The estimate (seconds, per design, row) of :func:`estimate`, or
    DesignError("budget") when it is over ``budget`` seconds; a study of one batch
    (total <= parallel) is not timed (None)."""
    if total <= parallel:
        return None
    seconds, per, row = estimate(data, limits, total, parallel, shapes)
    if seconds > budget:
        raise DesignError("budget", f"{total} designs at about {per:.2g} s each on {parallel} processes need "
                          f"about {seconds / 60:.3g} min, over the budget of {budget:g} s: raise --budget, or "
                          "run fewer designs")
    return seconds, per, row
