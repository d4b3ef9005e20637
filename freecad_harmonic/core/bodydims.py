"""The cup's and hat's body dimensions: their defaults (fractions of the flexspline's
pitch diameter d = m Z_F) and the rules that leave a body to build, checked before
anything is built (the CLI and the FreeCAD feature alike).

Radii (mm): r_i the tube's bore (the tooth ring's rim bore, core.neutral), r_o = r_i
+ t its outer face; cup: hub bore D_b, hub D_h, bolts on the circle (D_b + D_h) / 4;
hat: flange D_f, bolts on the circle (r_o + D_f / 2) / 2. Rules:

- every length > 0 (given as 0: the proportion), bolts an integer from 1 to MAX_BOLTS;
- cup: D_b < D_h - 2 BOLT_MARGIN D_bolt (a ring of material for the bolt holes)
  and D_h <= 2 r_i (the hub inside the tube);
- hat: D_f / 2 - r_o >= 2 BOLT_MARGIN D_bolt (room for the holes in the flange);
- the bolts fit on their circle: bolts x BOLT_MARGIN D_bolt <= 2 pi r_bolt;
- the diaphragm thickness below the body length.
"""
import math
from collections import namedtuple

from .errors import DesignError

#: default proportions (docs/freecad.md, "Flexspline bodies and coning"): fractions of d, counts as numbers
PROPORTIONS = {
    "diaphragm_thickness": 0.02,  # t_d: diaphragm (cup) or flange (hat)
    "hub_diameter": 0.4,      # D_h (cup)
    "hub_length": 0.08,       # h_h: hub boss outside the diaphragm (cup)
    "bore_diameter": 0.2,     # D_b: hub bore (cup)
    "flange_diameter": 1.4,   # D_f (hat)
    "bolt_diameter": 0.025,   # bolt holes
    "bolts": 8,               # holes on the bolt circle (cup: mid-hub, hat: mid-flange)
}
Dims = namedtuple("Dims", list(PROPORTIONS))
Dimensions = namedtuple("Dimensions", ["wall_thickness"] + list(PROPORTIONS))
#: holes per bolt diameter of material around them, and the most bolts a body takes
BOLT_MARGIN = 1.5
MAX_BOLTS = 64


def dimensions(design, **given):
    """Body dimensions (mm; bolts a count): the given ones where > 0, else the
    proportion x d; the wall t is the design's (core.neutral: the neutral layer is
    its middle)."""
    d = design.module * design.z_flex
    out = {"wall_thickness": design.wall}
    for key, frac in PROPORTIONS.items():
        value = given.get(key) or 0
        out[key] = value if value > 0 else (frac if key == "bolts" else frac * d)
    out["bolts"] = int(out["bolts"])  # an integer by check_given
    return Dimensions(**out)


def check_given(given):
    """Each given CAD key alone: a finite length >= 0 (0: the proportion), bolts an
    integer 0 .. MAX_BOLTS (0: the proportion)."""
    for key, value in given.items():
        if key == "bolts":
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value != value \
                    or value != int(value) or not 0 <= value <= MAX_BOLTS:
                raise DesignError(key, f"{value!r}: allowed an integer from 1 to {MAX_BOLTS} (0: the default "
                                  f"{PROPORTIONS['bolts']})")
        elif isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value < math.inf:
            raise DesignError(key, f"{value!r}: allowed a length >= 0 mm (0: the default proportion)")


def check(design, **given):
    """The dimensions of a cup or hat (see the module docstring); returns them."""
    check_given(given)
    dims = dimensions(design, **given)
    if design.body_type == "ring":
        return dims
    r_i = design.r_m + design.bore_offset
    r_o = r_i + dims.wall_thickness
    bolt = dims.bolt_diameter
    if dims.diaphragm_thickness >= design.length:
        raise DesignError("diaphragm_thickness", f"{dims.diaphragm_thickness:g} mm: allowed below the body length "
                          f"{design.length:g} mm")
    if design.body_type == "cup":
        if dims.hub_diameter > 2 * r_i:
            raise DesignError("hub_diameter", f"{dims.hub_diameter:g} mm: allowed at most the tube's bore "
                              f"{2 * r_i:.4g} mm (the hub sits inside the cup)")
        most = dims.hub_diameter - 2 * BOLT_MARGIN * bolt
        if dims.bore_diameter >= most:
            raise DesignError("bore_diameter", f"{dims.bore_diameter:g} mm: allowed below the hub diameter "
                              f"{dims.hub_diameter:g} mm less {2 * BOLT_MARGIN:g} bolt diameters = {most:.4g} mm")
        circle = (dims.bore_diameter + dims.hub_diameter) / 4
    else:
        room = dims.flange_diameter / 2 - r_o
        if room < 2 * BOLT_MARGIN * bolt:
            raise DesignError("flange_diameter", f"{dims.flange_diameter:g} mm: allowed at least "
                              f"{2 * (r_o + 2 * BOLT_MARGIN * bolt):.4g} mm (the tube's outside "
                              f"{2 * r_o:.4g} mm and room for the bolt holes)")
        circle = (r_o + dims.flange_diameter / 2) / 2
    if dims.bolts * BOLT_MARGIN * bolt > 2 * math.pi * circle:
        raise DesignError("bolts", f"{dims.bolts:g} holes of {bolt:g} mm do not fit on the bolt circle of "
                          f"{2 * circle:.4g} mm: allowed at most {int(2 * math.pi * circle / (BOLT_MARGIN * bolt))}")
    return dims
