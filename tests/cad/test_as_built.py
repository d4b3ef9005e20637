"""The drive as built meshes as computed: everything is measured on the solids.

The default ring and cup drives are built, their circular spline and round (as made)
flexspline written to STEP and read back (the cup's flexspline taken as built). From
the flexspline solid alone: the bore and the root circle (ring) or the tube wall behind
the teeth (cup) give the neutral layer, the middle of the wall that bends; a section
through the teeth gives the tooth outline in the tooth frame on that neutral layer.
That tooth is then swept with the wave generator (the measured neutral radius,
w0 = omega* m, for a cup the coning law at the section's z) against a section of the
circular-spline solid, densely in phi and refined around the worst angle: no
penetration over 2.5e-4 m anywhere.

Nothing of the engine's envelope, fit or check is used here: the kinematics are the
wave-generator poses, the distances come from dense polylines of the STEP edges.
"""
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.spatial import cKDTree

from .conftest import freecad

App = freecad()
import Part  # noqa: E402

from freecad_harmonic.core import coning  # noqa: E402
from freecad_harmonic.core.kinematics import Cosine, Ellipse  # noqa: E402
from freecad_harmonic.cad import make_harmonic_drive  # noqa: E402
from freecad_harmonic.cad.bodies import TOOTH_FIT  # noqa: E402

#: allowed penetration of the built flexspline into the built circular spline, x m
PENETRATION = 2.5e-4
#: chord error of the polylines of the STEP edges, x m (0.001 um at m = 0.2)
DEFLECTION = 5e-6
#: spacing of the flexspline tooth's points, x m (0.4 um at m = 0.2: their chords lie
#: within 1e-6 m of the curve)
SPACING = 2e-3
#: the depth search's reach, x m: a point farther than that from the circular spline
#: is clear of it (or, inside, deep in it) by more than PENETRATION (0.01 mm at m = 0.2)
REACH = 0.05


def section(shape, z, deflection, within):
    """Points (n, 2) of the shape's cross-section at height z within ``within`` (rad)
    of +Y: every face that spans z and reaches there is cut by the plane z (slicing
    the whole solid costs half a minute), its section edges sampled within
    ``deflection``."""
    r_out = shape.BoundBox.XMax * 1.01
    plane = Part.makePlane(2 * r_out, 2 * r_out, App.Vector(-r_out, -r_out, z))
    x_lim = r_out * math.sin(within)
    pts = []
    for face in shape.Faces:
        bb = face.BoundBox
        if bb.ZMin - 1e-9 <= z <= bb.ZMax + 1e-9 and bb.XMin < x_lim and bb.XMax > -x_lim and bb.YMax > 0:
            for edge in face.section(plane).Edges:
                pts += [(p.x, p.y) for p in edge.discretize(Deflection=deflection)]
    pts = np.array(pts)
    r, t = polar(pts)
    pts = pts[np.abs(t) < within]
    return pts


def rings(points, gap):
    """Split points into radial bands separated by more than ``gap`` (outer first)."""
    r = np.hypot(*points.T)
    order = np.argsort(-r)
    cuts = np.flatnonzero(-np.diff(r[order]) > gap) + 1
    return [points[idx] for idx in np.split(order, cuts)]


def polar(p):
    """Radius and polar angle clockwise from +Y."""
    p = np.asarray(p, dtype=float).reshape(-1, 2)
    return np.hypot(p[:, 0], p[:, 1]), np.arctan2(p[:, 0], p[:, 1])


class CircularSplineBoundary:
    """The circular spline's toothed bore near +Y as a polar graph r(theta) (the tooth
    space is one: each ray meets it once), sampled within DEFLECTION m."""

    def __init__(self, wire_points, pitch, module):
        r, t = polar(wire_points)
        keep = np.abs(t) < 2.5 * pitch
        order = np.argsort(t[keep])
        self.p = wire_points[keep][order]
        self.r, self.t = r[keep][order], t[keep][order]
        self.tree = cKDTree(self.p)
        # beyond REACH of every vertex a point is REACH - (half the longest segment)
        # from the polyline at least: its depth is then given as +-REACH (the sign
        # exact), which the sweep's maximum and its verdict never take for a real one
        self.reach = max(REACH * module, 2 * np.hypot(*np.diff(self.p, axis=0).T).max())

    def depth(self, q):
        """Signed distance of points q into the material (positive: inside, beyond
        r(theta)), to the nearest of the two segments at the nearest vertex; +-reach
        for points farther than that from every vertex (the KD-tree stops there)."""
        r, t = polar(q)
        inside = r > np.interp(t, self.t, self.r)
        out = np.where(inside, self.reach, -self.reach)
        dist, j = self.tree.query(q, distance_upper_bound=self.reach)
        near = np.isfinite(dist)
        q, j = q[near], j[near]
        best = np.full(len(q), np.inf)
        for a, b in ((j - 1, j), (j, j + 1)):
            a, b = np.clip(a, 0, len(self.p) - 1), np.clip(b, 0, len(self.p) - 1)
            pa, ab = self.p[a], self.p[b] - self.p[a]
            u = np.clip(np.einsum("ij,ij->i", q - pa, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1)
            best = np.minimum(best, np.hypot(*(q - pa - u[:, None] * ab).T))
        out[near] = np.where(inside[near], best, -best)
        return out


def sweep(tooth, wg, boundary, module, count=1801):
    """Largest depth of the placed tooth in the circular spline over phi in
    [-90, 90] deg: sampled, then refined around the worst samples (bounded)."""
    def worst(phi):
        pose = wg.pose(np.atleast_1d(phi))
        c, s = np.cos(pose.psi)[:, None], np.sin(pose.psi)[:, None]
        x = tooth[None, :, 0] * c + tooth[None, :, 1] * s + (pose.rho * np.sin(pose.gamma))[:, None]
        y = -tooth[None, :, 0] * s + tooth[None, :, 1] * c + (pose.rho * np.cos(pose.gamma))[:, None]
        d = boundary.depth(np.column_stack([x.ravel(), y.ravel()])).reshape(x.shape)
        return d.max(axis=1)

    phi = np.linspace(-np.pi / 2, np.pi / 2, count)
    sampled = np.concatenate([worst(chunk) for chunk in np.array_split(phi, 40)])
    best = sampled.max()
    step = phi[1] - phi[0]
    for k in np.argsort(sampled)[-6:]:
        res = minimize_scalar(lambda f: -worst(f)[0], bounds=(phi[k] - step, phi[k] + step), method="bounded",
                              options={"xatol": 1e-9})
        best = max(best, -res.fun)
    return best


def built(doc, tmp_path, through_step=("cs", "fs"), **props):
    """(feature, design, circular spline, flexspline): the solids written to STEP and
    read back (those named in ``through_step``; the others as the feature built them)."""
    obj = make_harmonic_drive(doc, ShowFlexspline=True, FlexsplineDeformed=False, **props)
    assert obj.Status.startswith("ok"), obj.Status
    solids = {}
    for name, shape in (("cs", obj.Shape), ("fs", doc.getObject(obj.FlexsplineBody).Shape)):
        solids[name] = shape
        if name in through_step:
            path = str(tmp_path / f"{name}.step")
            shape.exportStep(path)
            solids[name] = Part.read(path)
    cs, fs = solids["cs"], solids["fs"]
    assert cs.isValid() and fs.isValid() and len(fs.Solids) == 1
    return obj, obj.Proxy.result(obj).design, cs, fs


def _tooth(outer, r_n, z_flex, module):
    """Tooth 0 of a section's outer polyline in its tooth frame on the neutral radius."""
    r, t = polar(outer)
    one = outer[np.abs(t) <= math.pi / z_flex]
    one = one[np.argsort(polar(one)[1])]  # a polar graph about the axis: in order
    keep = [0]
    for k in range(1, len(one)):  # points at least SPACING m apart (several faces meet)
        if math.dist(one[k], one[keep[-1]]) >= SPACING * module:
            keep.append(k)
    return one[keep] - [0.0, r_n]


def _wg(design, r_n, omega):
    args = (r_n, omega * design.module, design.z_flex, design.z_circular)
    if design.wave_generator == "cosine":
        return Cosine(*args)
    from freecad_harmonic.core.kinematics import ellipse_b
    return Ellipse(*args, b=ellipse_b(r_n + omega * design.module, 2 * np.pi * r_n))


# the ring on FreeCAD 1.0, the cup on 0.20: each version's solids measured once a suite
# (tests/conftest.py, once_on); a run of one version alone takes both
@pytest.mark.once_on("1.0")
def test_default_ring_as_built_meshes_without_penetration(doc, tmp_path):
    obj, d, cs, fs = built(doc, tmp_path)
    m, w = d.module, d.face_width
    defl = DEFLECTION * m
    outer, bore = rings(section(fs, w / 2, defl, 2.5 * d.pitch_angle), 0.5 * d.rim)
    r_bore, r_root = polar(bore)[0], polar(outer)[0].min()
    assert np.ptp(r_bore) < 1e-6 * m  # the bore is round as made
    r_n = 0.5 * (r_bore.mean() + r_root)  # the middle of the rim that bends
    # the kinematics' neutral layer is the body's, to within half the flexspline tooth's
    # one-sided fit (its B-spline lies up to bodies.TOOTH_FIT m inside the outline)
    assert r_n == pytest.approx(d.r_m, abs=0.5 * TOOTH_FIT * m)
    assert d.r_f - r_n > 1.5 * m  # 2 m below the pitch circle, not on it
    boundary = CircularSplineBoundary(rings(section(cs, w / 2, defl, 3 * d.pitch_angle), 2 * m)[-1],
                                      d.pitch_angle, m)
    depth = sweep(_tooth(outer, r_n, d.z_flex, m), _wg(d, r_n, d.omega_star), boundary, m)
    assert depth < PENETRATION * m, f"the built flexspline penetrates the built circular spline by {depth * 1e3:.4f} um"


@pytest.mark.once_on("0.20")
def test_default_cup_as_built_meshes_without_penetration_at_every_section(doc, tmp_path):
    # the cup's flexspline as built: its STEP (97 MB of ruled polyline faces) took 18.5 s
    # to read, and test_flexbody reads a smaller cup's back
    obj, d, cs, fs = built(doc, tmp_path, ("cs",), BodyType="cup", Sections=5)
    m, w = d.module, d.face_width
    defl = DEFLECTION * m
    tube_z = w - d.length + 0.5 * (d.length - w)  # half-way between the diaphragm and the teeth
    outer, inner = rings(section(fs, tube_z, defl, 0.5), 0.5 * d.wall)
    r_n = 0.5 * (polar(outer)[0].mean() + polar(inner)[0].mean())  # the middle of the tube wall
    assert r_n == pytest.approx(d.r_m, abs=1e-6 * m)  # round arcs: exact
    boundary = CircularSplineBoundary(rings(section(cs, w / 2, defl, 3 * d.pitch_angle), 2 * m)[-1],
                                      d.pitch_angle, m)
    rows = obj.Proxy.result(obj).figures["sections"]
    for row in rows:
        z = row["z"] - (d.length - w)  # the drive's frame: the tooth ring over 0 .. b
        z = min(max(z, 1e-6 * w), w * (1 - 1e-6))
        tooth_outer = rings(section(fs, z, defl, 2.5 * d.pitch_angle), 0.5 * d.rim)[0]
        omega = float(coning.omega_at(d, row["z"]))
        depth = sweep(_tooth(tooth_outer, r_n, d.z_flex, m), _wg(d, r_n, omega), boundary, m)
        assert depth < PENETRATION * m, f"section {row['index']} penetrates by {depth * 1e3:.4f} um"
