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


def _dxf_points(entity, sagitta):
    """Points along an ARC or LINE entity (ezdxf's own geometry)."""
    if entity.dxftype() == "LINE":
        return np.array([tuple(entity.dxf.start)[:2], tuple(entity.dxf.end)[:2]])
    return np.array([tuple(p)[:2] for p in entity.flattening(sagitta)])


def _chains_close(entities, tol):
    """Every end point of the bore's entities meets exactly one other end point."""
    ends = []
    for e in entities:
        pts = (_dxf_points(e, 1.0) if e.dxftype() == "LINE" else
               np.array([tuple(e.start_point)[:2], tuple(e.end_point)[:2]]))
        ends += [pts[0], pts[-1]]
    ends = np.array(ends)
    from scipy.spatial import cKDTree
    tree = cKDTree(ends)
    counts = np.array([len(tree.query_ball_point(p, tol)) for p in ends])
    return bool(np.all(counts == 2))


def test_edm_dxf_is_arcs_within_the_tolerance_and_closed(tmp_path):
    """bore_edm.dxf read back with ezdxf: only ARC and LINE entities on BORE; their ends
    meet two by two (one closed bore); on tooth space 0 every point of the exact
    profile lies within the tolerance of the arcs and every point of the arcs within
    the tolerance of the profile (shapely distances, both ways); a looser tolerance
    takes fewer arcs."""
    import ezdxf
    from shapely.geometry import LineString, MultiLineString, Point

    from freecad_harmonic.core import profile

    for design, tol in ((Design(), 1e-3), (Design(module=1.0, z_flex=100, z_circular=102), 2e-3)):
        res = run_design(design)
        paths = profile_export.export(res, str(tmp_path), outer_radius=design.r_g * 1.2, edm_tolerance=tol)
        msp = ezdxf.readfile(paths["edm_dxf"]).modelspace()
        bore = list(msp.query("*[layer=='BORE']"))
        assert {e.dxftype() for e in bore} <= {"ARC", "LINE"}
        assert len(bore) % design.z_circular == 0
        assert _chains_close(bore, 1e-7)
        # tooth space 0: the entities whose points all lie within half a pitch of +Y
        # (its tip arcs reach into the next spaces: they are checked on the tip circle)
        half = design.pitch_angle / 2
        sag = tol / 100
        own = []
        for e in bore:
            pts = _dxf_points(e, sag)
            if np.all(np.abs(np.arctan2(pts[:, 0], pts[:, 1])) < half + 1e-9):
                own.append(pts)
        arcs_0 = MultiLineString([LineString(p) for p in own if len(p) > 1])
        exact = profile.sample(res.pieces[1:-1], 256)  # the flanks, densely
        worst_exact = max(arcs_0.distance(Point(p)) for p in exact[::3])
        curve = LineString(exact)
        worst_arcs = max(curve.distance(Point(q)) for p in own for q in p[::2])
        assert worst_exact <= tol * 1.01 + sag and worst_arcs <= tol * 1.01 + sag, (worst_exact, worst_arcs, tol)
        assert worst_exact > tol / 50  # the chain is no finer than it needs to be
        tips = [e for e in bore if e.dxftype() == "ARC" and abs(e.dxf.radius - res.pieces[0].radius) < 1e-9
                and np.hypot(*tuple(e.dxf.center)[:2]) < 1e-12]
        assert len(tips) == design.z_circular
        loose = profile_export.write_edm_dxf(str(tmp_path / "loose.dxf"), res.pieces, design.z_circular, 10 * tol)
        assert loose < len(bore)


def test_edm_tolerance_is_checked_against_the_module():
    import pytest

    from freecad_harmonic.core import arcs
    from freecad_harmonic.core.errors import DesignError

    assert arcs.check_tolerance(0.0, 0.2) == 0.2 / arcs.EDM_DIVISOR
    for bad in (1e-9, 1.0, -0.001):
        with pytest.raises(DesignError, match=r"edm_tolerance.*allowed 0 .* m <= edm_tolerance <="):
            arcs.check_tolerance(bad, 0.2)
