"""The arc chains of bore_edm.dxf (core.arcs) against shapely's distances, over random
smooth curves and the documented tolerance range."""
import math

import numpy as np
from hypothesis import given, settings, strategies as st
from shapely.geometry import LineString, MultiLineString, Point

from freecad_harmonic.core import arcs
from freecad_harmonic.core.fitting import FitCurve, evaluate


def _polyline(seg, sagitta):
    return arcs.segment_points(seg, sagitta)


@st.composite
def curves(draw):
    """A clamped cubic B-spline of 4 to 9 poles that turns less than 170 deg between
    neighbouring poles (a flank-like curve), scaled to a module-sized length."""
    n = draw(st.integers(4, 9))
    scale = draw(st.sampled_from([0.05, 0.2, 1.0, 5.0]))
    heading = draw(st.floats(-math.pi, math.pi))
    pts = [np.zeros(2)]
    for _ in range(n - 1):
        heading += draw(st.floats(-1.2, 1.2))
        step = draw(st.floats(0.2, 1.0)) * scale
        pts.append(pts[-1] + step * np.array([math.cos(heading), math.sin(heading)]))
    inner = np.linspace(0, 1, n - 2)[1:-1]
    knots = np.concatenate([[0.0] * 4, inner, [1.0] * 4])
    return FitCurve(3, knots, np.array(pts)), scale


@settings(max_examples=40, deadline=None)
@given(curves(), st.floats(1e-4, 0.05))
def test_arc_chain_stays_within_the_tolerance_both_ways(case, rel):
    """Every point of the curve within tol of the chain and every point of the chain
    within tol of the curve (shapely); the chain starts and ends on the curve's ends
    and is tangent-continuous."""
    curve, scale = case
    tol = rel * scale
    chain = arcs.arc_chain(curve, tol)
    dense = evaluate(curve, np.linspace(0, 1, 4001))
    sag = tol / 200
    lines = MultiLineString([LineString(_polyline(s, sag)) for s in chain])
    exact = LineString(dense)
    assert max(lines.distance(Point(p)) for p in dense[::4]) <= tol * 1.02 + sag
    assert max(exact.distance(Point(q)) for s in chain for q in _polyline(s, sag)[::3]) <= tol * 1.02 + sag
    assert np.allclose(chain[0].start, dense[0], atol=1e-12) and np.allclose(chain[-1].end, dense[-1], atol=1e-12)
    for a, b in zip(chain[:-1], chain[1:]):
        assert np.allclose(a.end, b.start, atol=1e-12 * scale)
        ta, tb = _tangent(a, "end"), _tangent(b, "start")
        assert ta @ tb > 1 - 1e-6


def _tangent(seg, where):
    if isinstance(seg, arcs.LineSeg):
        d = seg.end - seg.start
        return d / np.hypot(*d)
    p = seg.end if where == "end" else seg.start
    r = p - seg.centre
    t = np.array([-r[1], r[0]]) if seg.ccw else np.array([r[1], -r[0]])
    return t / np.hypot(*t)


def test_a_circle_is_one_biarc_of_its_own_radius():
    """A quarter circle (rational form approximated by a dense cubic interpolation) is
    held by arcs of its radius: analytic limit of the biarc."""
    from scipy.interpolate import make_interp_spline
    a = np.linspace(0, math.pi / 2, 200)
    spline = make_interp_spline(np.linspace(0, 1, 200), np.column_stack([np.cos(a), np.sin(a)]), k=3)
    chain = arcs.arc_chain(FitCurve(3, spline.t, spline.c), 1e-6)
    assert all(isinstance(s, arcs.ArcSeg) and abs(s.radius - 1) < 1e-5 and np.hypot(*s.centre) < 1e-5
               for s in chain)
    assert len(chain) <= 4
