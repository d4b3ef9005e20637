"""The wave generator's flexible bearing: its balls and their radial give under the
tooth forces (the second compliance of the ratcheting torque, :mod:`.ratings`).

Geometry (mm). The bearing of radial thickness t_b (``bearing_thickness``) lies
between the cam and the flexspline's bore r_bore = r_m + bore_offset. Its balls:

    D_w = ball_diameter, or BALL_SHARE t_b (thin-section practice)
    r_pw = r_bore - t_b / 2                   pitch radius of the balls
    Z_b = bearing_balls, or the largest even count at a pitch of BALL_PITCH D_w:
          2 floor(pi r_pw / (BALL_PITCH D_w))
    each ring (t_b - D_w) / 2 thick, grooves of radius f D_w, f = CONFORMITY

(deep-groove practice: f = 0.52, a ball pitch of 1.3 to 1.6 D_w; Harris and
Kotzalas, Rolling Bearing Analysis, 5th ed., 2007, ch. 2). The bearing is steel
(a bought part) whatever the flexspline is made of.

Ball contact (Hertz, exact; Johnson, Contact Mechanics, 1985, sect. 4.2). Two bodies
whose relative principal curvatures are 2A <= 2B touch on an ellipse of semi-axes
a >= b = a sqrt(1 - e^2), e from

    B / A = (E(e) / (1 - e^2) - K(e)) / (K(e) - E(e))

(K, E the complete elliptic integrals of modulus e), and under a load Q they approach
by

    a^3 = 3 Q (K - E) / (2 pi A E* e^2),   delta = A a^2 e^2 K / (K - E),
    1 / E* = 2 (1 - nu^2) / E

so delta = C Q^(2/3). A ball touches the inner ring (rolling curvature kappa_i, the
raceway convex) and the outer ring (kappa_o, concave); both grooves 1 / (f D_w) across:

    inner: 2 / D_w + kappa_i  and  2 / D_w - 1 / (f D_w)
    outer: 2 / D_w - kappa_o  and  2 / D_w - 1 / (f D_w)

and a ball's compression is (C_i + C_o) Q^(2/3). The raceways' curvatures are taken
at the major axis, where the wave generator bends them to the neutral curve's
1 / r_m + d_kappa(0) (:func:`.stress.curvature_change`), offset to each raceway.

The ring on the balls. The outer ring and the flexspline's rim s over it are one
thin ring of radius R = r_bore, the two layers bending apart (not bonded):

    EI = b (E_f s^3 + E_b t_o^3) / 12,   EA = b (E_f s + E_b t_o)

b the face width, t_o the outer ring's thickness. A radial point load P at angle
alpha moves it radially, at phi, by (Fourier series of the thin ring; Timoshenko,
Strength of Materials II, 1956, art. 19, for the n >= 2 terms)

    g(phi - alpha) = P [R / (2 pi EA) + R^3 / (pi EI) sum_{n>=2} cos n(phi - alpha) / (n^2 - 1)^2]

(the n = 1 term, a shift of the whole ring, is held by the cam). The tooth forces' radial
resultant W (:func:`.ratings.radial_load`) pushes the ring in at both major axes;
ball j at psi_j pushes it out by Q_j >= 0. The cam (rigid, with its inner ring) stands
out of the undeformed circle by the wave generator's radial displacement w(psi)
(:func:`.stress.radial_displacement`, its mean left out: the bent ring keeps its
length, and a linear ring would read the mean, of second order in w0, as a stretch), so
ball j is compressed by

    u_j = w(psi_j) + W (g(psi_j) + g(psi_j - pi)) - sum_k g(psi_j - psi_k) Q_k
        = C Q_j^(2/3)   (Q_j > 0),       u_j <= 0   (Q_j = 0)

which is the minimum of the complementary energy
Pi(Q) = Q.G.Q / 2 - (w + W g).Q + 3/5 C sum Q_j^(5/3) over Q >= 0 (convex: G is a
flexibility), solved by Newton's method (:func:`ball_loads`). At W = 0 these are the
cam's preload of the balls, which bends the ring into the wave generator's shape
(:func:`preload`). The bearing's give at the major axis is how much further in the
load moves the ring there, u(0) under W less u(0) under the preload alone; it is taken
with a ball under the major axis and with the major axis between two balls, whichever
is larger. Hertz contacts stiffen with load, so the preload lessens the give; on the
default drive it is small (the ring over the balls, the flexspline's rim and the outer
ring, bends into the ellipse under a fraction of a newton a ball).

Static capacity. A ball's largest pressure p0 = 3 Q / (2 pi a b) (the inner contact's,
the higher) is held to STATIC_LIMIT, the contact stress at which ISO 76 sets a radial
ball bearing's static load rating (4200 MPa; the permanent set there is 1e-4 D_w).

The static check takes each ball's whole load, preload included.

Left out: the cam's own give (a solid plug; under the default cup's load at ratcheting,
171 N on 20 mm of face width, a steel disc's diametral compression is of the order of
0.1 um against the 310 um meshing depth: docs/load.md). Rollers and discs (``two_rollers``,
``four_rollers``, ``disc``) carry no such bearing: their give is 0 (rigid).
"""
import functools
import math
from collections import namedtuple

import numpy as np
from scipy.optimize import brentq, minimize
from scipy.special import ellipe, ellipk

from .errors import DesignError
from .material import STEEL
from .stress import curvature_change, radial_displacement

#: the default ball diameter D_w = BALL_SHARE t_b
BALL_SHARE = 0.6
#: the default ball pitch (x D_w) of the largest even ball count
BALL_PITCH = 1.5
#: groove radius / ball diameter f of both rings
CONFORMITY = 0.52
#: the fewest balls a bearing can have
MIN_BALLS = 4
#: terms of the ring's Fourier series: SERIES x Z_b (the tail is below 1e-9 of the sum)
SERIES = 64
#: the largest ball pressure (MPa): ISO 76:2006's basis of the static load rating of
#: radial ball bearings
STATIC_LIMIT = 4200.0
#: Newton's method of the ball loads: the largest residual (x the load's push) and steps
NEWTON_TOLERANCE = 1e-13
NEWTON_STEPS = 100
#: the wave generators that run on this bearing (the others are taken rigid)
WITH_BEARING = ("ellipse", "cosine", "cam", "cam_polynomial")

Bearing = namedtuple("Bearing", "balls ball_diameter pitch_radius ring bore contact ei ea pressure shape",
                     defaults=((),))
"""balls Z_b, ball_diameter D_w (mm), pitch_radius r_pw (mm), ring thickness t_o of each
ring (mm), bore r_bore (mm), contact C (mm / N^(2/3), both contacts of a ball), ei and ea
of the ring over the balls (N mm^2, N), pressure P of the inner contact, the higher
(MPa / N^(1/3): p0 = P Q^(1/3)); shape: the cam's radial displacement w(psi) (mm) as
((n, a_n, b_n), ...), w = sum a_n cos n psi + b_n sin n psi (:func:`cam_shape`; empty:
a round cam, no preload)."""

#: samples of one wave (pi) of w for its Fourier series, and the smallest harmonic kept
#: (x the largest |w|)
SHAPE_SAMPLES = 4096
SHAPE_TAIL = 1e-12


def cam_shape(design):
    """The wave generator's radial displacement w(psi) of the bearing's ring (mm, psi from
    the major axis) as the terms (n, a_n, b_n) of its Fourier series, mean left out
    (module docstring): two waves, so n is even; harmonics below SHAPE_TAIL of the
    largest |w| are dropped."""
    m = SHAPE_SAMPLES
    psi = -np.pi / 2 + np.pi * np.arange(m) / m
    w = radial_displacement(design, psi)
    c = np.fft.rfft(w) / m * 2  # harmonic k of the period pi is n = 2k of the turn
    c = c * np.exp(-1j * 2 * np.arange(len(c)) * -np.pi / 2)  # sampled from -pi/2, not 0
    keep = np.abs(c) > SHAPE_TAIL * float(np.abs(w).max())
    keep[0] = False  # the mean
    return tuple((2 * k, float(c[k].real), float(-c[k].imag)) for k in np.flatnonzero(keep[: m // 2]))


def imposed(bearing, angle):
    """w(angle) (mm) of the bearing's cam shape at the angles (rad) from the major axis."""
    angle = np.asarray(angle, dtype=float)
    out = np.zeros(angle.shape)
    for n, a, b in bearing.shape:
        out += a * np.cos(n * angle) + b * np.sin(n * angle)
    return out


def geometry(design):
    """(Z_b, D_w, r_pw, t_o, r_bore) of the design's bearing (module docstring), refused
    in one line, naming the key to change, when the balls do not fit."""
    t_b = design.bearing
    bore = design.r_m + design.bore_offset
    ball = design.ball_diameter or BALL_SHARE * t_b
    if design.ball_diameter and ball >= t_b:
        raise DesignError("ball_diameter", f"{ball:g} mm: allowed 0 (= {BALL_SHARE:g} t_b) or 0 < ball_diameter < "
                          f"t_b = {t_b:.4g} mm (the bearing's radial thickness, which holds both rings)")
    r_pw = bore - t_b / 2
    room = int(math.floor(2 * math.pi * r_pw / ball)) if r_pw > ball / 2 else 0  # balls touching all round
    if design.bearing_balls:
        if not MIN_BALLS <= design.bearing_balls <= room:
            raise DesignError("bearing_balls", f"{design.bearing_balls}: allowed 0 (the default) or {MIN_BALLS} <= "
                              f"bearing_balls <= {room} (balls of {ball:.4g} mm on a pitch circle of "
                              f"{2 * r_pw:.4g} mm)")
        balls = design.bearing_balls
    else:
        balls = max(MIN_BALLS, 2 * int(math.floor(math.pi * r_pw / (BALL_PITCH * ball))))
        if balls > room:
            key = "ball_diameter" if design.ball_diameter else "bearing_thickness"
            raise DesignError(key, f"{getattr(design, key) or t_b:g} mm: the bearing's balls of {ball:.4g} mm do "
                              f"not fit {MIN_BALLS} around its pitch circle of {2 * max(r_pw, 0.0):.4g} mm (the "
                              f"flexspline's bore {2 * bore:.4g} mm less the bearing): allowed a thinner bearing or "
                              "smaller balls")
    return balls, ball, r_pw, (t_b - ball) / 2, bore


#: below this m = e^2 the elliptic integrals' differences come from their series (K - E
#: and E / (1 - m) - K are both of order m: from scipy's K and E they would lose
#: eps / m of their value, all of it at m = 1e-14)
SERIES_BELOW = 0.5
#: K = pi/2 (1 + m S_K(m)), E = pi/2 (1 - m S_E(m)): S_K = sum_{n>=1} c_n m^(n-1),
#: S_E = sum_{n>=1} c_n / (2n - 1) m^(n-1), c_n = (binom(2n, n) / 4^n)^2 (Abramowitz and
#: Stegun 17.3.11-12); 64 terms reach 1e-17 for m < 0.5
_C = np.array([(math.comb(2 * n, n) / 4.0 ** n) ** 2 for n in range(1, 65)])
_S_K, _S_E = _C[::-1], (_C / (2 * np.arange(1, 65) - 1))[::-1]


def elliptic_terms(m):
    """(K, (K - E) / m, (E / (1 - m) - K) / (K - E)) of the parameter m = e^2 in [0, 1),
    each without cancellation: from the series of :data:`_C` below SERIES_BELOW (at m = 0:
    pi/2, pi/4, 1), from scipy's ellipk and ellipe above it. The last is B / A of a
    contact ellipse of eccentricity e (module docstring); in the series' terms it is
    (1 - S_E - (1 - m) S_K) / ((1 - m) (S_K + S_E))."""
    if m < SERIES_BELOW:
        s_k, s_e = float(np.polyval(_S_K, m)), float(np.polyval(_S_E, m))
        return (math.pi / 2 * (1 + m * s_k), math.pi / 2 * (s_k + s_e),
                (1 - s_e - (1 - m) * s_k) / ((1 - m) * (s_k + s_e)))
    k, e = float(ellipk(m)), float(ellipe(m))
    return k, (k - e) / m, (e / (1 - m) - k) / (k - e)


def hertz(kx, ky, material=STEEL):
    """(C, P): a point contact's approach delta = C Q^(2/3) (mm) and its largest
    pressure p0 = 3 Q / (2 pi a b) = P Q^(1/3) (MPa), Q in N; kx, ky (1/mm) the
    relative curvatures along the two principal directions (each the sum of both
    bodies' curvatures, convex > 0; 2A and 2B of the module docstring), both bodies of
    ``material`` (E N/mm^2, nu). Any ratio of them: e from B / A by Brent's method on
    :func:`elliptic_terms` (e = 0 for a circle)."""
    e_mod, nu = material
    e_star = e_mod / (2 * (1 - nu ** 2))
    a_half, b_half = sorted((kx / 2, ky / 2))  # A <= B
    if a_half <= 0:
        raise ValueError("a point contact needs both relative curvatures > 0")
    ratio = b_half / a_half
    m = 0.0
    if ratio > 1:
        m = brentq(lambda m: elliptic_terms(m)[2] - ratio, 0.0, 1 - 1e-16, xtol=1e-300, rtol=1e-14)
    k_int, share, _ = elliptic_terms(m)
    a = (3 * share / (2 * math.pi * a_half * e_star)) ** (1 / 3)  # at Q = 1 N
    return a_half * a ** 2 * k_int / share, 3 / (2 * math.pi * a * a * math.sqrt(1 - m))


def of(design, youngs_modulus=STEEL[0]):
    """The :class:`Bearing` of a design; ``youngs_modulus`` the flexspline's (N/mm^2)."""
    balls, ball, r_pw, ring, bore = geometry(design)
    kappa = 1 / design.r_m + float(curvature_change(design, np.array([0.0]))[0])
    inner = 1 / (1 / kappa - (design.r_m - (r_pw - ball / 2)))
    outer = 1 / (1 / kappa - (design.r_m - (r_pw + ball / 2)))
    across = 2 / ball - 1 / (CONFORMITY * ball)
    c_in, p_in = hertz(2 / ball + inner, across)
    c_out, p_out = hertz(2 / ball - outer, across)
    b, s, e_b = design.face_width, design.rim, STEEL[0]
    ei = b * (youngs_modulus * s ** 3 + e_b * ring ** 3) / 12
    ea = b * (youngs_modulus * s + e_b * ring)
    return Bearing(balls, ball, r_pw, ring, bore, c_in + c_out, ei, ea, max(p_in, p_out), cam_shape(design))


def green(bearing, angle):
    """g(angle) (mm/N): the ring's radial displacement per newton of a radial point load
    at angle 0 (module docstring), for an array of angles (rad)."""
    radius = bearing.bore
    n = np.arange(2, SERIES * bearing.balls + 2, dtype=float)
    weights = 1 / (n ** 2 - 1) ** 2
    series = np.cos(np.multiply.outer(np.asarray(angle, dtype=float), n)) @ weights
    return radius / (2 * math.pi * bearing.ea) + radius ** 3 / (math.pi * bearing.ei) * series


@functools.lru_cache(maxsize=16)
def _influence(bearing, offset):
    """(G, g, w): the ring's flexibility between the balls (mm/N, circulant), its
    displacement at each ball per newton at both major axes (mm/N) and the cam's
    displacement at each ball (mm)."""
    z = bearing.balls
    psi = offset + 2 * math.pi * np.arange(z) / z
    ring = green(bearing, 2 * math.pi * np.arange(z) / z)  # g(psi_j - psi_k) depends on j - k only
    flex = ring[(np.arange(z)[:, None] - np.arange(z)[None, :]) % z]
    return flex, green(bearing, psi) + green(bearing, psi - math.pi), imposed(bearing, psi)


def ball_loads(bearing, load, offset=0.0):
    """(Q, u): each ball's load (N) and compression (mm; negative: the ring lifted off
    it) under the radial load ``load`` W >= 0 (N) at both major axes and the cam's
    preload, ball 0 at angle ``offset`` (rad) from the major axis.

    Solved for the compressions: with Q(u) = (max(u, 0) / C)^(3/2) the conditions of
    the module docstring are the one equation R(u) = u + G Q(u) - (w + W g) = 0, smooth
    (dQ/du = 3/2 u^(1/2) / C^(3/2) vanishes at contact), whose Jacobian I + G diag(dQ/du)
    Newton's method takes to the root, halving a step that does not shrink |R|. Its
    loads are those of the complementary energy's minimum (:func:`ball_loads_by_energy`,
    tested to 1e-4 of the largest), in a twelfth of the time (benchmarks/bench_load.py)."""
    z = bearing.balls
    flex, unit_push, cam = _influence(bearing, offset)
    push = max(load, 0.0) * unit_push + cam
    if not np.any(push > 0):
        return np.zeros(z), push
    c15 = bearing.contact ** 1.5
    u = push.copy()
    scale = float(np.abs(push).max())

    def residual(u):
        q = np.maximum(u, 0.0) ** 1.5 / c15
        return u + flex @ q - push, q

    r, q = residual(u)
    for _ in range(NEWTON_STEPS):
        norm = float(np.abs(r).max())
        if norm <= NEWTON_TOLERANCE * scale:
            return q, u
        slope = 1.5 * np.sqrt(np.maximum(u, 0.0)) / c15
        on = slope > 0  # the Jacobian's other columns are the identity's
        step = r.copy()
        if on.any():
            step[on] = np.linalg.solve(np.eye(int(on.sum())) + flex[np.ix_(on, on)] * slope[on][None, :], r[on])
            step[~on] = r[~on] - flex[np.ix_(~on, on)] @ (slope[on] * step[on])
        t = 1.0
        while True:
            trial, q_trial = residual(u - t * step)
            if float(np.abs(trial).max()) < norm or t < 1e-6:
                break
            t /= 2
        u, r, q = u - t * step, trial, q_trial
    raise ArithmeticError(f"the bearing's ball loads did not converge in {NEWTON_STEPS} Newton steps")


def ball_loads_by_energy(bearing, load, offset=0.0):
    """Q (N): the ball loads of :func:`ball_loads` by a second method, the minimum of
    the complementary energy Q.G.Q / 2 - (w + W g).Q + 3/5 C sum Q^(5/3) over Q >= 0
    (scipy's L-BFGS-B, the unknowns in units of max|w + W g| / (max|G| Z_b)). Slower;
    kept for the tests and the benchmark that measure Newton's method against it."""
    flex, unit, cam = _influence(bearing, offset)
    push = load * unit + cam
    scale = float(np.abs(push).max() / np.abs(flex).max()) / bearing.balls

    def energy(x):
        q = np.maximum(x, 0.0) * scale
        fq = flex @ q
        return (0.5 * q @ fq - push @ q + 0.6 * bearing.contact * np.sum(q ** (5 / 3)),
                (fq - push + bearing.contact * q ** (2 / 3)) * scale)
    found = minimize(energy, np.ones(bearing.balls), jac=True, method="L-BFGS-B",
                     bounds=[(0.0, None)] * bearing.balls, options={"ftol": 1e-16, "gtol": 1e-14, "maxiter": 20000})
    return np.maximum(found.x, 0.0) * scale


def give(bearing, load):
    """The bearing's radial give at the major axis (mm) under W = ``load`` (N) at each
    major axis: how much further in than under the cam's preload alone the load moves
    the ring there, the larger of a ball under the major axis and the major axis between
    two balls (module docstring)."""
    if bearing is None or load <= 0:
        return 0.0
    return max(load * under - float(ring @ (ball_loads(bearing, load, offset)[0] - preload(bearing, offset)))
               for offset, under, ring in _at_major_axis(bearing))


@functools.lru_cache(maxsize=16)
def _preload(bearing, offset):
    q = ball_loads(bearing, 0.0, offset)[0]
    q.setflags(write=False)
    return q


def preload(bearing, offset=0.0):
    """Each ball's load (N) from the cam alone (W = 0), ball 0 at ``offset`` (rad) from
    the major axis: what bends the ring over the balls into the wave generator's shape."""
    return _preload(bearing, float(offset))


def pressure(bearing, load):
    """The largest Hertz pressure p0 (MPa) of the balls under W = ``load`` (N) at each
    major axis and the cam's preload, over both ball positions of :func:`give` (0
    without a bearing)."""
    if bearing is None:
        return 0.0
    most = max(float(ball_loads(bearing, load, offset)[0].max()) for offset, _, _ in _at_major_axis(bearing))
    return bearing.pressure * most ** (1 / 3)


@functools.lru_cache(maxsize=16)
def _at_major_axis(bearing):
    """((offset, g(0) + g(pi), g(-psi_j)) for a ball under the major axis and for the
    major axis between two balls."""
    out = []
    for offset in (0.0, math.pi / bearing.balls):
        psi = offset + 2 * math.pi * np.arange(bearing.balls) / bearing.balls
        out.append((offset, float(green(bearing, np.array([0.0, math.pi])).sum()), green(bearing, -psi)))
    return tuple(out)


def for_design(design, youngs_modulus=STEEL[0]):
    """The :class:`Bearing` of a design whose wave generator runs on one, else None."""
    return of(design, youngs_modulus) if design.wave_generator in WITH_BEARING else None
