"""Wave-generator models: where a flexspline tooth sits at wave-generator angle phi.

phi is the angle of the tooth's neutral-layer point on the *undeformed* flexspline,
measured from the major axis; all angles clockwise from +Y, in radians.

A pose is (rho, gamma, psi) (DESIGN-NOTES, "From deformation to the circular-spline
frame"):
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
"""
from collections import namedtuple

import numpy as np
from scipy.special import ellipe, ellipeinc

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


def wave_generator(design):
    """The wave-generator model of a :class:`~freecad_harmonic.core.design.Design`."""
    args = (design.r_m, design.w0, design.z_flex, design.z_circular)
    if design.wave_generator == "ellipse":
        return Ellipse(*args, b=design.b)
    return Cosine(*args)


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
        self._slope = self._spline.derivative()

    def pose(self, phi):
        v = self._spline(phi)
        return Pose(v[..., 0], v[..., 1], v[..., 2], v[..., 3])

    def rates(self, phi):
        """(drho, dgamma, dpsi) / dphi."""
        v = self._slope(phi)
        return v[..., 0], v[..., 1], v[..., 2]
