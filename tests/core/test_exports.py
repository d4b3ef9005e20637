"""Drawing exports of the bore: the files hold the profile, patterned and closed."""
import math
import re

import numpy as np

from freecad_harmonic.core import Design, run_design
from freecad_harmonic.report import profile_export


def test_dxf_holds_the_exact_curves_on_a_layer(tmp_path):
    """bore.dxf read back with ezdxf: per tooth space one ARC per tip arc and one SPLINE
    per flank curve on layer BORE; points of the splines (ezdxf's own evaluation)
    lie on the engine's profile, turned into their tooth space."""
    import ezdxf
    res = run_design(Design())
    paths = profile_export.export(res, str(tmp_path), outer_radius=22.22)
    doc = ezdxf.readfile(paths["dxf"])
    msp = doc.modelspace()
    z = res.design.z_circular
    flanks = sum(type(p).__name__ == "Flank" for p in res.pieces)
    arcs = len(res.pieces) - flanks
    assert len(msp.query("SPLINE[layer=='BORE']")) == z * flanks
    assert len(msp.query("ARC[layer=='BORE']")) == z * arcs
    circle = msp.query("CIRCLE[layer=='OUTER']")
    assert len(circle) == 1 and circle[0].dxf.radius == 22.22
    assert doc.units == ezdxf.units.MM
    period = res.design.pitch_angle
    prof = res.profile
    th_p, r_p = np.arctan2(prof[:, 0], prof[:, 1]), np.hypot(*prof.T)
    pts = np.array([(p.x, p.y) for sp in list(msp.query("SPLINE"))[::37] for p in sp.construction_tool().approximate(50)])
    th = (np.arctan2(pts[:, 0], pts[:, 1]) + period / 2) % period - period / 2
    assert np.max(np.abs(np.hypot(*pts.T) - np.interp(th, th_p, r_p))) < 2e-4


def test_polyline_dxf_svg_csv_hold_the_patterned_bore(tmp_path):
    res = run_design(Design())
    paths = profile_export.export(res, str(tmp_path), outer_radius=22.22, polyline=True)
    text = open(paths["polyline_dxf"]).read().split("\n")
    xs = [float(text[i + 1]) for i in range(len(text) - 1) if text[i] == "10"][1:]  # skip POLYLINE's own
    ys = [float(text[i + 1]) for i in range(len(text) - 1) if text[i] == "20"][1:]
    n = text.count("VERTEX")
    pts = np.column_stack([xs[:n], ys[:n]])
    # every vertex lies on the profile's polar curve, in every tooth space
    period = res.design.pitch_angle
    th = (np.arctan2(pts[:, 0], pts[:, 1]) + period / 2) % period - period / 2
    prof = res.profile
    r_prof = np.interp(th, np.arctan2(prof[:, 0], prof[:, 1]), np.hypot(*prof.T))
    assert np.max(np.abs(np.hypot(*pts.T) - r_prof)) < 2e-4  # polar interpolation on steep flanks
    assert n % res.design.z_circular == 0
    assert "CIRCLE" in text and "22.220000000" in text
    svg = open(paths["svg"]).read()
    assert len(re.findall(r"L ", svg)) == n - 1
    csv = np.loadtxt(paths["csv"], delimiter=",", skiprows=1)
    assert np.allclose(csv[0], csv[-1]) and len(csv) == n + 1
    # the polyline keeps the area of the dense profile pattern (chord error only)
    def area(p):
        return 0.5 * abs(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1)))
    dense = []
    for k in range(res.design.z_circular):
        a = 2 * math.pi * k / res.design.z_circular
        c, s = math.cos(a), math.sin(a)
        dense.append(np.column_stack([prof[:-1, 0] * c + prof[:-1, 1] * s, -prof[:-1, 0] * s + prof[:-1, 1] * c]))
    assert abs(area(pts) / area(np.vstack(dense)) - 1) < 1e-6
