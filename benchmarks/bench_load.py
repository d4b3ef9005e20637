"""Load analysis timings: the torque curve, the rating, the transmission error over
one mesh period and a turn, the CalculiX compliance checks, and the dense-outline
path. Prints its figures (median of runs); record them with machine and date in
docs/BENCHMARKS.md.

    /usr/bin/python3 benchmarks/bench_load.py
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from bench_engine import median_ms  # noqa: E402  (this folder is on the path of a script run here)
from freecad_harmonic.core import Design, bearing, coning, load, ratings, rims, run_design  # noqa: E402


def median_time(fn, runs):
    """Median wall time (s) of ``runs`` calls (bench_engine's timer)."""
    return median_ms(fn, runs) / 1e3


def main():
    r = run_design(Design())
    d, curves = r.design, coning.working_curves(r)
    torques = np.linspace(0, 60000, 13)
    print(f"torque curve, 13 torques at one psi: {median_time(lambda: load.torque_curve(d, r.outline, curves, torques), 7):.3f} s")
    print(f"rating (ratcheting, fatigue, contact by bisection): "
          f"{median_time(lambda: ratings.mesh_of(r).rating(), 5):.3f} s")
    print(f"transmission error, 61 positions over one mesh period: "
          f"{median_time(lambda: load.transmission_error(d, r.outline, curves, 30000.0), 3):.2f} s")
    print(f"transmission error, 181 positions: "
          f"{median_time(lambda: load.transmission_error(d, r.outline, curves, 30000.0, count=181), 1):.2f} s")
    arcsec = np.degrees(load.transmission_error(d, r.outline, curves, 30000.0, count=181)[1]) * 3600
    print(f"   its peak to peak {np.ptp(arcsec):.4f} arcsec, the largest step between two neighbouring "
          f"positions {np.abs(np.diff(arcsec)).max():.4f} arcsec (a contact that jumps shows as a step)")
    held = bearing.of(d)
    print(f"bearing's give at W = 400 N (ball loads by Newton's method, both ball positions): "
          f"{median_ms(lambda: bearing.give(held, 400.0), 21):.2f} ms; the same ball loads by L-BFGS-B on the "
          f"complementary energy: {median_ms(lambda: bearing.ball_loads_by_energy(held, 400.0), 5):.1f} ms a position")
    root = r.figures["circular_spline_root_radius"]
    print(f"the rim's annulus series (default): {median_ms(lambda: rims.radial_compliance(d, root), 21):.2f} ms")
    dense = np.linspace(-0.3, 0.3, 10001)
    pts = np.column_stack([dense, 0.32 * np.cos(np.pi * dense / 0.6) ** 2 - 0.18]).tolist()
    dd = Design.from_dict({"tooth": {"form": "custom", "points": pts}})
    print(f"run_design of a 10,001-point custom outline (simplified to {len(dd.outline())} points, the given one "
          f"checked): {median_time(lambda: run_design(dd), 3):.2f} s")
    s_f = load.root_thickness(d.outline())
    print(f"layer factor of the rim (uncached): {median_ms(lambda: load.layer_factor.__wrapped__(d.rim, s_f), 7):.2f} ms")
    print(f"slide factor of the rim (uncached): {median_ms(lambda: load.slide_factor.__wrapped__(d.rim, s_f), 7):.2f} ms")
    five = run_design(Design(body_type="cup", sections=5))
    sections = coning.load_sections(five)
    fc = coning.working_curves(five)
    print(f"cup of 5 sections, torque curve of 13 torques: "
          f"{median_time(lambda: load.torque_curve(five.design, five.outline, fc, torques, 0.0, sections), 3):.3f} s")
    print(f"cup of 5 sections, transmission error at 61 positions: "
          f"{median_time(lambda: load.transmission_error(five.design, five.outline, fc, 30000.0, sections=sections), 1):.2f} s")
    print(f"cup of 5 sections, transmission error at 181 positions: "
          f"{median_time(lambda: load.transmission_error(five.design, five.outline, fc, 30000.0, count=181, sections=sections), 1):.2f} s")
    try:
        from freecad_harmonic.cad import fem_checks
    except ImportError:
        return
    import tempfile

    cup = run_design(Design(body_type="cup"))
    root = cup.figures["circular_spline_root_radius"]
    with tempfile.TemporaryDirectory() as cache:
        os.environ[fem_checks.CACHE_ENV] = cache  # a cold cache, then the same checks again
        for name, fn in (("rim", lambda: fem_checks.rim_check(cup.design, root)),
                         ("tube", lambda: fem_checks.tube_check(cup.design)),
                         ("tooth", lambda: fem_checks.tooth_check(cup.design, cup.outline))):
            print(f"FEM check {name}: {median_time(fn, 1):.1f} s, again from the cache {median_time(fn, 1):.2f} s")
        os.environ[fem_checks.CACHE_ENV] = ""
        height = np.ptp(cup.outline[:, 1])
        flank = [s * height for s in (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95)]
        print(f"FEM tooth at 8 heights (one mesh, a CalculiX step each): "
              f"{median_time(lambda: fem_checks.tooth_checks(cup.design, cup.outline, flank), 1):.1f} s")


if __name__ == "__main__":
    main()
