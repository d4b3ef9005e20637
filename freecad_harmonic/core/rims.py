"""The circular spline's rim: its outer diameter (one source for the solid that is
built and the load analysis) and its radial compliance.

Outer diameter. The design's CAD key ``outer_diameter`` (mm), or 0: the default

    D_o = 2 (r_G + max(8 m, 0.1 r_G))                                         (mm)

r_G = m Z_R / 2 the circular spline's pitch radius.

Radial compliance. The rim between the tooth-space root a = r_root and b = D_o / 2,
face width t, is an annulus in plane stress. Two equal radial loads P push its inner
surface outward at the ends of a diameter (the tooth forces of the two waves at the
major axis); its outer surface moves out there by c_r P. The load is the traction
sigma_rr(a, theta) = -p(theta), p = P / (pi t a) [1 + 2 sum_{n=2,4,..} cos n theta]
(the Fourier series of the two point loads), the outer surface free. Each harmonic is
Michell's solution (Barber, Elasticity, 3rd ed., 2010, ch. 8 and 9): n = 0 Lame's

    sigma_rr = A / r^2 + 2 C,   u_r = (2 C (1 - nu) r - A (1 + nu) / r) / E

and n >= 2 the stress function phi = sum_k c_k r^k cos n theta, k in {n, -n, n + 2, 2 - n}:

    sigma_rr = sum c_k (k - n^2) r^(k-2) cos n theta
    sigma_rt = sum c_k n (k - 1) r^(k-2) sin n theta
    u_r      = sum c_k ((k - n^2) - nu k (k - 1)) r^(k-1) / (E (k - 1)) cos n theta

its four c_k from sigma_rr = -p_n, sigma_rt = 0 at r = a and sigma_rr = sigma_rt = 0 at
r = b (one 4 x 4 system per harmonic; the series at r = b falls as (a / b)^n and is
summed until a term is below SERIES_TOLERANCE of the sum). This is the plane-stress
problem exactly, at any thickness. A thin rim tends to Roark's thin ring (table 9.2
case 1, dD = (pi/4 - 2/pi) P R^3 / (E I), R the mean radius, I = t h^3 / 12), which
was this module's formula before: it is 4.8 % above the CalculiX rim on the default
but 30 % below it on a rim as thick as 80 mm across. The loads are spread over some
+-30 deg of the mesh, which makes the ring stiffer than this point-load figure.
"""
import math

import numpy as np

from .errors import DesignError

#: default outer diameter: 2 (r_G + max(OUTER_MODULES m, OUTER_SHARE r_G))
OUTER_MODULES = 8.0
OUTER_SHARE = 0.1
#: (pi / 4 - 2 / pi): the diametral stretch of a thin ring under two opposite loads
RING_STRETCH = math.pi / 4 - 2 / math.pi
#: the annulus series is summed until a term is below this share of the sum
SERIES_TOLERANCE = 1e-12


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


def radial_compliance(design, r_root, given=0.0, youngs_modulus=210000.0, poisson_ratio=0.3):
    """c_r (mm/N): the outward displacement of the outer surface at each of two
    opposite load points per newton of load (module docstring); r_root the tooth-space
    root radius (mm)."""
    b = outer_diameter(design, given) / 2
    if b <= r_root:
        return math.inf
    return annulus_give(r_root / b, poisson_ratio) / (design.face_width * youngs_modulus)


def annulus_give(rho, nu):
    """U (1): the outer surface's outward displacement at a load, u = U P / (t E), of
    an annulus of radii rho < 1 (the outer radius 1) under two opposite outward point
    loads P on its inner surface (module docstring)."""
    # n = 0: Lame, p0 = P / (pi t a); with b = 1, P / t = 1, E = 1
    p0 = 1 / (math.pi * rho)
    big_a = -p0 * rho ** 2 / (1 - rho ** 2)
    two_c = -big_a
    total = two_c * (1 - nu) - big_a * (1 + nu)
    n_max = max(8, int(math.ceil(math.log(SERIES_TOLERANCE) / math.log(rho))) + 8)
    n = np.arange(2, n_max + 1, 2, dtype=float)
    powers = np.stack([n, -n, n + 2, 2 - n], axis=1)  # k of each c_k
    # the unknowns are scaled so that each basis function is at most 1 on [rho, 1]:
    # c_k = s_k d_k, s_k r^k = r^k (k >= 0) or (rho / r)^(-k) (k < 0)
    log_s = np.where(powers < 0, -powers * math.log(rho), 0.0)

    def at(radius, exponent_shift):
        """s_k r^(k + shift), overflow-free: exp(log s_k + (k + shift) ln r)."""
        return np.exp(log_s + (powers + exponent_shift) * math.log(radius))

    n2 = n[:, None] ** 2
    rows = np.stack([(powers - n2) * at(rho, -2), n[:, None] * (powers - 1) * at(rho, -2),
                     (powers - n2) * at(1.0, -2), n[:, None] * (powers - 1) * at(1.0, -2)], axis=1)
    rhs = np.zeros((len(n), 4))
    rhs[:, 0] = -2 * p0  # sigma_rr(a) = -p_n, p_n = 2 P / (pi t a)
    coeff = np.linalg.solve(rows, rhs[:, :, None])[:, :, 0]
    shape = ((powers - n2) - nu * powers * (powers - 1)) / (powers - 1) * at(1.0, -1)
    terms = np.sum(coeff * shape, axis=1)
    if abs(terms[-1]) > SERIES_TOLERANCE * abs(total + terms.sum()):
        raise ArithmeticError(f"the annulus series did not converge (a / b = {rho:g})")
    return total + float(terms.sum())
