"""Command line: ``/usr/bin/python3 -m freecad_harmonic {envelope,sweep,build} ...``.

Bad input exits with status 2 and one line on stderr, never a traceback.
"""
import argparse
import os
import signal
import sys
import warnings

from .core.design import PARAMS, Design, DesignWarning, read_config
from .core.errors import DesignError
from .core.study import DEFAULT_OMEGAS
from .core.teeth import FORMS
from .painters import Painters

DEFAULT_OUT = "out"


def _forms_help():
    lines = ["tooth forms and their parameters (--tooth KEY=VALUE):"]
    for name, module in FORMS.items():
        if module.PARAMS:
            params = ", ".join(f"{p.key} [{p.unit}] (default {p.default:g})" for p in module.PARAMS)
        else:
            params = "points from --tooth-points FILE (.json or .csv, mm, tooth frame)"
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
    parser.add_argument("--tooth-form", choices=list(FORMS), help="flexspline tooth form (default double_arc)")
    parser.add_argument("--tooth", action="append", default=[], metavar="KEY=VALUE",
                        help="a parameter of the tooth form (repeatable); see the list below")
    parser.add_argument("--tooth-points", metavar="FILE", help="custom tooth outline (.json or .csv)")
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default ./{DEFAULT_OUT})")


def design_from_args(args, extra_keys=()):
    """The design dict from --config plus command-line overrides (not yet validated).

    Keys in ``extra_keys`` (CAD-only parameters) are split off and returned apart.
    """
    data = read_config(args.config) if args.config else {}
    extra = {k: data.pop(k) for k in list(data) if k in extra_keys}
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
    for item in args.tooth:
        key, sep, value = item.partition("=")
        if not sep:
            raise DesignError("tooth", f"--tooth takes KEY=VALUE, got {item!r}")
        try:
            tooth[key] = float(value)
        except ValueError:
            raise DesignError("tooth." + key, f"{value!r} is not a number") from None
    if args.tooth_points:
        tooth["form"] = "custom"
        tooth["file"] = args.tooth_points
    if tooth:
        data["tooth"] = tooth
    return data, extra


def cmd_envelope(args):
    from .core import run_design
    from .report import files, outputs

    data, _ = design_from_args(args)
    design = Design.from_dict(data)
    staging = outputs.Staging(args.out)  # the folder is checked before computing
    painter = Painters(1)  # imports matplotlib while the engine runs, then draws both figures
    try:
        result = run_design(design)
        with staging as tmp:
            painter.send([("envelope_figures", result, tmp)])
            paths = files.write_envelope_outputs(result, tmp)
            painter.wait()
    finally:
        painter.cancel()
    f = result.figures
    right = f["flanks"]["right"]
    print(f"design: {design.tooth['form']} tooth, m = {design.module:g} mm, Z_F = {design.z_flex}, "
          f"Z_R = {design.z_circular}, omega* = {design.omega_star:g}, {design.wave_generator} wave generator")
    print(f"meshing depth {f['meshing_depth'] * 1e3:.1f} um; contact phi {right['contact_range_deg'][0]:.2f}.."
          f"{right['contact_range_deg'][1]:.2f} deg ({right['teeth_in_contact']:.2f} tooth pairs per flank)")
    print(f"checked: min clearance {f['min_clearance'] * 1e3:.3f} um at any wave-generator angle "
          f"(phi = {f['min_clearance_phi_deg']:.2f} deg); flank within {f['fit_max_deviation'] * 1e3:.3f} um "
          f"of its target (band +-{design.fit_tol / 2 * 1e3:.3g} um)")
    print(f"engine time {result.timings['total'] * 1e3:.0f} ms; outputs in {staging.out}: "
          + ", ".join(sorted(os.path.basename(p) for p in paths.values())) + ", envelope.png, fit_deviation.png")
    return 0


def cmd_sweep(args):
    from .core import study
    from .report import files, outputs, plots

    data, _ = design_from_args(args)
    data.pop("omega_star", None)
    design = Design.from_dict(data)
    staging = outputs.Staging(args.out)
    results, rows = study.sweep(design, args.omega)
    print(study.table(rows))
    with staging as tmp:
        files.write_sweep_outputs(rows, tmp)
        plots.omega_figure(results, rows, os.path.join(tmp, "omega_study.png"))
    print(f"outputs in {staging.out}: sweep.csv, sweep.json, omega_study.png")
    return 0


def cmd_build(args):
    from .cad import headless

    data, cad = design_from_args(args, headless.CAD_KEYS)
    headless.build(data, cad, args.out, stl=args.stl, flexspline=args.flexspline,
                   wave_generator_body=args.wave_generator_body)
    return 0


class _Parser(argparse.ArgumentParser):
    """Argument errors in one line with a hint, not the whole usage."""

    def error(self, message):
        print(f"error: {message} (see {self.prog} --help)", file=sys.stderr)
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
    sw = sub.add_parser("sweep", help="the omega* study", epilog=_forms_help(), formatter_class=fmt,
                        description="Runs the design at each omega* and prints the comparison table; "
                                    "writes DIR/sweep.csv, DIR/sweep.json and DIR/omega_study.png.")
    _add_design_options(sw)
    sw.add_argument("--omega", type=float, nargs="+", default=list(DEFAULT_OMEGAS), metavar="W",
                    help="omega* values (default " + " ".join(f"{w:g}" for w in DEFAULT_OMEGAS) + ")")
    sw.set_defaults(func=cmd_sweep)
    build = sub.add_parser("build", help="FreeCAD document and STEP/STL of the drive (needs FreeCAD)",
                           epilog=_forms_help(), formatter_class=fmt)
    _add_design_options(build)
    build.add_argument("--stl", action="store_true", help="also write STL files")
    build.add_argument("--flexspline", action="store_true", help="also build the flexspline body")
    build.add_argument("--wave-generator-body", action="store_true", help="also build the wave-generator body")
    build.set_defaults(func=cmd_build)
    return top


def _terminated(signum, frame):
    raise SystemExit(128 + signum)


def main(argv=None):
    """Run one command; every failure is one line on stderr: 2 for bad input or a
    design the engine refuses, 130 on Ctrl-C, 143 on SIGTERM (nothing is written)."""
    args = parser().parse_args(argv)
    signal.signal(signal.SIGTERM, _terminated)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DesignWarning)
        try:
            return args.func(args)
        except DesignError as exc:
            print(f"error: {exc}", file=sys.stderr)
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
            print(f"error: {exc.filename or 'output'}: {exc.strerror or exc}; nothing was written", file=sys.stderr)
            return 2
        finally:
            for message in dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, DesignWarning)):
                print(f"warning: {message}", file=sys.stderr)
