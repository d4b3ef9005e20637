"""The circular spline's toothed bore as drawing exchange files (no FreeCAD needed).

The bore is the tooth space patterned Z_R times about the axis (clockwise, as the
engine's polar angle), closed; the outer diameter is a circle.
- DXF (R2010 through ezdxf, millimetres): the exact curves, tooth space by tooth
  space: each fitted flank a SPLINE entity from the fit's own poles, knots and degree,
  each tip arc an ARC, all on layer BORE; the outer circle a CIRCLE on layer OUTER.
  With ``polyline=True`` (CLI ``build --dxf-polyline``) also bore_polyline.dxf: the
  former R12 file, one closed POLYLINE of the bore within CHORD.
- EDM DXF (bore_edm.dxf, R2010, millimetres): lines and arcs only, for wire EDM and
  controllers without splines: each flank curve as a tangent-continuous arc chain
  within a tolerance the user sets (``core.arcs``; default m / 200), the tip arcs of
  neighbouring tooth spaces joined into one ARC, on layer BORE.
- SVG: the same, in mm, y up (a transform flips SVG's y axis).
- CSV: ``x,y`` of the closed bore polyline.
"""
import math

import numpy as np


#: chord tolerance of the exported polyline (mm): 0.05 µm
CHORD = 5e-5


def simplify(points, tol=CHORD):
    """Ramer-Douglas-Peucker: the fewest points whose polyline stays within tol."""
    keep = np.zeros(len(points), bool)
    keep[[0, -1]] = True
    stack = [(0, len(points) - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        a, b = points[i], points[j]
        d = b - a
        seg = points[i + 1:j] - a
        dist = np.abs(d[0] * seg[:, 1] - d[1] * seg[:, 0]) / max(np.hypot(*d), 1e-300)
        k = int(np.argmax(dist))
        if dist[k] > tol:
            keep[i + 1 + k] = True
            stack += [(i, i + 1 + k), (i + 1 + k, j)]
    return points[keep]


def bore_points(profile, z_circular):
    """Closed polyline (n, 2) of the whole toothed bore from one tooth space
    (simplified to CHORD first)."""
    one = simplify(profile)[:-1]
    rings = []
    for k in range(z_circular):
        a = 2 * math.pi * k / z_circular
        c, s = math.cos(a), math.sin(a)
        rings.append(np.column_stack([one[:, 0] * c + one[:, 1] * s, -one[:, 0] * s + one[:, 1] * c]))
    return np.vstack(rings)


def write_dxf(path, pieces, z_circular, outer_radius=None):
    """The bore's exact curves as SPLINE and ARC entities on layer BORE (see the module)."""
    import ezdxf

    from ..core.profile import Arc

    doc = ezdxf.new("R2010", units=ezdxf.units.MM)
    doc.layers.add("BORE", color=7)
    doc.layers.add("OUTER", color=3)
    msp = doc.modelspace()
    for k in range(z_circular):
        turn = 2 * math.pi * k / z_circular  # clockwise: theta + turn
        c, s = math.cos(turn), math.sin(turn)
        for piece in pieces:
            if isinstance(piece, Arc):
                msp.add_arc((0.0, 0.0), piece.radius, 90.0 - math.degrees(piece.theta1 + turn),
                            90.0 - math.degrees(piece.theta0 + turn), dxfattribs={"layer": "BORE"})
            else:
                curve = piece.curve
                poles = np.column_stack([curve.poles[:, 0] * c + curve.poles[:, 1] * s,
                                         -curve.poles[:, 0] * s + curve.poles[:, 1] * c])
                msp.add_open_spline([(float(x), float(y)) for x, y in poles], degree=int(curve.degree),
                                    knots=[float(u) for u in curve.knots], dxfattribs={"layer": "BORE"})
    if outer_radius:
        msp.add_circle((0.0, 0.0), outer_radius, dxfattribs={"layer": "OUTER"})
    doc.saveas(path)


def _turned(point, c, s):
    return float(point[0] * c + point[1] * s), float(-point[0] * s + point[1] * c)


def edm_segments(pieces, tol):
    """One tooth space as lines and arcs in polar order (``core.arcs``), the flank
    chains within tol (mm) of their curves; the tip arcs are left out (write_edm_dxf
    joins them across tooth spaces). Returns (segments, tip radius, first and last
    polar angle of the flanks)."""
    from ..core import arcs
    from ..core.profile import Arc

    segs = []
    for piece in pieces[1:-1]:
        if isinstance(piece, Arc):
            raise ValueError("an arc inside a tooth space's flanks")
        chain = arcs.arc_chain(piece.curve, tol)
        segs += arcs.reversed_chain(chain) if piece.reverse else chain
    return segs, pieces[0].radius, pieces[0].theta1, pieces[-1].theta0


def write_edm_dxf(path, pieces, z_circular, tol, outer_radius=None):
    """The bore as ARC and LINE entities within tol (mm) of the exact curves (see the
    module); returns the number of entities on layer BORE."""
    import ezdxf

    from ..core import arcs

    segs, r_tip, first, last = edm_segments(pieces, tol)
    doc = ezdxf.new("R2010", units=ezdxf.units.MM)
    doc.layers.add("BORE", color=7)
    doc.layers.add("OUTER", color=3)
    msp = doc.modelspace()
    count = 0
    period = 2 * math.pi / z_circular
    for k in range(z_circular):
        turn = period * k  # clockwise: theta + turn
        c, s = math.cos(turn), math.sin(turn)
        for seg in segs:
            start, end = _turned(seg.start, c, s), _turned(seg.end, c, s)
            if isinstance(seg, arcs.LineSeg):
                msp.add_line(start, end, dxfattribs={"layer": "BORE"})
            else:
                centre = _turned(seg.centre, c, s)
                a0 = math.degrees(math.atan2(start[1] - centre[1], start[0] - centre[0]))
                a1 = math.degrees(math.atan2(end[1] - centre[1], end[0] - centre[0]))
                msp.add_arc(centre, seg.radius, *((a0, a1) if seg.ccw else (a1, a0)), dxfattribs={"layer": "BORE"})
        # the tip arc from this space's last flank point to the next space's first
        # (polar angles clockwise from +Y: standard angle = 90 deg - theta)
        msp.add_arc((0.0, 0.0), r_tip, 90.0 - math.degrees(first + turn + period),
                    90.0 - math.degrees(last + turn), dxfattribs={"layer": "BORE"})
        count += len(segs) + 1
    if outer_radius:
        msp.add_circle((0.0, 0.0), outer_radius, dxfattribs={"layer": "OUTER"})
    doc.saveas(path)
    return count


def write_polyline_dxf(path, bore, outer_radius=None):
    """R12 ASCII: one closed POLYLINE of the bore, one CIRCLE (for programs without
    SPLINE support)."""
    lines = ["0", "SECTION", "2", "HEADER", "9", "$INSUNITS", "70", "4", "0", "ENDSEC",
             "0", "SECTION", "2", "ENTITIES",
             "0", "POLYLINE", "8", "BORE", "66", "1", "70", "1", "10", "0.0", "20", "0.0", "30", "0.0"]
    for x, y in bore:
        lines += ["0", "VERTEX", "8", "BORE", "10", f"{x:.9f}", "20", f"{y:.9f}", "30", "0.0"]
    lines += ["0", "SEQEND", "8", "BORE"]
    if outer_radius:
        lines += ["0", "CIRCLE", "8", "OUTER", "10", "0.0", "20", "0.0", "30", "0.0", "40", f"{outer_radius:.9f}"]
    lines += ["0", "ENDSEC", "0", "EOF"]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")


def write_svg(path, bore, outer_radius=None):
    r = outer_radius or float(np.hypot(*bore.T).max())
    size = 2 * r * 1.02
    d = "M " + " L ".join(f"{x:.6f},{y:.6f}" for x, y in bore) + " Z"
    circle = (f'<circle cx="0" cy="0" r="{outer_radius:.6f}" fill="none" stroke="black" '
              f'stroke-width="{r / 2000:.6f}"/>' if outer_radius else "")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{size:.3f}mm" height="{size:.3f}mm" '
                 f'viewBox="{-size / 2:.6f} {-size / 2:.6f} {size:.6f} {size:.6f}">\n'
                 f'<g transform="scale(1,-1)"><path d="{d}" fill="none" stroke="black" '
                 f'stroke-width="{r / 2000:.6f}"/>{circle}</g>\n</svg>\n')


def write_csv(path, bore):
    np.savetxt(path, np.vstack([bore, bore[:1]]), delimiter=",", header="x,y", comments="", fmt="%.9f")


def export(result, out_dir, outer_radius=None, polyline=False, edm_tolerance=0.0):
    """bore.dxf, bore_edm.dxf (arcs within ``edm_tolerance`` mm, 0: m / 200), bore.svg
    and bore.csv of a result (and bore_polyline.dxf when asked); returns the paths."""
    import os

    from ..core import arcs

    tol = arcs.check_tolerance(edm_tolerance, result.design.module)
    bore = bore_points(result.profile, result.design.z_circular)
    paths = {ext: os.path.join(out_dir, f"bore.{ext}") for ext in ("dxf", "svg", "csv")}
    write_dxf(paths["dxf"], result.pieces, result.design.z_circular, outer_radius)
    paths["edm_dxf"] = os.path.join(out_dir, "bore_edm.dxf")
    write_edm_dxf(paths["edm_dxf"], result.pieces, result.design.z_circular, tol, outer_radius)
    if polyline:
        paths["polyline_dxf"] = os.path.join(out_dir, "bore_polyline.dxf")
        write_polyline_dxf(paths["polyline_dxf"], bore, outer_radius)
    write_svg(paths["svg"], bore, outer_radius)
    write_csv(paths["csv"], bore)
    return paths
