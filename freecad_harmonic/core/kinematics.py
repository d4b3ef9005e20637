"""Wave-generator models: where a flexspline tooth sits at wave-generator angle phi.

phi is the angle of the tooth's neutral-layer point on the *undeformed* flexspline,
measured from the major axis; all angles clockwise from +Y, in radians.

A pose is (rho, gamma, psi), from the deformed flexspline to the circular-spline frame:
    phi2  = (Z_F / Z_R) phi            circular-spline rotation seen from the WG
    gamma = phi1 - phi2                polar angle of the tooth origin in the CS frame
    psi   = gamma + mu                 tooth-axis angle (the tooth stays normal to
                                       the deformed neutral curve)
    X_G = X_R cos psi + Y_R sin psi + rho sin gamma
    Y_G = -X_R sin psi + Y_R cos psi + rho cos gamma

Ellipse (exact, the neutral layer does not stretch): with eccentric anomaly t,
    point (a cos t, b sin t), rho = sqrt(a^2 cos^2 t + b^2 sin^2 t),
    phi1 = atan2(b sin t, a cos t), arc length from the major axis
    s(t) = a [E(k) - E(pi/2 - t | k)],  k = 1 - b^2 / a^2,
    and phi = s / r_m (solved for t by Newton's method);
    mu = -atan(rho'/rho), rho'/rho = -(a^2-b^2) sin phi1 cos phi1 / (b^2 + (a^2-b^2) sin^2 phi1).
Cosine (linear thin-ring theory):
    rho = r_m + w0 cos 2phi, phi1 = phi - (w0 / (2 r_m)) sin 2phi, mu = (2 w0 / r_m) sin 2phi.

Real wave generators (:class:`Curve`, every one inextensible: its perimeter is
2 pi r_m to 1e-12, the curve is symmetric about both axes and its largest radius
a = r_m + w0 lies on the major axis):
    cam, cam_polynomial: a cam with a flexible bearing. The neutral layer is the cam
        profile offset outward by d = t_b + (the flexspline's bore to its neutral
        layer): the bearing's rings and balls keep their radial thickness t_b and
        follow the cam's normals (the offset-curve model of the flexible bearing:
        Ivanov 1981 ch. 2; Kikuchi et al., Harmonic Drive LLC's CSG/CSF manuals
        draw the same cam-bearing-flexspline stack). The offset of a convex curve
        C by d along its outward normal n has the arc length s_C + d (theta_n -
        theta_n(0)): perimeter P_C + 2 pi d. cam: the cam is an ellipse with
        semi-axes a - d and b_c; cam_polynomial: a polar cam r(theta) = b_c + (a - d
        - b_c) P(u), u = 1 - 2 |theta| / pi on each quarter, P the 3-4-5 polynomial
        10u^3 - 15u^4 + 6u^5 (rise with zero slope and curvature change at both
        ends). b_c makes the perimeter of the neutral curve 2 pi r_m.
    two_rollers, four_rollers, disc: rho(theta) = a - lambda (1 - f(theta)), f the
        thin-ring shape of :mod:`.thinring` (contact points or a contact arc and
        free spans), lambda making the perimeter 2 pi r_m (lambda = w0 to first
        order: the ring's mean radial displacement is 0).
"""
import functools
from collections import namedtuple

import numpy as np
from scipy.special import ellipe, ellipeinc

from . import thinring
from .errors import DesignError

Pose = namedtuple("Pose", "rho gamma psi phi1")


class WaveGenerator:
    """Base: ``pose(phi)`` and ``transform(points, phi)``."""

    def __init__(self, r_m, w0, z_flex, z_circular):
        self.r_m, self.w0 = float(r_m), float(w0)
        self.z_ratio = z_flex / z_circular

    def neutral(self, phi):
        """(rho, phi1, mu) of the neutral-layer point at undeformed angle phi."""
        raise NotImplementedError

    def pose(self, phi):
        phi = np.asarray(phi, dtype=float)
        rho, phi1, mu = self.neutral(phi)
        gamma = phi1 - self.z_ratio * phi
        return Pose(rho, gamma, gamma + mu, phi1)

    def transform(self, points, phi):
        """Tooth outline (n, 2) at each angle of ``phi`` (p,): arrays X, Y of shape (p, n)."""
        pose = self.pose(np.atleast_1d(phi))
        return place(points, pose)


def place(points, pose):
    """Apply poses (arrays of shape (p,)) to points (n, 2): X, Y of shape (p, n)."""
    c, s = np.cos(pose.psi)[:, None], np.sin(pose.psi)[:, None]
    x, y = points[None, :, 0], points[None, :, 1]
    ox = (pose.rho * np.sin(pose.gamma))[:, None]
    oy = (pose.rho * np.cos(pose.gamma))[:, None]
    return x * c + y * s + ox, -x * s + y * c + oy


class Ellipse(WaveGenerator):
    """Elliptical neutral curve with semi-axes a = r_m + w0 and the perimeter-preserving b."""

    def __init__(self, r_m, w0, z_flex, z_circular, b):
        super().__init__(r_m, w0, z_flex, z_circular)
        self.a, self.b = self.r_m + self.w0, float(b)
        self.k = 1.0 - (self.b / self.a) ** 2
        self.quarter = self.a * ellipe(self.k)

    def arc_length(self, t):
        """Arc length from the major axis to eccentric anomaly t (mm)."""
        return self.quarter - self.a * ellipeinc(np.pi / 2 - t, self.k)

    def anomaly(self, phi):
        """Eccentric anomaly t with s(t) = r_m phi, by Newton's method (to 1e-14 rad)."""
        target = self.r_m * phi
        t = np.array(phi, dtype=float, copy=True)
        a2, b2 = self.a ** 2, self.b ** 2
        for _ in range(30):
            speed = np.sqrt(a2 * np.sin(t) ** 2 + b2 * np.cos(t) ** 2)
            dt = (self.arc_length(t) - target) / speed
            t -= dt
            if np.all(np.abs(dt) < 1e-14):
                break
        return t

    def neutral(self, phi):
        t = self.anomaly(phi)
        x, y = self.a * np.cos(t), self.b * np.sin(t)
        rho = np.hypot(x, y)
        phi1 = np.arctan2(y, x)
        a2, b2 = self.a ** 2, self.b ** 2
        s1, c1 = np.sin(phi1), np.cos(phi1)
        dlog = -(a2 - b2) * s1 * c1 / (b2 + (a2 - b2) * s1 ** 2)  # rho'/rho
        return rho, phi1, -np.arctan(dlog)


class Cosine(WaveGenerator):
    """Linear thin-ring model: w = w0 cos 2phi, v = -(w0/2) sin 2phi."""

    def neutral(self, phi):
        rho = self.r_m + self.w0 * np.cos(2 * phi)
        phi1 = phi - (self.w0 / (2 * self.r_m)) * np.sin(2 * phi)
        mu = (2 * self.w0 / self.r_m) * np.sin(2 * phi)
        return rho, phi1, mu


def ellipse_b(a, perimeter):
    """Semi-minor axis b of the ellipse with semi-major a and the given perimeter
    (4 a E(1 - b^2 / a^2) = perimeter), mm."""
    from scipy.optimize import brentq

    return brentq(lambda b: 4 * a * ellipe(1 - (b / a) ** 2) - perimeter, 1e-9 * a, a, xtol=1e-15,
                  rtol=4 * np.finfo(float).eps)


#: the wave generators that are a cam under a flexible bearing
CAMS = ("cam", "cam_polynomial")
#: Gauss-Legendre rule of the arc-length quadrature, per table interval
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
#: table intervals over a quarter of the curve
QUARTER_INTERVALS = 512
_NODES = np.linspace(0.0, np.pi / 2, QUARTER_INTERVALS + 1)


class Curve(WaveGenerator):
    """A neutral curve symmetric about both axes, given on its first quarter by a
    parameter u in [0, pi/2] (u = 0 on the major axis, pi/2 on the minor):
    ``quarter(u)`` -> (x, y, speed, normal angle, normal-angle rate), x along the
    major axis, speed = |dX/du|, the outward normal's angle from the major axis.

    The tooth at undeformed angle phi sits where the arc length from the major axis
    is r_m phi (inextensible): the arc length is a composite 8-point Gauss-Legendre
    quadrature (exact to rounding for these smooth curves), inverted by a cubic
    Hermite table of u(s) (du/ds = 1 / speed; its error about 1e-12 rad) and one
    Newton step on the exact arc length; rho = |X|, phi1 = atan2(y, x),
    mu = theta_n - phi1.
    """

    def __init__(self, r_m, w0, z_flex, z_circular, quarter):
        from scipy.interpolate import CubicHermiteSpline

        super().__init__(r_m, w0, z_flex, z_circular)
        self.quarter = quarter
        self._s = np.concatenate([[0.0], np.cumsum(_table_lengths(quarter))])
        self._guess = CubicHermiteSpline(self._s, _NODES, 1.0 / quarter(_NODES)[2])
        self.perimeter = 4 * self._s[-1]
        x, y = quarter(np.array([np.pi / 2]))[:2]
        self.minor = float(np.hypot(x[0], y[0]))

    def _param(self, s):
        """u at arc length s (0 <= s <= quarter length)."""
        u = np.clip(self._guess(s), 0.0, np.pi / 2)
        k = np.clip(np.searchsorted(_NODES, u) - 1, 0, QUARTER_INTERVALS - 1)
        here = self._s[k] + _interval_lengths(self.quarter, _NODES[k], u)
        return np.clip(u - (here - s) / self.quarter(u)[2], 0.0, np.pi / 2)

    def neutral(self, phi):
        phi = np.asarray(phi, dtype=float)
        turns = np.round(phi / np.pi)
        local = phi - turns * np.pi  # in [-pi/2, pi/2]: the curve repeats every half turn
        sign = np.where(local < 0, -1.0, 1.0)
        u = self._param(np.minimum(np.abs(local) * self.r_m, self._s[-1]))
        x, y, _, normal, _ = self.quarter(u)
        phi1 = np.arctan2(y, x)
        return np.hypot(x, y), sign * phi1 + turns * np.pi, sign * (normal - phi1)


def _table_lengths(quarter):
    """The arc length of each of the quarter curve's QUARTER_INTERVALS table intervals."""
    return _interval_lengths(quarter, _NODES[:-1], _NODES[1:])


def _interval_lengths(quarter, lo, hi):
    """Arc length of the quarter curve from u = lo to u = hi (arrays), by Gauss-Legendre."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    mid, half = (hi + lo) / 2, (hi - lo) / 2
    u = mid[..., None] + half[..., None] * _GL_X
    return half * np.sum(_GL_W * quarter(u)[2], axis=-1)


def offset_ellipse(a, b, d):
    """Quarter function of the ellipse (a, b) offset outward by d (see :class:`Curve`)."""
    def quarter(t):
        c, s = np.cos(t), np.sin(t)
        speed = np.sqrt((a * s) ** 2 + (b * c) ** 2)
        normal = np.arctan2(a * s, b * c)
        rate = a * b / speed ** 2
        return a * c + d * np.cos(normal), b * s + d * np.sin(normal), speed + d * rate, normal, rate
    return quarter


def offset_polar(radius, d=0.0):
    """Quarter function of a polar curve r(theta) offset outward by d; ``radius(theta)``
    returns (r, r', r''). Normal angle theta - atan(r'/r), its rate
    (r^2 + 2 r'^2 - r r'') / (r^2 + r'^2) (the curvature times the speed)."""
    def quarter(theta):
        r, r1, r2 = radius(theta)
        speed = np.hypot(r, r1)
        normal = theta - np.arctan2(r1, r)
        rate = (r * r + 2 * r1 * r1 - r * r2) / speed ** 2
        return (r * np.cos(theta) + d * np.cos(normal), r * np.sin(theta) + d * np.sin(normal),
                speed + d * rate, normal, rate)
    return quarter


def polynomial_cam(a_c, b_c):
    """r, r', r'' of the 3-4-5 polynomial cam from a_c (major axis) to b_c (minor)."""
    def radius(theta):
        u = 1 - 2 * theta / np.pi
        rise = a_c - b_c
        p = u ** 3 * (10 - 15 * u + 6 * u * u)
        p1 = 30 * u * u * (1 - u) ** 2
        p2 = 60 * u * (1 - u) * (1 - 2 * u)
        return b_c + rise * p, -rise * p1 * 2 / np.pi, rise * p2 * 4 / np.pi ** 2
    return radius


def ring_shape(kind, a, lam, beta):
    """r, r', r'' of the thin-ring curve a - lam (1 - f(theta)) (:mod:`.thinring`)."""
    def radius(theta):
        f, f1, f2 = thinring.shape(kind, beta, theta)
        return a - lam * (1 - f), lam * f1, lam * f2
    return radius


#: where a curve's checks look (a quarter, for convexity and the major axis)
_CHECK = np.linspace(0.0, np.pi / 2, 2049)


def _solve(make, lo, hi, perimeter, kind):
    """The parameter in (lo, hi) whose curve ``make(x)`` has the given perimeter;
    DesignError("omega_star") when none has (the deformation is too large for it)."""
    from scipy.optimize import brentq

    def excess(x):
        return 4 * np.sum(_table_lengths(make(x))) - perimeter

    with np.errstate(invalid="ignore", divide="ignore"):
        ends = excess(lo), excess(hi)
    if not (np.isfinite(ends).all() and ends[0] * ends[1] < 0):
        raise DesignError("omega_star", f"no {kind} wave generator of this deformation keeps the neutral layer's "
                          "length (w0 too large for r_m): lower omega*")
    return brentq(excess, lo, hi, xtol=1e-15 * perimeter, rtol=4 * np.finfo(float).eps)


@functools.lru_cache(maxsize=256)
def _curve_quarter(kind, r_m, w0, d, beta):
    """The quarter function of a real wave generator (see the module doc)."""
    a = r_m + w0
    perimeter = 2 * np.pi * r_m
    if kind in CAMS and not 0 < d < r_m - w0:
        raise DesignError("bearing_thickness", f"the cam would lie {d:.4g} mm inside the neutral layer: "
                          f"allowed t_b + (bore to neutral layer) < r_m - w0 = {r_m - w0:.4g} mm")
    if kind == "cam":
        return offset_ellipse(a - d, ellipse_b(a - d, perimeter - 2 * np.pi * d), d)
    if kind == "cam_polynomial":
        a_c = a - d
        b_c = _solve(lambda b: offset_polar(polynomial_cam(a_c, b), d), 1e-3 * a_c, a_c, perimeter, kind)
        return offset_polar(polynomial_cam(a_c, b_c), d)
    deepest = 1.0 - np.min(thinring.shape(kind, beta, _CHECK)[0])  # the radius stays positive below a / deepest
    lam = _solve(lambda x: offset_polar(ring_shape(kind, a, x, beta)), 0.0, min(3.0 * w0, 0.99 * a / deepest),
                 perimeter, kind)
    return offset_polar(ring_shape(kind, a, lam, beta))


def _check_curve(kind, quarter, a):
    """DesignError unless the curve is convex and widest on the major axis."""
    x, y, _, _, rate = quarter(_CHECK)
    key = "contact_angle" if kind in thinring.ANGLED else "omega_star"
    if np.min(rate) <= 0:
        raise DesignError(key, f"the {kind} wave generator's neutral curve is not convex at this {key}: "
                          "lower omega* (or, for four rollers or a disc, the contact angle)")
    if np.max(np.hypot(x, y)) > a * (1 + 1e-12):
        raise DesignError(key, f"the {kind} wave generator's neutral curve is widest away from the major axis: "
                          "allowed contact angles keep the largest radius on it (below about 40 deg)")


def wave_generator(design):
    """The wave-generator model of a :class:`~freecad_harmonic.core.design.Design`."""
    args = (design.r_m, design.w0, design.z_flex, design.z_circular)
    kind = design.wave_generator
    if kind == "ellipse":
        return Ellipse(*args, b=design.b)
    if kind == "cosine":
        return Cosine(*args)
    d = design.bearing - design.bore_offset if kind in CAMS else 0.0
    beta = np.radians(design.contact_angle) if kind in thinring.ANGLED else 0.0
    return _curve(kind, *args, d, beta)


@functools.lru_cache(maxsize=256)
def _curve(kind, r_m, w0, z_flex, z_circular, d, beta):
    """The checked :class:`Curve` of a real wave generator, built once for the design's
    validation, its b and the engine (its poses are pure)."""
    quarter = _curve_quarter(kind, r_m, w0, d, beta)
    _check_curve(kind, quarter, r_m + w0)
    return Curve(r_m, w0, z_flex, z_circular, quarter=quarter)


#: roller radius of a roller wave generator, at most ROLLER r_m (and within the bore's
#: curvature at the contact and clear of the neighbouring roller)
ROLLER = 0.3
#: the KINDS whose wave generator is built of rolling elements (rollers or discs), not a cam
ROLLING = thinring.KINDS


def rolling_elements(design, wg):
    """The rollers or discs of a roller or disc wave generator, as circles (x, y, r)
    in its own frame (mm; +y along the major axis, like the circular-spline frame at
    progress 0), each touching the flexspline's bore at design.bore_offset from the
    neutral layer:

    - rollers at the contact angles (0 and 180 deg; +-contact_angle about both ends
      of the major axis), centred on the bore's inward normal there, of radius
      min(ROLLER r_m, 0.9 x the bore's radius of curvature there, 0.45 x the
      distance between the centres of the two rollers at one end);
    - discs through the bore's points on the major axis and at +-contact_angle (the
      ring follows the disc over that arc, :mod:`.thinring`), centred on the major axis.
    """
    kind = design.wave_generator
    beta = np.radians(design.contact_angle)
    off = design.bore_offset

    def bore(theta):
        x, y, speed, normal, rate = wg.quarter(np.array([theta], float))
        nx, ny = np.cos(normal[0]), np.sin(normal[0])
        radius = speed[0] / rate[0] + off  # the neutral curve's radius of curvature, moved to the bore
        return x[0] + off * nx, y[0] + off * ny, nx, ny, radius

    out = []
    if kind == "disc":
        x0, _, _, _, _ = bore(0.0)
        xb, yb, _, _, _ = bore(beta)
        c = (x0 ** 2 - xb ** 2 - yb ** 2) / (2 * (x0 - xb))
        for sign in (1, -1):
            out.append((0.0, sign * c, x0 - c))
        return out
    angles = [0.0] if kind == "two_rollers" else [beta, -beta]
    for theta in angles:
        x, y, nx, ny, curvature = bore(abs(theta))
        limit = [ROLLER * design.r_m, 0.9 * curvature]
        if kind == "four_rollers":  # 2 (y - r n_y) apart: r <= 0.45 of that
            limit.append(0.9 * y / (1 + 0.9 * ny))
        r = min(limit)
        cx, cy = x - r * nx, np.sign(theta or 1) * (y - r * ny)
        for sign in (1, -1):  # both ends of the major axis
            out.append((sign * cy, sign * cx, r))
    return out


class TabulatedPose:
    """Cubic-spline table of a model's pose over phi in [-pi/2 - 0.05, pi/2 + 0.05].

    With 1025 nodes the interpolation error is below 1e-9 mm (h^4 |f''''| / 384, for
    m <= 50 mm and Z_F <= 3000),
    and the table also gives the derivatives d(rho, gamma, psi)/dphi that the
    envelope equation needs. Used where poses are wanted at many scattered angles.
    """

    def __init__(self, wg, nodes=1025):
        from scipy.interpolate import CubicSpline

        phi = np.linspace(-np.pi / 2 - 0.05, np.pi / 2 + 0.05, nodes)
        pose = wg.pose(phi)
        self._spline = CubicSpline(phi, np.column_stack([pose.rho, pose.gamma, pose.psi, pose.phi1]))

    def pose(self, phi):
        v = self._spline(phi)
        return Pose(v[..., 0], v[..., 1], v[..., 2], v[..., 3])
