"""Engine results as OCC geometry.

Angles: the engine measures theta clockwise from +Y; FreeCAD's arcs use the
counter-clockwise angle from +X, a = pi/2 - theta. All in the drive's XY plane.
"""
import math

import numpy as np
import FreeCAD as App
import Part

from ..core.profile import Arc


def bspline(curve):
    """Part.BSplineCurve from a FitCurve, built from its poles, knots and degree."""
    knots, mults = np.unique(np.asarray(curve.knots), return_counts=True)
    spline = Part.BSplineCurve()
    poles = [App.Vector(float(x), float(y), 0.0) for x, y in curve.poles]
    spline.buildFromPolesMultsKnots(poles, [int(v) for v in mults], [float(k) for k in knots], False,
                                    int(curve.degree))
    return spline


def arc(radius, theta0, theta1):
    """Part.ArcOfCircle about the origin between engine angles theta0 and theta1."""
    a0, a1 = math.pi / 2 - theta1, math.pi / 2 - theta0
    if a1 < a0:
        a0, a1 = a1, a0
    return Part.ArcOfCircle(Part.Circle(App.Vector(), App.Vector(0, 0, 1), radius), a0, a1)


def geometries(pieces):
    """The tooth space's curves, in order (arcs and B-spline flanks)."""
    return [arc(p.radius, p.theta0, p.theta1) if isinstance(p, Arc) else bspline(p.curve) for p in pieces]


#: tooth spaces (or teeth) per sector of a prism's end faces, see :func:`sector_prism`:
#: one. The shape check of a planar face intersects its boundary edges pairwise, span by
#: span: measured on the default flexspline (teeth of 64 spans), 1 tooth a sector builds
#: in 2.8 s and checks in 0.6 s, 2 teeth a sector 30 s and 28 s.
SECTOR = 1


def joined(curves):
    """One B-spline curve through consecutive curves (exact: arcs become rational
    B-splines, knots of multiplicity = degree at the junctions), whatever the
    parameter direction of each. The chain starts at the end of the first curve
    that is not shared with the second."""
    splines = []
    for c in curves:
        if isinstance(c, Part.BSplineCurve):
            splines.append(c.copy())
        else:
            splines.append(c.toBSpline(c.FirstParameter, c.LastParameter))
    if len(splines) > 1:
        a, b = splines[0], splines[1]
        if min((a.StartPoint - b.StartPoint).Length, (a.StartPoint - b.EndPoint).Length) < \
                min((a.EndPoint - b.StartPoint).Length, (a.EndPoint - b.EndPoint).Length):
            a.reverse()
    out = splines[0]
    for c in splines[1:]:
        if (c.StartPoint - out.EndPoint).Length > (c.EndPoint - out.EndPoint).Length:
            c.reverse()
        if not out.join(c):
            raise RuntimeError("B-spline join failed")
    return out


def tooth_space_curve(pieces):
    """The tooth space (tip arc, flanks, tip arc) as one exact B-spline, polar order."""
    return joined(geometries(pieces))


def _rotated(curve, degrees):
    c = curve.copy()
    c.rotate(App.Placement(App.Vector(), App.Rotation(App.Vector(0, 0, 1), degrees)))
    return c


def _line(a, b):
    return Part.LineSegment(a, b).toShape()


def lifted(curves, z):
    """Edges of curves (or copies of edges) moved to height z."""
    out = []
    for c in curves:
        e = c.copy() if isinstance(c, Part.Shape) else c.toShape()
        e.translate(App.Vector(0, 0, z))
        out.append(e)
    return out


def _cap(oe, ie, z, flip):
    """Planar sector face at height z between the outer and inner edge chains, their
    ends joined by straight lines; ``flip`` reverses the wire (see :func:`_flip`)."""
    a0, a1 = _chain_ends(oe)
    b0, b1 = _chain_ends(ie)
    wire = Part.Wire(oe + [_line(a1, b1)] + ie[::-1] + [_line(b0, a0)])
    if flip is None:
        flip = not counter_clockwise(wire)
    if flip:  # a plane's face inside a clockwise wire is its outside
        wire.reverse()
    return Part.Face(Part.Plane(App.Vector(0, 0, z), App.Vector(0, 0, 1)), wire), flip


def sewn_solid(faces, what):
    """One solid from faces that close a volume: sewn (a compound sews faster than
    Part.Shell, which checks every face first, and shares neighbours' edges), turned
    outward when needed (the lowest planar face must face -Z)."""
    shell = Part.Compound(faces)
    shell.sewShape()
    if shell.ShapeType != "Shell":
        raise RuntimeError(f"the {len(faces)} faces of {what} did not sew into one shell")
    solid = Part.Solid(shell)
    bottom = min((f for f in solid.Faces if isinstance(f.Surface, Part.Plane)), key=lambda f: f.BoundBox.ZMax)
    if bottom.normalAt(0, 0).z > 0:  # inside out
        solid = Part.Solid(shell.reversed())
    return solid


def solid_problem(shape, count=1, volume=None):
    """What keeps ``shape`` from being ``count`` valid solids of positive volume (one
    phrase; count None: any number, at least one), or None when it is that.
    ``volume`` (mm^3): a one-solid shape's exact volume when the caller has it
    (:func:`prism_volume`), taken instead of OCC's integration of every face."""
    if shape is None or shape.isNull():
        return "the body was not built"
    if not shape.isValid():
        return "its solid is not valid (OCC's check): the dimensions leave no proper body"
    if not shape.Solids or (count is not None and len(shape.Solids) != count):
        return f"it is {len(shape.Solids)} solids, not {count or 'at least one'}"
    exact = volume is not None and len(shape.Solids) == 1
    volumes = [volume] if exact else [s.Volume for s in shape.Solids]  # OCC: 0.13 s on the default ring
    if any(not v > 0 for v in volumes):
        return "one of its solids has no volume"
    total = volumes[0] if exact or shape.ShapeType == "Solid" else shape.Volume  # a solid's is the one above
    if not total > 0:
        return f"its volume is {total:.4g} mm^3"
    return None


def sector_prism(sectors, width, rim=None):
    """Solid prism of height ``width`` along +Z over a ring-like section given as
    sectors. Each sector is (outer, inner): two chains of Part curves running the same
    way round, the first points of both (and the last points) joined by a straight
    line shared with the neighbouring sector.

    Why sectors: one end face bounded by a wire of thousands of edges makes STEP
    readers and shape checks quadratic (measured on the default circular spline: the
    two end faces alone took 7 s of an 18 s STEP read). End faces of a few edges each,
    sewn into one shell, read in a fraction of that.

    ``rim``: None, or the radius of a plain band round the sectors, whose outer chains
    are then arcs of one smaller circle about the axis: each end face gets an annulus
    from those arcs out to the rim and the outside is one cylindrical face (one face,
    one seam, as a turned part has), not one face per sector.
    """
    vec = App.Vector(0, 0, width)
    faces = []
    flip = None  # the sectors run the same way round: one test serves all
    arcs = []
    for outer, inner in sectors:
        oe = [c.toShape() for c in outer]
        ie = [c.toShape() for c in inner]
        cap, flip = _cap(oe, ie, 0.0, flip)
        faces += [cap, cap.translated(vec)]
        faces += [e.extrude(vec) for e in (ie if rim else oe + ie)]
        arcs += oe
    if rim is not None:
        circle = Part.Circle(App.Vector(), App.Vector(0, 0, 1), rim).toShape()
        band = Part.makeFace([Part.Wire(circle), Part.Wire(arcs)], "Part::FaceMakerBullseye")
        faces += [band, band.translated(vec), circle.extrude(vec)]
    return sewn_solid(faces, "the prism")


def counter_clockwise(wire):
    """True when the closed planar wire runs counter-clockwise about +Z: its signed
    area 1/2 sum of the integral of (x dy - y dx) along each edge as the wire runs
    (OrderedEdges, in the wire's order; an edge oriented "Reversed" is run against its
    parameter) is positive. The edges' integrals are section_area's (closed form, or
    Gauss-Legendre per knot span): a polyline of the whole wire took 0.6 s on a
    drawing's outline of a few thousand edges."""
    edges = wire.OrderedEdges
    ends = _ends(edges)
    xg, wg = np.polynomial.legendre.leggauss(8)
    parts = _edges_green(edges, ends, xg, wg)
    return sum(-v if edge.Orientation == "Reversed" else v for edge, v in zip(edges, parts)) > 0


def _chain_ends(edges):
    """First and last points of a chain of consecutive edges."""
    if len(edges) == 1:
        return edges[0].Vertexes[0].Point, edges[0].Vertexes[-1].Point
    first, second = edges[0], edges[1]
    ends = [v.Point for v in second.Vertexes]
    p0 = first.Vertexes[0].Point
    p1 = first.Vertexes[-1].Point
    start = p0 if min((p0 - q).Length for q in ends) > min((p1 - q).Length for q in ends) else p1
    last, before = edges[-1], edges[-2]
    ends = [v.Point for v in before.Vertexes]
    q0, q1 = last.Vertexes[0].Point, last.Vertexes[-1].Point
    end = q0 if min((q0 - q).Length for q in ends) > min((q1 - q).Length for q in ends) else q1
    return start, end


def chunks(count, size=SECTOR):
    """range(count) cut into consecutive runs of at most ``size`` (near-equal)."""
    n = max(1, -(-count // size))
    bounds = [round(i * count / n) for i in range(n + 1)]
    return [range(bounds[i], bounds[i + 1]) for i in range(n)]


#: the circular spline's end faces: the sectors of its tooth spaces reach this share of
#: the way from the tooth spaces' largest radius to the outer circle; a plain annulus
#: (:func:`sector_prism`'s rim) takes the rest
BAND = 0.25


def circular_spline(pieces, z_circular, outer_diameter, face_width):
    """Solid circular spline: the ring of ``outer_diameter`` minus the toothed bore,
    extruded over ``face_width``. Each tooth space is one exact B-spline face; the end
    faces are cut into sectors of SECTOR tooth spaces out to a circle BAND of the way
    to the outside, a plain annulus beyond (:func:`sector_prism`), so the outside is
    one cylinder. Tooth space k is tooth space 0 turned clockwise by k 2 pi / Z_R."""
    base = tooth_space_curve(pieces)
    rim = outer_diameter / 2
    deepest = max(p.Length for p in base.discretize(200))
    band = deepest + BAND * (rim - deepest)
    sectors = []
    for run in chunks(z_circular):
        inner = [_rotated(base, -360.0 * k / z_circular) for k in run]
        mid = _rotated(base, -360.0 * (run[0] + run[-1]) / 2 / z_circular).value(
            (base.FirstParameter + base.LastParameter) / 2)
        a, b = inner[0].StartPoint, inner[-1].EndPoint
        sectors.append(([arc_through(a, mid, b, band)], inner))
    return sector_prism(sectors, face_width, rim=rim)


def arc_through(a, mid, b, radius):
    """Arc of the circle ``radius`` about the axis from the polar angle of a, through
    that of mid, to that of b (points as vectors or pairs)."""
    def on(p):
        p = App.Vector(float(p[0]), float(p[1]), 0.0)
        return p * (radius / p.Length)
    return Part.Arc(on(a), on(mid), on(b))


def faces_at(shape, z):
    """The planar faces of a shape that lie in the plane at height z (its end faces)."""
    return [f for f in shape.Faces if isinstance(f.Surface, Part.Plane)
            and abs(f.BoundBox.ZMax - z) <= 1e-9 and abs(f.BoundBox.ZMin - z) <= 1e-9]


def section_area(shape, z=0.0, order=16):
    """Area (mm^2) of a prism's cross-section at height z: Green's theorem
    A = 1/2 sum over the end faces' boundaries of the integral of (x dy - y dx).

    Lines and circular arcs in closed form (a line from p to q: p x q; an arc about c of
    radius R turned by du about +-Z: c x (q - p) +- R^2 du), every other edge by
    Gauss-Legendre with ``order`` points on every knot span (:func:`_edge_green`), the
    B-spline edges that share a knot vector evaluated together (:func:`_splines_green`).

    OCC's own Shape.Volume integrates each face with a fixed number of points, so a
    face of many spans (a whole tooth space) comes out off by up to a few 1e-4; this
    rule is exact to rounding on the rational cubic B-splines the solids are made of
    (it is checked against a dense polygon in the tests)."""
    xg, wg = np.polynomial.legendre.leggauss(order)
    faces = [[_loop(w) for w in face.Wires] for face in faces_at(shape, z)]
    edges = [e for loops in faces for loop in loops for e in loop[0]]
    ends = [e for loops in faces for loop in loops for e in loop[1]]
    parts = iter(_edges_green(edges, ends, xg, wg))  # all the edges at once
    total = 0.0
    for loops in faces:
        sums = sorted((abs(sum(sign * next(parts) for sign in loop[2])) for loop in loops), reverse=True)
        total += sums[0] - sum(sums[1:])  # the outer boundary encloses the holes
    return total / 2


def _ends(edges):
    """The points at each edge's first and last parameter."""
    return [(edge.valueAt(edge.ParameterRange[0]), edge.valueAt(edge.ParameterRange[1])) for edge in edges]


def _loop(wire):
    """(edges, ends, signs) of a closed wire: its edges in order, the points at each
    one's first and last parameter, and +1 or -1 for each as its parameter direction
    continues the chain or not (orientation flags are not trusted)."""
    edges = wire.OrderedEdges
    ends = _ends(edges)
    # the chain starts at the end of the first edge that its second edge does not touch
    nxt = ends[1] if len(edges) > 1 else ()
    a, b = ends[0]
    here = b if nxt and min((b - q).Length for q in nxt) > min((a - q).Length for q in nxt) else a
    signs = []
    for p, q in ends:
        forward = (p - here).Length <= (q - here).Length
        signs.append(1.0 if forward else -1.0)
        here = q if forward else p
    return edges, ends, signs


def _edges_green(edges, ends, xg, wg):
    """Integral of (x dy - y dx) along each edge in its parameter direction (ends: the
    points at its first and last parameter)."""
    out = np.zeros(len(edges))
    splines = {}
    for k, (edge, (p, q)) in enumerate(zip(edges, ends)):
        curve = edge.Curve
        kind = getattr(curve, "TypeId", "")
        if kind == "Part::GeomLine":
            out[k] = p.x * q.y - q.x * p.y
        elif kind == "Part::GeomCircle":
            u0, u1 = edge.ParameterRange
            c, turn = curve.Center, (1.0 if curve.Axis.z > 0 else -1.0)
            out[k] = c.x * (q.y - p.y) - c.y * (q.x - p.x) + turn * curve.Radius ** 2 * (u1 - u0)
        else:
            key = _spline_key(edge)
            if key is None:  # any other curve, point by point
                out[k] = _edge_green(edge, xg, wg)
            else:  # a B-spline, with the others of the same knots
                splines.setdefault(key, []).append(k)
    for key, ks in splines.items():
        out[ks] = _splines_green([edges[k] for k in ks], key, xg, wg)
    return out


def _spline_key(edge):
    """(degree, knots, multiplicities, parameter range) of a non-periodic B-spline edge,
    the edges :func:`_splines_green` evaluates together; None for any other edge."""
    curve = edge.Curve
    if getattr(curve, "TypeId", "") != "Part::GeomBSplineCurve" or curve.isPeriodic():
        return None
    return curve.Degree, tuple(curve.getKnots()), tuple(curve.getMultiplicities()), edge.ParameterRange


def _splines_green(edges, key, xg, wg):
    """Integral of (x dy - y dx) along B-spline edges that share ``key`` (degree,
    knots, multiplicities, parameter range), Gauss-Legendre on every knot span. They
    are evaluated all at once from their own poles, weights and knots (scipy's BSpline
    of the homogeneous poles (w x, w y, w), one column triple per edge;
    x = X / W, x' = (X' - x W') / W): many times faster than OCC point by point and the
    same to 2e-14 on the default circular spline's edges (a test)."""
    from scipy.interpolate import BSpline

    degree, knots, mults, (u0, u1) = key
    columns = []
    for edge in edges:
        curve = edge.Curve
        weights = np.array(curve.getWeights())
        poles = np.array([[p.x, p.y] for p in curve.getPoles()])
        columns.append(np.column_stack([poles * weights[:, None], weights]))
    spline = BSpline(np.repeat(knots, mults), np.concatenate(columns, axis=1), degree)
    breaks = np.unique(np.r_[u0, u1, [k for k in knots if u0 < k < u1]])
    half = np.diff(breaks) / 2
    u = (breaks[:-1, None] + half[:, None] * (np.asarray(xg)[None, :] + 1)).ravel()
    point = spline(u).reshape(len(u), len(edges), 3)
    slope = spline.derivative()(u).reshape(len(u), len(edges), 3)
    w = point[..., 2]
    x, y = point[..., 0] / w, point[..., 1] / w
    dx = (slope[..., 0] - x * slope[..., 2]) / w
    dy = (slope[..., 1] - y * slope[..., 2]) / w
    return (half[:, None] * np.asarray(wg)[None, :]).ravel() @ (x * dy - y * dx)


def _edge_green(edge, xg, wg):
    """Integral of (x dy - y dx) along the edge in its parameter direction,
    Gauss-Legendre on every knot span: a B-spline edge from its poles
    (:func:`_splines_green`), other curves point by point."""
    key = _spline_key(edge)
    if key is not None:
        return float(_splines_green([edge], key, xg, wg)[0])
    u0, u1 = edge.ParameterRange
    curve = edge.Curve
    breaks = [u0, u1]
    if hasattr(curve, "getKnots"):
        breaks = sorted({u0, u1, *[k for k in curve.getKnots() if u0 < k < u1]})
    out = 0.0
    for a, b in zip(breaks, breaks[1:]):
        h = (b - a) / 2
        for x, w in zip(xg, wg):
            u = a + h * (x + 1)
            p = edge.valueAt(u)
            d = edge.derivative1At(u)
            out += w * h * (p.x * d.y - p.y * d.x)
    return out


def prism_volume(shape, width):
    """Volume (mm^3) of a prism along Z from its section: section_area x width."""
    return section_area(shape, shape.BoundBox.ZMin) * width
