"""The root-stress formula's weights (core.tooth_root.ROOT_FIT), fitted again from CalculiX:

    /usr/bin/python3 tools/fit_root.py            # about 8 minutes on 2 cores, none when cached

The designs and the heights are the tooth compliance's (tools/fit_tooth.py: FIT, the
designs fitted on, CHECK, designs kept out, SHARES of the tooth height), each with
designs drawn by the CalculiX test's law (:func:`drawn`: any built-in form, m 0.2 to 1,
Z_F 80 to 320, rim 0.6 to 5 m; ten for the fit, fourteen kept out), and so are the
CalculiX runs (cad.fem_checks.tooth_checks gives the compliance and the root stress
in the same steps; the FEM cache, FH_FEM_CACHE, serves either script the other's
runs). The weights are those that make the root-stress formula's relative errors over
FIT least in the squares (scipy's least_squares; the formula is not linear in its
fillet exponent). The script prints the weights, the errors over FIT and CHECK with the
present weights and the new ones, and one line a design.
"""
import json
import math
import os
import sys

import numpy as np
from scipy.optimize import least_squares

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from fit_tooth import CHECK, FIT, SHARES, arrays, gathered  # noqa: E402

from freecad_harmonic.cad import fem_checks  # noqa: E402
from freecad_harmonic.core import Design, run_design, tooth_root  # noqa: E402


def drawn(seed, count):
    """``count`` designs drawn by the CalculiX test's law from numpy's generator ``seed``."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        form = str(rng.choice(["double_arc", "involute", "s_tooth", "tri_arc"]))
        module, z_flex = float(rng.uniform(0.2, 1.0)), int(rng.integers(40, 161)) * 2
        out.append({"module": module, "z_flex": z_flex, "z_circular": z_flex + 2, "tooth": {"form": form},
                    "rim_thickness": float(rng.uniform(0.6, 5.0)) * module})
    return out


FIT_ROOT = FIT + drawn(0, 10)
CHECK_ROOT = CHECK + drawn(7, 14)


def points(design_keys):
    """[(the formula's parts (5,), CalculiX's root stress MPa/N, share)] of one design at SHARES."""
    r = run_design(Design(**design_keys))
    d, o = r.design, np.asarray(r.outline)
    height = np.ptp(o[:, 1])
    checks = fem_checks.tooth_checks(d, o, [s * height for s in SHARES])
    return [(tooth_root.root_terms(d, math.radians(c["alpha_deg"]), c["height_mm"], o), c["root_stress"]["fem"], s)
            for s, c in zip(SHARES, checks)]


def main():
    fit_rows, check_rows = gathered(points, FIT_ROOT, CHECK_ROOT)
    parts, fem = arrays(fit_rows)
    fitted = least_squares(lambda w: tooth_root.combined(parts, w) / fem - 1, np.asarray(tooth_root.ROOT_FIT)).x
    print("parts:", ", ".join(tooth_root.ROOT_TERMS))
    print("fitted weights:", ", ".join(f"{w:.4f}" for w in fitted))
    for name, rows in (("FIT", fit_rows), ("CHECK", check_rows)):
        p, f = arrays(rows)
        for label, w in (("present", np.asarray(tooth_root.ROOT_FIT)), ("fitted", fitted)):
            e = tooth_root.combined(p, w) / f - 1
            print(f"{name} with the {label} weights: {e.min() * 100:+.1f} % to {e.max() * 100:+.1f} % "
                  f"(rms {np.sqrt(np.mean(e ** 2)) * 100:.1f} %)")
    for name, designs, rows in (("FIT", FIT_ROOT, fit_rows), ("CHECK", CHECK_ROOT, check_rows)):
        for keys, design in zip(designs, rows):
            e = tooth_root.combined(np.array([p[0] for p in design])) / [p[1] for p in design] - 1
            print(f"{name} {json.dumps(keys)}: " + " ".join(f"{p[2]:g} {x * 100:+.1f}" for p, x in zip(design, e)))


if __name__ == "__main__":
    main()
