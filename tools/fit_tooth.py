"""The tooth formula's weights (core.load.TOOTH_FIT), fitted again from CalculiX:

    /usr/bin/python3 tools/fit_tooth.py            # about 8 minutes on 2 cores

For every design of FIT (the designs the weights were fitted on) and CHECK (designs
kept out of the fit, to see how it carries over), the CalculiX tooth model
(cad.fem_checks.tooth_checks: one mesh a design, one step a height) gives the
flexspline tooth's compliance at SHARES of its height; core.load.tooth_terms gives the
formula's five terms at the same points. The weights are those that make the largest
relative error over FIT smallest (a linear programme: minimise t subject to
|sum_j w_j c_j / c_FEM - 1| <= t, w >= 0; scipy's linprog). The script prints the
weights, the largest errors over FIT and CHECK with the formula's present weights and
with the new ones, and one line a design. Gmsh and CalculiX must be installed (they are
on the machines .ci/run prepares); the FEM cache (FH_FEM_CACHE) is used as everywhere.
"""
import json
import math
import os
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from freecad_harmonic.cad import fem_checks  # noqa: E402
from freecad_harmonic.core import Design, load, run_design  # noqa: E402

M = 0.2  # the default module (mm): rims below are given in mm, as multiples of it
FIT = [
    {}, {"rim_thickness": 0.6 * M}, {"rim_thickness": 1 * M}, {"rim_thickness": 3 * M}, {"rim_thickness": 5 * M},
    {"tooth": {"form": "involute"}},
    {"tooth": {"form": "involute", "pressure_angle": 30, "root_fillet": 0.1}, "rim_thickness": 1 * M},
    {"tooth": {"form": "involute", "pressure_angle": 15}, "rim_thickness": 3 * M},
    {"tooth": {"form": "s_tooth"}}, {"tooth": {"form": "tri_arc"}, "rim_thickness": 1.5 * M},
    {"module": 0.5, "z_flex": 60, "z_circular": 62},
    {"module": 0.3, "z_flex": 300, "z_circular": 302, "rim_thickness": 0.9},
    {"tooth": {"form": "double_arc", "addendum": 0.6, "dedendum": 0.8}},
    {"tooth": {"form": "double_arc", "addendum": 1.0, "dedendum": 1.2}, "rim_thickness": 4 * M},
    {"tooth": {"form": "involute", "addendum": 0.8, "dedendum": 1.0}, "rim_thickness": 0.8 * M},
    {"tooth": {"form": "s_tooth"}, "rim_thickness": 4 * M}, {"tooth": {"form": "tri_arc"}, "rim_thickness": 0.8 * M},
    {"tooth": {"form": "involute", "pressure_angle": 25}, "rim_thickness": 2.5 * M}, {"body_type": "cup"},
]
CHECK = [
    {"tooth": {"form": "involute", "pressure_angle": 22}, "rim_thickness": 1.5 * M},
    {"tooth": {"form": "double_arc", "addendum": 0.9, "dedendum": 1.1}, "rim_thickness": 2.5 * M},
    {"tooth": {"form": "tri_arc"}, "rim_thickness": 3 * M}, {"tooth": {"form": "s_tooth"}, "rim_thickness": 0.8 * M},
    {"module": 1.0, "z_flex": 100, "z_circular": 102},
    {"body_type": "cup", "module": 0.25, "z_flex": 160, "z_circular": 162},
    {"tooth": {"form": "involute", "pressure_angle": 18, "addendum": 0.9}, "rim_thickness": 0.7 * M},
    {"module": 0.4, "z_flex": 250, "z_circular": 252, "rim_thickness": 1.6},
]
#: the contact heights, as shares of the tooth height (the loaded pairs of the built-in
#: forms touch at 0.5 to 0.97 of it)
SHARES = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95)


def points(design_keys):
    """[(terms (5,), FEM compliance mm/N, share)] of one design at SHARES."""
    r = run_design(Design(**design_keys))
    d, o = r.design, np.asarray(r.outline)
    height = np.ptp(o[:, 1])
    checks = fem_checks.tooth_checks(d, o, [s * height for s in SHARES])
    return [(load.tooth_terms(d, c["height_mm"], math.radians(c["alpha_deg"]), o, depth=d.rim).tolist(), c["fem"], s)
            for s, c in zip(SHARES, checks)]


def minimax(terms, fem):
    """Weights w >= 0 minimising max |terms w / fem - 1|, and that maximum."""
    from scipy.optimize import linprog

    a = terms / fem[:, None]
    n, k = a.shape
    ones = np.ones((n, 1))
    res = linprog(np.r_[np.zeros(k), 1.0], A_ub=np.block([[a, -ones], [-a, -ones]]),
                  b_ub=np.r_[np.ones(n), -np.ones(n)], bounds=[(0, None)] * (k + 1))
    return res.x[:k], res.x[k]


def gathered(points, fit, check):
    """(points of each design of ``fit``, of each of ``check``), on every core."""
    with ProcessPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        return list(pool.map(points, fit)), list(pool.map(points, check))


def arrays(rows):
    """(formula parts (n, k), FEM figures (n,)) of every point of the designs' ``rows``."""
    flat = [p for design in rows for p in design]
    return np.array([p[0] for p in flat]), np.array([p[1] for p in flat])


def main():
    fit_rows, check_rows = gathered(points, FIT, CHECK)
    terms, fem = arrays(fit_rows)
    weights, worst = minimax(terms, fem)
    print("terms:", ", ".join(load.TOOTH_TERMS))
    print("fitted weights:", ", ".join(f"{w:.3f}" for w in weights), f"(largest error over FIT {worst * 100:.1f} %)")
    for name, rows in (("FIT", fit_rows), ("CHECK", check_rows)):
        t, f = arrays(rows)
        for label, w in (("present", np.asarray(load.TOOTH_FIT)), ("fitted", weights)):
            e = t @ w / f - 1
            print(f"{name} with the {label} weights: {e.min() * 100:+.1f} % to {e.max() * 100:+.1f} % "
                  f"(rms {np.sqrt(np.mean(e ** 2)) * 100:.1f} %)")
    for name, designs, rows in (("FIT", FIT, fit_rows), ("CHECK", CHECK, check_rows)):
        for keys, design in zip(designs, rows):
            e = [p[0] @ np.asarray(load.TOOTH_FIT) / p[1] - 1 for p in design]
            print(f"{name} {json.dumps(keys)}: " + " ".join(f"{p[2]:g} {x * 100:+.1f}" for p, x in zip(design, e)))


if __name__ == "__main__":
    main()
