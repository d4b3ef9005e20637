"""What the flexspline stress analysis models (OCC geometry, no FEM workbench): the
flexspline ring's cross-section as made, a quarter of it when the two-wave load and a
symmetric tooth allow, or the plain ring of the thin-ring check, and the solid swept
from it for the mesh object. :mod:`.fem` meshes, loads and solves it."""
import math

import numpy as np
import FreeCAD as App
import Part

from ..core import stress
from . import bodies, shapes


def symmetric_tooth(outline, module):
    """True if the tooth outline (ordered across the tooth) is its own mirror image
    in the tooth axis within 1e-6 m."""
    mirrored = outline[::-1] * [-1.0, 1.0]
    return bool(np.max(np.abs(mirrored - outline)) <= 1e-6 * module)


def cross_section(design, result, curve, settings):
    """The analysed cross-section as planar faces sharing their edges (a sewn shell),
    turned so that the major axis (+Y) meets a tooth space's middle, with its
    :class:`~freecad_harmonic.core.stress.Geometry` and whether it is a quarter ring."""
    z = design.z_flex
    rim = design.rim
    quarter = settings.model == "plain" or (z % 2 == 0 and symmetric_tooth(result.outline, design.module))
    half = design.face_width if stress.coned(design, settings) else design.face_width / 2
    if settings.model == "plain":
        t = settings.wall or rim
        half = (settings.ring_width or t) / 2
        inner, outer = design.r_m - t / 2, design.r_m + t / 2
        ring = Part.Face(Part.Wire(Part.makeCircle(outer))).cut(Part.Face(Part.Wire(Part.makeCircle(inner))))
        faces = ring.common(Part.makeBox(2 * outer, 2 * outer, 1, App.Vector(0, 0, -0.5))).Faces
        return _shell(faces), stress.Geometry(inner, outer, outer, half, 2 * math.pi / z), True
    wg = None  # undeformed: the ring as made
    sectors = bodies.flexspline_sectors(design, wg, curve, deformed=False)
    faces, flip = [], None
    count = z // 4 + 1 if quarter else z
    for outer, inner in sectors[:count]:
        cap, flip = shapes._cap([c.toShape() for c in outer], [c.toShape() for c in inner], 0.0, flip)
        faces.append(cap)
    section = Part.Compound(faces)
    section.rotate(App.Vector(0, 0, 0), App.Vector(0, 0, 1), -180.0 / z)  # a space's middle on +Y
    if quarter:
        big = 2 * (design.r_m + 4 * design.module)
        section = section.common(Part.makeBox(big, big, 1, App.Vector(0, 0, -0.5)))
    bore = design.r_m + design.bore_offset  # the body's own bore (core.neutral), the root circle s above it
    tip = design.r_m + result.outline[:, 1].max()
    return _shell(section.Faces), stress.Geometry(bore, bore + rim, tip, half, 2 * math.pi / z), quarter


def _shell(faces):
    shell = Part.Compound(faces)
    shell.sewShape()
    return shell


def model_solid(section, half_width):
    """The model as a solid (compound of the swept faces) for the mesh object."""
    vec = App.Vector(0, 0, half_width)
    return Part.Compound([f.extrude(vec) for f in section.Faces])
