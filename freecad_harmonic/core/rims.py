"""The circular spline's rim: its outer diameter (one source for the solid that is
built and the load analysis) and its radial compliance.

Outer diameter. The design's CAD key ``outer_diameter`` (mm), or 0: the default

    D_o = 2 (r_G + max(8 m, 0.1 r_G))                                         (mm)

r_G = m Z_R / 2 the circular spline's pitch radius.

Radial compliance. The rim between the tooth-space root r_root and D_o / 2 is a thin
ring of mean radius R = (r_root + D_o / 2) / 2, thickness h = D_o / 2 - r_root and
width b (the face width), I = b h^3 / 12. Two equal radial loads W pushing outward
at the ends of a diameter (the tooth forces of the two waves at the major axis)
lengthen that diameter by

    dD = (pi / 4 - 2 / pi) W R^3 / (E I) = 0.1488 W R^3 / (E I)

(Roark's Formulas for Stress and Strain, 7th ed., table 9.2 case 1), so each load
point moves out by c_r W, c_r = dD / (2 W) (mm/N). The loads are spread over some
+-30 deg of the mesh, which makes the ring stiffer than this point-load figure.
"""
import math

from .errors import DesignError

#: default outer diameter: 2 (r_G + max(OUTER_MODULES m, OUTER_SHARE r_G))
OUTER_MODULES = 8.0
OUTER_SHARE = 0.1
#: (pi / 4 - 2 / pi): the diametral stretch of a thin ring under two opposite loads
RING_STRETCH = math.pi / 4 - 2 / math.pi


def outer_diameter(design, given=0.0):
    """D_o (mm): ``given`` when set, else the default of the module docstring."""
    if given:
        return float(given)
    return 2 * (design.r_g + max(OUTER_MODULES * design.module, OUTER_SHARE * design.r_g))


#: the thinnest rim (x m) allowed between the tooth-space root and the outer diameter
MIN_RIM = 2.0


def check_outer(design, r_root, given=0.0):
    """D_o (mm) of :func:`outer_diameter`, refused in one line when it leaves less than
    MIN_RIM m of rim outside the tooth-space root r_root (mm)."""
    outer = outer_diameter(design, given)
    least = 2 * (r_root + MIN_RIM * design.module)
    if outer < least:
        raise DesignError("outer_diameter", f"{outer:g} mm: allowed at least {least:.4g} mm (the tooth-space root "
                          f"{2 * r_root:.4g} mm plus a rim of {MIN_RIM:g} m each side; 0: the default "
                          f"{outer_diameter(design):.4g} mm)")
    return outer


def radial_compliance(design, r_root, given=0.0, youngs_modulus=210000.0):
    """c_r (mm/N): the outward displacement of each of two opposite load points per
    newton of load (module docstring); r_root the tooth-space root radius (mm)."""
    r_out = outer_diameter(design, given) / 2
    h = r_out - r_root
    if h <= 0:
        return math.inf
    radius = (r_out + r_root) / 2
    inertia = design.face_width * h ** 3 / 12
    return RING_STRETCH * radius ** 3 / (2 * youngs_modulus * inertia)
