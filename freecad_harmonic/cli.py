"""Command line: ``/usr/bin/python3 -m freecad_harmonic {envelope,sweep,optimize,build} ...``.

Bad input exits with status 2 and one line on stderr, never a traceback.
"""
import argparse
import math
import os
import signal
import sys
import warnings

from .core import interrupts
from .core.design import PARAMS, Design, DesignWarning, read_config
from .core.errors import DesignError
from .core.optimize import GOALS, MAXITER, POPSIZE, SEED
from .core.study import DEFAULT_OMEGAS
from .core.teeth import DEFAULT_FORM, FORMS
from .core.verdict import THRESHOLDS
from .painters import Painters

DEFAULT_OUT = "out"


def _forms_help():
    lines = ["tooth forms and their parameters (--tooth KEY=VALUE):"]
    for name, module in FORMS.items():
        if module.PARAMS:
            params = ", ".join(f"{p.key} [{p.unit}] (default {p.default:g})" for p in module.PARAMS)
        else:
            params = ("points from --tooth-points FILE (.json, .csv or .dxf: LINE, ARC, LWPOLYLINE, POLYLINE and "
                      "SPLINE entities chained end to end, $INSUNITS inches converted; mm, pitch frame: origin on "
                      "the pitch circle, +y along the tooth axis)")
        lines.append(f"  {name}: {params}")
    lines.append("lengths marked [m] are multiples of the module.")
    return "\n".join(lines)


def _add_design_options(parser):
    parser.add_argument("--config", metavar="FILE.json", help="design JSON (the contract keys); options below override it")
    for p in PARAMS:
        unit = f" [{p.unit}]" if p.unit and p.unit != "1" else ""
        kind = {int: int, float: float}.get(p.kind, str)
        extra = f"; {p.range_text()}"
        parser.add_argument("--" + p.key.replace("_", "-"), dest=p.key, type=kind, metavar="V",
                            choices=p.choices, help=f"{p.doc}{unit} (default {p.default}){extra}")
    parser.add_argument("--tooth-form", choices=list(FORMS), help=f"flexspline tooth form (default {DEFAULT_FORM})")
    parser.add_argument("--tooth", action="append", default=[], metavar="KEY=VALUE",
                        help="a parameter of the tooth form (repeatable); see the list below")
    parser.add_argument("--tooth-points", metavar="FILE", help="custom tooth outline (.json, .csv or .dxf)")
    parser.add_argument("--threshold", action="append", default=[], metavar="KEY=VALUE",
                        help="a verdict threshold (repeatable): " + ", ".join(
                            f"{t.key} [{t.unit}] (default {t.default:g})" for t in THRESHOLDS))
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default ./{DEFAULT_OUT})")


def _add_runner_options(parser):
    from .core.study import BUDGET

    parser.add_argument("--workers", type=_whole, metavar="N", help="processes evaluating designs (default: all cores)")
    parser.add_argument("--budget", type=_positive, default=BUDGET, metavar="S",
                        help=f"refuse a run estimated (from one design timed first) to take longer than S seconds "
                             f"(default {BUDGET:g})")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="run on this Dask cluster instead "
                        "(e.g. tcp://host:8786); the package is sent to workers that lack it")


def _finite(text):
    """A finite number for an option (argparse type): NaN and infinity are refused."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: a finite number is needed")
    return value


def _positive(text):
    """A finite number > 0 for an option (argparse type)."""
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: a number > 0 is needed")
    return value


def _whole(text):
    """An integer for an option (argparse type), written as one (no 2.7, no 1e3)."""
    try:
        return int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def _seed(text):
    """A random seed: an integer from 0 to 2^32 - 1 (numpy's range)."""
    value = _whole(text)
    if not 0 <= value < 2 ** 32:
        raise argparse.ArgumentTypeError(f"{text}: allowed 0 to {2 ** 32 - 1}")
    return value


def _runner(args):
    from .core.runner import Runner

    return Runner(workers=args.workers, scheduler=args.scheduler)


def _key_values(items, flag, prefix):
    """``--flag KEY=VALUE`` items as a dict of numbers; errors name ``prefix.KEY``."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise DesignError(prefix, f"--{flag} takes KEY=VALUE, got {item!r}")
        try:
            out[key] = float(value)
        except ValueError:
            raise DesignError(f"{prefix}.{key}", f"{value!r} is not a number") from None
    return out


def limits_from_args(args, data):
    """The verdict thresholds: ``thresholds`` of the design file, then --threshold."""
    from .core.verdict import thresholds

    limits = data.pop("thresholds", {})
    if not isinstance(limits, dict):
        raise DesignError("thresholds", "must be an object like {\"depth_min\": 0.5}")
    return thresholds({**limits, **_key_values(args.threshold, "threshold", "thresholds")})


class _Progress:
    """Progress on stderr when it is a terminal (one line, rewritten)."""

    def __init__(self):
        self.live = sys.stderr.isatty()

    def __call__(self, done, total):
        if self.live:
            print(f"\r{done}/{total} designs   ", end="", file=sys.stderr, flush=True)

    def message(self, fraction, text):
        if self.live:
            print(f"\r{fraction:4.0%} {text}   ", end="", file=sys.stderr, flush=True)

    def end(self):
        if self.live:
            print("\r" + " " * 60 + "\r", end="", file=sys.stderr, flush=True)


def design_from_args(args, extra_keys=()):
    """The design dict from --config plus command-line overrides (not yet validated).

    Keys in ``extra_keys`` (CAD-only parameters) are split off and returned apart; the
    design file's ``stress`` object (the flexspline's material and stress settings) is
    read by the commands that use it (stress, load) and left aside by the others.
    """
    data = read_config(args.config) if args.config else {}
    tooth = data.get("tooth")
    if isinstance(tooth, dict) and isinstance(tooth.get("file"), str) and tooth["file"] \
            and not os.path.isabs(tooth["file"]):
        # a tooth file named in a design file is relative to that file, as a reader of it expects
        data["tooth"] = dict(tooth, file=os.path.join(os.path.dirname(os.path.abspath(args.config)), tooth["file"]))
    extra = {k: data.pop(k) for k in list(data) if k in extra_keys}
    data.pop("stress", None)
    for p in PARAMS:
        value = getattr(args, p.key)
        if value is not None:
            data[p.key] = value
    tooth = data.get("tooth", {})
    if not isinstance(tooth, dict):
        if args.tooth_form or args.tooth or args.tooth_points:
            raise DesignError("tooth", "must be an object like {\"form\": \"double_arc\"}")
        return data, extra  # Design refuses it, naming the key
    tooth = dict(tooth)
    if args.tooth_form:
        if tooth.get("form") not in (None, args.tooth_form):
            tooth = {}
        tooth["form"] = args.tooth_form
    tooth.update(_key_values(args.tooth, "tooth", "tooth"))
    if args.tooth_points:
        tooth["form"] = "custom"
        tooth["file"] = args.tooth_points
    if tooth:
        data["tooth"] = tooth
    return data, extra


def _inputs(args, data):
    """The files a run reads (design file, tooth outline): never among the results it replaces."""
    tooth = data.get("tooth") if isinstance(data.get("tooth"), dict) else {}
    return [p for p in (args.config, args.tooth_points, tooth.get("file")) if isinstance(p, str)]


def cmd_envelope(args):
    from .core import run_design
    from .core.pipeline import band_line
    from .report import files, outputs

    data, _ = design_from_args(args)
    limits = limits_from_args(args, data)
    design = Design.from_dict(data)
    staging = outputs.Staging(args.out, _inputs(args, data))  # the folder is checked before computing
    painter = Painters(1)  # imports matplotlib while the engine runs, then draws the figures side by side
    try:
        result = run_design(design)
        with staging as tmp:
            painter.send([files.envelope_draws(result, tmp)])
            paths = files.write_envelope_outputs(result, tmp, limits)
            painter.wait()
    finally:
        painter.cancel()
    f = result.figures
    right = f["flanks"]["right"]
    print(f"design: {design.tooth['form']} tooth, m = {design.module:g} mm, Z_F = {design.z_flex}, "
          f"Z_R = {design.z_circular}, omega* = {design.omega_star:g}, {design.wave_generator} wave generator")
    print(f"meshing depth {f['meshing_depth'] * 1e3:.1f} µm; contact phi {right['contact_range_deg'][0]:.2f}.."
          f"{right['contact_range_deg'][1]:.2f} deg, in contact over {f['contact_width_deg']:.2f} deg "
          f"({f['teeth_in_contact']:.2f} tooth pairs, weaker flank)")
    print(f"checked: min clearance {f['min_clearance'] * 1e3:.3f} µm at any wave-generator angle "
          f"(phi = {f['min_clearance_phi_deg']:.2f} deg); flank within {f['fit_max_deviation'] * 1e3:.3f} µm "
          f"of its target (band +-{design.fit_tol / 2 * 1e3:.3g} µm)")
    pin = f["workshop"].get("pins")
    if pin:
        cs, fs = pin["circular_spline"], pin["flexspline"]
        print(f"pins: circular spline {cs['dimension']:.4f} mm between two pins of {cs['pin_diameter']:.4f} mm, "
              f"flexspline {fs['dimension']:.4f} mm over two pins of {fs['pin_diameter']:.4f} mm (undeformed); "
              f"{cs['sensitivity']:.3g} and {fs['sensitivity']:.3g} µm per µm of profile offset")
        gauge = [(name, part["standard"]) for name, part in (("circular spline", cs), ("flexspline", fs))]
        print("gauge pins: " + ", ".join(
            f"{name} {g['dimension']:.4f} mm with {g['pin_diameter']:.2f} mm pins" if g else f"{name}: no gauge pin seats"
            for name, g in gauge))
    band = f.get("band")
    if band:
        print(f"omega* band (wave generator -+{band['band']:.0%}, against the circular spline as built): "
              + band_line(band) + f" (profile tolerance {f['workshop']['profile_tolerance'] * 1e3:.3g} µm)")
    for row in f.get("sections", []):
        print(f"  section {row['index']}: z = {row['z']:.3f} mm, omega* = {row['omega_star']:.4f}, "
              f"min clearance {row['min_clearance'] * 1e3:.3f} µm, meshing depth {row['meshing_depth'] * 1e3:.1f} µm, "
              f"{row['teeth_in_contact']:.2f} tooth pairs ({row['pairs_within_1_tolerance']:.1f} within the "
              f"tolerance), profile shift {row['shift'] * 1e3:+.3f} µm, "
              f"thickness {row['thickness'] * 1e3:+.3f} µm"
              + (" (generating)" if row["generating"] else ""))
    dyn = f.get("dynamic_spline")
    if dyn:
        print(f"pancake drive: {dyn['text']}")
        print(f"dynamic spline: meshing depth {dyn['meshing_depth'] * 1e3:.1f} µm, {dyn['teeth_in_contact']:.2f} tooth "
              f"pairs, min clearance {dyn['min_clearance'] * 1e3:.3f} µm; its verdict {dyn['verdict']}"
              + "".join(f"; {text}" for text in dyn["findings"]))
    verdict = result.verdict(limits)
    print(f"verdict: {verdict.overall}" + ("" if verdict.findings else
                                           " (no finding against the thresholds, see report.json)"))
    for finding in verdict.findings:
        print(f"  {finding.severity}: {finding.text}")
    print(f"engine time {result.timings['total'] * 1e3:.0f} ms; outputs in {staging.out}: "
          + ", ".join(sorted(os.path.basename(p) for p in paths.values())) + ", envelope.png, fit_deviation.png" + (", sections.png" if result.section_curves else ""))
    return 0


def _values(args, suffix):
    values, span = getattr(args, "values" + suffix), getattr(args, "range" + suffix)
    if values and span:
        raise DesignError("values" + suffix, "give --values or --range, not both")
    if span:
        from .core.study import span as linspace

        start, stop, count = span
        if count != int(count):
            raise DesignError("range" + suffix, f"{count!r} values: allowed an integer >= 1")
        return linspace(start, stop, int(count))
    return values


def cmd_sweep(args):
    from .core import study
    from .report import files, outputs, study_plots

    data, _ = design_from_args(args)
    limits = limits_from_args(args, data)
    param, values = args.param, _values(args, "")
    if args.omega:
        if values or param not in (None, "omega_star"):
            raise DesignError("omega", "--omega is --param omega_star --values ...: give one or the other")
        param, values = "omega_star", args.omega
    param = param or "omega_star"
    values = values or list(DEFAULT_OMEGAS if param == "omega_star" else [])
    if not values:
        raise DesignError("values", f"give the values of {param} (--values V ... or --range START STOP N)")
    if param == "omega_star":
        data.pop("omega_star", None)
    param2, values2 = args.param2, _values(args, "2")
    if (param2 is None) != (not values2):
        raise DesignError("param2", "a map needs --param2 KEY and its --values2 or --range2")
    design = Design.from_dict(data)
    staging = outputs.Staging(args.out, _inputs(args, data))
    progress = _Progress()
    with _runner(args) as runner:
        result = study.run(design, param, values, param2, values2, limits, runner, progress, budget=args.budget)
    progress.end()
    print(study.table(result))
    with staging as tmp:
        files.write_study_outputs(result, tmp)
        study_plots.study_figure(result, os.path.join(tmp, "study.png"))
    counts = {k: sum(r["verdict"] == k for r in result.rows) for k in ("good", "warnings", "fails")}
    print(f"{len(result.rows)} designs on {runner.describe()}: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    print(f"outputs in {staging.out}: sweep.csv, sweep.json, study.png")
    return 0


def _variables(args, design):
    from .core import optimize

    out = []
    for item in args.var or optimize.default_variables(design):
        key, sep, span = item.partition("=")
        lo = hi = None
        if sep:
            a, colon, b = span.partition(":")
            try:
                lo, hi = float(a), float(b)
            except ValueError:
                raise DesignError(key, f"--var {item!r}: bounds are LOW:HIGH numbers, e.g. {key}=1.0:2.0") \
                    from None
            if not colon:
                raise DesignError(key, f"--var {item!r}: bounds are LOW:HIGH")
        out.append((key, lo, hi))
    return out


def cmd_optimize(args):
    from .core import optimize, study
    from .report import files, outputs, study_plots

    data, _ = design_from_args(args)
    limits = limits_from_args(args, data)
    design = Design.from_dict(data)
    problem = optimize.Problem(design, _variables(args, design), goal=args.goal, min_clearance=args.min_clearance,
                               tip_clearance=args.min_tip_clearance, depth=args.min_depth, limits=limits,
                               min_ratcheting=args.min_ratcheting, min_rated=args.min_rated)
    for name, value, low in (("popsize", args.popsize, 4), ("generations", args.generations, 1)):
        if value < low:
            raise DesignError(name, f"{value}: allowed an integer >= {low}")
    staging = outputs.Staging(args.out, _inputs(args, data))
    progress = _Progress()
    with _runner(args) as runner:
        best = optimize.optimize(problem, runner, progress.message, popsize=args.popsize,
                                 maxiter=args.generations, seed=args.seed, polish=not args.no_polish,
                                 budget=args.budget)
    progress.end()
    # the best design once more, in this process, through the whole engine and its check
    check = study.evaluate((best.best, limits, False))
    goal = optimize.GOALS[args.goal]
    print(f"optimised {', '.join(problem.keys)} for {goal[3]}: {best.evaluations} designs in "
          f"{best.seconds:.1f} s on {runner.describe()} ({best.status})")
    print(f"start: {_goal_text(best.start_row, goal)}; {best.start_row['summary']}")
    print(f"best:  {_goal_text(check, goal)}; {check['summary']}")
    for key, value in zip(problem.keys, best.candidates[0][0]):
        print(f"  {key} = {value:.6g}  ({study.label(design, key)})")
    if not optimize.feasible(best):
        raise DesignError("optimize", "no design met the constraints: widen the bounds or relax the constraints "
                          "(nothing was written)")
    with staging as tmp:
        files.write_optimize_outputs(best, tmp)
        study_plots.convergence_figure(best, os.path.join(tmp, "convergence.png"))
    print(f"outputs in {staging.out}: best_design.json (for envelope / build --config), candidates.csv, "
          "optimize.json, convergence.png")
    return 0


def _goal_text(row, goal):
    if row["figures"] is None:
        return "refused"
    value = row["figures"][goal[0]]
    if value is None:
        return f"{goal[0]} not limited"
    return f"{goal[0]} {value * 1e3:.4g} µm" if goal[2] == "mm" else f"{goal[0]} {value:.4g} {goal[2]}"


def cmd_build(args):
    from .cad import headless

    data, cad = design_from_args(args, headless.CAD_KEYS)
    headless.build(data, cad, args.out, inputs=_inputs(args, data), stl=args.stl, flexspline=args.flexspline,
                   dxf_polyline=args.dxf_polyline, check_interference=args.check_interference,
                   wave_generator_body=args.wave_generator_body, make_assembly=args.assembly,
                   drawings=args.drawings, edm_tolerance=args.edm_tolerance, stl_tolerance=args.stl_tolerance)
    return 0


def _stress_object(cad):
    """The design file's "stress" object (taken out of the CAD keys), a dict."""
    settings = cad.pop("stress", None)
    if settings is not None and not isinstance(settings, dict):
        raise DesignError("stress", "must be an object like {\"youngs_modulus\": 210000}")
    return dict(settings or {})


def cmd_stress(args):
    from .cad import headless
    from .core.stress import PARAM as STRESS

    data, cad = design_from_args(args, headless.CAD_KEYS + ("stress",))
    settings = _stress_object(cad)
    for key in STRESS:
        value = getattr(args, "stress_" + key)
        if value is not None:
            settings[key] = value
    progress = _Progress()
    try:
        headless.stress(data, cad, settings, args.out, progress=progress.message, inputs=_inputs(args, data))
    finally:
        progress.end()
    return 0


def _torques(text):
    """``START:STOP:N`` (N m) as N torques in N mm; one line naming --torque otherwise."""
    import numpy as np

    parts = str(text).split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), float(parts[2])
    except (IndexError, ValueError):
        raise DesignError("torque", f"{text!r}: give START:STOP:N in N m, e.g. 0:60:13") from None
    if len(parts) != 3 or not all(math.isfinite(v) for v in (start, stop, count)) or count != int(count) \
            or not 2 <= count <= 1001 or stop <= start:
        raise DesignError("torque", f"{text!r}: allowed START < STOP (finite, N m) and 2 <= N <= 1001 (an integer)")
    return np.linspace(start, stop, int(count)) * 1e3


def _fem_checks(result, mesh, outer, settings):
    """The CalculiX checks of the compliances (cad.fem_checks), printed one line each."""
    import numpy as np

    from .cad import fem_checks
    from .core import ratings

    d = result.design
    material = (settings.youngs_modulus, settings.poisson_ratio)
    forces = mesh.solve(ratings.STIFFNESS_TORQUES[1])[1]  # at 30 N m
    loaded = int(np.argmax(forces))  # the most loaded pair
    touching = mesh.pairs.height[forces > 0]
    heights = [float(mesh.pairs.height[loaded])] + list(np.linspace(touching.min(), touching.max(), FLANK_HEIGHTS))
    teeth = fem_checks.tooth_checks(d, result.outline, heights, material=material)
    checks = {"rim": fem_checks.rim_check(d, result.figures["circular_spline_root_radius"], outer,
                                          material=material),
              "tooth": teeth[0], "tooth_root": dict(teeth[0]["root_stress"], height_mm=teeth[0]["height_mm"])}
    if d.body_type != "ring":
        checks["tube"] = fem_checks.tube_check(d, material=material)
        checks["buckling"] = fem_checks.buckling_check(d, material=material)
    for name, c in checks.items():
        c["formula_over_fem"] = c["formula"] / c["fem"]
        unit = FEM_CHECK_UNITS.get(name, "")
        print(f"FEM check, {name}: CalculiX {c['fem']:.4g}{unit}, closed formula {c['formula']:.4g}{unit} "
              f"({(c['formula_over_fem'] - 1) * 100:+.1f} %)")
    flank = [c["formula"] / c["fem"] for c in teeth[1:]]
    root = [c["root_stress"]["formula"] / c["root_stress"]["fem"] for c in teeth[1:]]
    checks["tooth_flank"] = {"height_mm": [c["height_mm"] for c in teeth[1:]], "fem": [c["fem"] for c in teeth[1:]],
                             "formula": [c["formula"] for c in teeth[1:]], "formula_over_fem": flank,
                             "root_stress_fem": [c["root_stress"]["fem"] for c in teeth[1:]],
                             "root_stress_formula_over_fem": root}
    print(f"FEM check, tooth over the loaded flank ({heights[1]:.3g} to {heights[-1]:.3g} mm above the root, "
          f"{FLANK_HEIGHTS} heights): closed formula {(min(flank) - 1) * 100:+.1f} to {(max(flank) - 1) * 100:+.1f} %; "
          f"its root stress {(min(root) - 1) * 100:+.1f} to {(max(root) - 1) * 100:+.1f} %")
    # the fatigue limit again with CalculiX's root stress: each pair's per newton from the
    # flank's heights (linear between them, the nearest beyond)
    per_newton = mesh.root_at(checks["tooth_flank"]["height_mm"], checks["tooth_flank"]["root_stress_fem"])
    fem_limit, formula_limit = mesh.fatigue_limit(per_newton), mesh.fatigue_limit()
    checks["fatigue"] = {"fem_Nm": fem_limit / 1e3 if fem_limit is not None else None,
                         "formula_Nm": formula_limit / 1e3 if formula_limit is not None else None}
    if fem_limit and formula_limit:
        print(f"FEM check, fatigue limit with CalculiX's root stress: {fem_limit / 1e3:.4g} N m (closed formula "
              f"{formula_limit / 1e3:.4g} N m, {(formula_limit / fem_limit - 1) * 100:+.1f} %)")
    return checks


#: the unit of each FEM check's figures as printed
FEM_CHECK_UNITS = {"rim": " mm/N", "tube": " rad/(N mm)", "tooth": " mm/N", "tooth_root": " MPa/N",
                   "buckling": " N mm (linear buckling; the classical formula, without the rating's knock-down)"}
#: heights of the tooth's FEM check spread over the loaded pairs' contact heights
FLANK_HEIGHTS = 5


def cmd_load(args):
    from .cad.headless import CAD_KEYS
    from .core import bodydims, run_design
    from .core.stress import StressSettings
    from .report import files, load_plots, load_report, outputs

    data, cad = design_from_args(args, CAD_KEYS + ("stress",))
    settings = StressSettings.from_dict(_stress_object(cad))
    outer = cad.get("outer_diameter") or 0.0
    bodydims.check_given({"outer_diameter": outer})
    design = Design.from_dict(data)
    torques = _torques(args.torque)  # --psi, --t1, --t2, --te-torque: finite by their option type
    top = torques.max()
    t1 = (args.t1 * 1e3) if args.t1 is not None else 0.15 * top
    t2 = (args.t2 * 1e3) if args.t2 is not None else 0.5 * top
    if not 0 < t1 < t2 <= top:
        raise DesignError("t1", f"T1 = {t1 / 1e3:g}, T2 = {t2 / 1e3:g} N m: allowed 0 < T1 < T2 <= the largest torque "
                          f"{top / 1e3:g} N m")
    te_torque = args.te_torque * 1e3 if args.te_torque is not None else t2
    staging = outputs.Staging(args.out, _inputs(args, data))
    result = run_design(design)
    checks = mesh = None
    if args.fem_check:  # first, so that the rating's fatigue limit takes CalculiX's root stress
        mesh = load_report.mesh_at(result, args.psi or 0.0, settings, outer)
        checks = _fem_checks(result, mesh, outer, settings)
        # the FEM the user asked for is the reference: on any tooth (the closed form is
        # within its fit's -13..+16 % on the built-in forms, and cannot vouch for a custom one)
        mesh.take_root_stress(checks["tooth_flank"]["height_mm"], checks["tooth_flank"]["root_stress_fem"])
    run = load_report.build(design, result, torques, args.psi or 0.0, t1, t2, te_torque, settings, outer,
                            args.required * 1e3 if args.required is not None else None, mesh)
    report = run.report
    if checks is not None:
        report["fem_checks"] = checks
    with staging as tmp:
        files.write_json(os.path.join(tmp, "report.json"), report)
        load_plots.load_figure(result.design, run.curve, run.stiffness, run.te, os.path.join(tmp, "load.png"))
    for line in load_report.summary(report, result.design.body_type):
        print(line)
    print(f"outputs in {staging.out}: report.json, load.png")
    return 0


def _one_line(text):
    """``text`` with every unprintable character (line and record separators, control
    codes) written as its escape, so that an echoed input cannot break the line."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


class _Parser(argparse.ArgumentParser):
    """Argument errors in one line with a hint, not the whole usage."""

    def error(self, message):
        print(_one_line(f"error: {message} (see {self.prog} --help)"), file=sys.stderr)
        raise SystemExit(2)


def parser():
    top = _Parser(
        prog="python3 -m freecad_harmonic",
        description="Conjugate circular-spline teeth for strain wave gears by envelope simulation.",
        epilog="Lengths in mm, angles in degrees. Without --config the design is the classic example: "
               "m = 0.2 mm, Z_F = 200, Z_R = 202, omega* = 1.0, double-arc tooth.")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    fmt = argparse.RawDescriptionHelpFormatter
    env = sub.add_parser("envelope", help="envelope, conjugate points, fits and figures of one design",
                         epilog=_forms_help(), formatter_class=fmt,
                         description="Writes DIR/envelope.csv (raw outer boundary over one pitch), "
                                     "DIR/profile.csv (final tooth space from the fitted curve), "
                                     "DIR/report.json, DIR/envelope.png and DIR/fit_deviation.png.")
    _add_design_options(env)
    env.set_defaults(func=cmd_envelope)
    sw = sub.add_parser("sweep", help="a study of any parameter, or a map of two", epilog=_forms_help(),
                        formatter_class=fmt,
                        description="Runs the design at each value of --param (and of --param2: a map), prints "
                                    "the figures and verdict of every design; writes DIR/sweep.csv, "
                                    "DIR/sweep.json and DIR/study.png. Keys: every design key "
                                    "(omega_star, neutral_offset, module, ...) and tooth.KEY.")
    _add_design_options(sw)
    sw.add_argument("--param", metavar="KEY", help="the parameter to vary (default omega_star)")
    sw.add_argument("--values", nargs="+", metavar="V", help="its values")
    sw.add_argument("--range", nargs=3, type=_finite, metavar=("START", "STOP", "N"), help="N values from START to STOP")
    sw.add_argument("--param2", metavar="KEY", help="a second parameter: a map")
    sw.add_argument("--values2", nargs="+", metavar="V", help="its values")
    sw.add_argument("--range2", nargs=3, type=_finite, metavar=("START", "STOP", "N"), help="N values")
    sw.add_argument("--omega", type=_finite, nargs="+", metavar="W",
                    help="omega* values (= --param omega_star --values ...; default "
                         + " ".join(f"{w:g}" for w in DEFAULT_OMEGAS) + ")")
    _add_runner_options(sw)
    sw.set_defaults(func=cmd_sweep)
    opt = sub.add_parser("optimize", help="the tooth that best meets a goal under constraints", epilog=_forms_help(),
                         formatter_class=fmt,
                         description="Differential evolution (fixed seed) and a Nelder-Mead polish over the chosen "
                                     "variables; writes DIR/best_design.json, DIR/candidates.csv, "
                                     "DIR/optimize.json and DIR/convergence.png.")
    _add_design_options(opt)
    opt.add_argument("--var", action="append", metavar="KEY[=LOW:HIGH]",
                     help="a variable (repeatable; default: the tooth form's shape parameters)")
    opt.add_argument("--goal", default="pairs", choices=list(GOALS),
                     help=", ".join(f"{name}: {words}" for name, (*_, words) in GOALS.items()))
    opt.add_argument("--min-ratcheting", type=_finite, metavar="NM", help="ratcheting torque >= this (N m)")
    opt.add_argument("--min-rated", type=_finite, metavar="NM", help="rated torque >= this (N m)")
    opt.add_argument("--min-clearance", type=_finite, metavar="MM", help="true minimum clearance >= this (default: "
                     "the backlash)")
    opt.add_argument("--min-tip-clearance", type=_finite, metavar="M", help="tip clearance at the minor axis >= this "
                     "many m (default: the threshold tip_clearance_min)")
    opt.add_argument("--min-depth", type=_finite, metavar="M", help="meshing depth >= this many m (default: the "
                     "threshold depth_min x tooth height)")
    opt.add_argument("--popsize", type=_whole, default=POPSIZE, metavar="K",
                     help=f"population = K x variables (default {POPSIZE})")
    opt.add_argument("--generations", type=_whole, default=MAXITER, metavar="G",
                     help=f"at most G generations (default {MAXITER})")
    opt.add_argument("--seed", type=_seed, default=SEED, help=f"random seed, 0 to 2^32 - 1 (default {SEED})")
    opt.add_argument("--no-polish", action="store_true", help="skip the local polish")
    _add_runner_options(opt)
    opt.set_defaults(func=cmd_optimize)
    build = sub.add_parser("build", help="FreeCAD document and STEP/STL of the drive (needs FreeCAD)",
                           epilog=_forms_help(), formatter_class=fmt)
    _add_design_options(build)
    build.add_argument("--stl", action="store_true", help="also write STL files")
    build.add_argument("--stl-tolerance", type=float, default=0.0, metavar="MM",
                       help="largest distance of the STL's facets from the exact surfaces (mm; default 0: m / 50)")
    build.add_argument("--flexspline", action="store_true", help="also build the flexspline body")
    build.add_argument("--wave-generator-body", action="store_true", help="also build the wave-generator body")
    build.add_argument("--dxf-polyline", action="store_true",
                       help="also write bore_polyline.dxf (R12, one POLYLINE) for programs without SPLINE")
    build.add_argument("--edm-tolerance", type=float, default=0.0, metavar="MM",
                       help="largest distance of bore_edm.dxf's arcs from the exact bore (mm; default 0: m / 200)")
    build.add_argument("--drawings", action="store_true",
                       help="also add TechDraw pages of the circular spline and the flexspline to drive.FCStd "
                            "(views, tooth detail, gear data table)")
    build.add_argument("--check-interference", action="store_true",
                       help="intersect the flexspline teeth with the circular-spline solid at three angles")
    build.add_argument("--assembly", action="store_true",
                       help="also make the drive an assembly (FreeCAD 1.0: Assembly with a grounded circular spline "
                            "and revolute joints; 0.20: an App::Part) and write assembly.step")
    build.set_defaults(func=cmd_build)
    ld = sub.add_parser("load", help="loaded tooth contact: pair forces, twist, stiffness, transmission error",
                        epilog=_forms_help(), formatter_class=fmt,
                        description="The torque on the flexspline (circular spline fixed) shared over every tooth "
                                    "pair around the circumference from the exact gaps, the pairs' compliances and "
                                    "the moment balance; writes DIR/report.json and DIR/load.png.")
    _add_design_options(ld)
    ld.add_argument("--torque", default="0:60:13", metavar="START:STOP:N", help="torques in N m (default 0:60:13)")
    ld.add_argument("--psi", type=_finite, metavar="DEG", help="wave-generator angle (default 0)")
    ld.add_argument("--t1", type=_finite, metavar="NM", help="T1 of K1 (default 15 %% of the largest torque)")
    ld.add_argument("--t2", type=_finite, metavar="NM", help="T2 of K2 (default 50 %% of the largest torque)")
    ld.add_argument("--te-torque", type=_finite, metavar="NM", help="torque of the transmission error (default T2)")
    ld.add_argument("--required", type=_finite, metavar="NM",
                    help="the torque the drive must carry: the Load verdict fails when the rated torque is below it")
    ld.add_argument("--fem-check", action="store_true",
                    help="check the rim's, the tooth's (at the most loaded pair's contact height) and a cup's or "
                         "hat's tube compliance and its buckling torque against CalculiX models, and rate fatigue "
                         "with CalculiX's tooth-root stress (Gmsh and CalculiX needed; 10-60 s)")
    ld.set_defaults(func=cmd_load)
    from .core.stress import PARAMS as STRESS_PARAMS

    st = sub.add_parser("stress", help="FEM stress of the flexspline (FreeCAD FEM, Gmsh, CalculiX)",
                        epilog=_forms_help(), formatter_class=fmt,
                        description="Meshes the flexspline ring with Gmsh (second-order tetrahedra), loads its "
                                    "bore with the wave generator's radial displacement and solves with "
                                    "CalculiX. Writes DIR/report.json, DIR/stress.png, DIR/stress.FCStd (the "
                                    "drive with its FEM analysis) and DIR/calculix/. The design file's "
                                    "\"stress\" object holds the settings below.")
    _add_design_options(st)
    for p in STRESS_PARAMS:
        st.add_argument("--" + p.key.replace("_", "-"), dest="stress_" + p.key, metavar=p.unit or "VALUE",
                        type=p.kind, choices=p.choices, help=f"{p.doc} (default {p.default})")
    st.set_defaults(func=cmd_stress)
    return top




def main(argv=None):
    """Run one command; every failure is one line on stderr: 2 for bad input or a
    design the engine refuses, 130 on Ctrl-C, 143 on SIGTERM (nothing is written)."""
    args = parser().parse_args(argv)
    signal.signal(signal.SIGTERM, interrupts.handler)
    signal.signal(signal.SIGINT, interrupts.handler)
    ok = False
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DesignWarning)
        try:
            code = args.func(args)
            ok = True
            return code
        except DesignError as exc:
            print(_one_line(f"error: {exc}"), file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("interrupted: nothing was written", file=sys.stderr)
            return 130
        except SystemExit as exc:
            if exc.code == 128 + signal.SIGTERM:
                print("terminated: nothing was written", file=sys.stderr)
            raise
        except MemoryError:
            print("error: out of memory: lower steps or rays", file=sys.stderr)
            return 2
        except OSError as exc:
            print(_one_line(f"error: {exc.filename or 'output'}: {exc.strerror or exc}; nothing was written"),
                  file=sys.stderr)
            return 2
        except RecursionError:
            print("error: input: nested too deeply to read (a design is a few levels deep); nothing was written",
                  file=sys.stderr)
            return 2
        except Exception as exc:  # a case no check foresaw: still one line (FH_TRACEBACK=1 shows the traceback)
            if os.environ.get("FH_TRACEBACK"):
                raise
            import traceback

            where = traceback.extract_tb(exc.__traceback__)[-1]
            print(_one_line(f"error: internal: {type(exc).__name__}: {exc} (at {os.path.basename(where.filename)}:"
                            f"{where.lineno}; nothing was written; please report it)"), file=sys.stderr)
            return 2
        finally:
            if ok:  # a refused run says only why it was refused
                for message in dict.fromkeys(str(w.message) for w in caught
                                             if issubclass(w.category, DesignWarning)):
                    print(f"warning: {message}", file=sys.stderr)
