"""Loaded tooth contact: how a torque on the flexspline shares out over its teeth.

The circular spline is fixed, the wave generator stands at progress s (rad, as in
:mod:`.flexspline`), a torque T (N mm) acts on the flexspline. Every flexspline tooth
k around the whole circumference sits at its own wave-generator angle phi_k
(2 pi k / Z_F - s, taken into the wave [-pi/2, pi/2)). From the exact geometry
(:mod:`.clearance`: the tooth placed by the kinematics against the final curves):

- the contact point q_k of its loaded side (the right side for T > 0, the left one for
  T < 0; tip rounding and root fillet included): the point that the twist closes first,
  the smallest g(q) / a(q) over the side (:func:`pairs_at`);
- g_k: its initial gap to the circular spline's final curves, the normal distance (mm);
- n_k: the curves' normal at the nearest point (turning continuously along them), and
  the lever arm a_k = (q_k x n_k)_z (mm): a twist theta of the flexspline about the axis
  moves the tooth point q_k along n_k by a_k theta.

Each pair is a spring of compliance c_k (mm/N, :func:`pair_compliance`); the force of
a pair is F_k = max(0, a_k theta - g_k) / c_k (no pair in tension), and the mesh twist
theta solves the moment balance

    sum_k F_k a_k = |T|

exactly: the moment is piecewise linear and increasing in theta, with a break where
each pair closes (theta_k = g_k / a_k); the pairs that touch are found, not assumed.
The flexspline's own torsion between the teeth and the diaphragm (a cup or hat) adds
T L / (G J), J = 2 pi r_m^3 t (thin-walled tube: Roark, Formulas for Stress and
Strain, table 10.1), to the output twist.

Compliance of a pair (:func:`pair_compliance`): both teeth (:func:`tooth_compliance`,
a weighted sum of five terms, :func:`tooth_terms`: the bending and shear of the tooth
over its outline's own widths, the turn and slide of its root section on its rim as an
elastic layer, and the radial share's compression; the weights TOOTH_FIT fitted to the
project's CalculiX tooth model, :mod:`freecad_harmonic.cad.fem_checks`, and checked on
designs kept out of the fit) plus the contact flattening of a line contact,
4 (1 - nu^2) / (pi E b) (the Weber-Banaschek approach without its logarithm; Johnson,
Contact Mechanics, ch. 5).
"""
import functools
import math
from collections import namedtuple

import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.special import j0

from . import parallel, rims
from .clearance import SLACK, flank_sampled, place_each, placed
from .envelope import golden_max
from .errors import DesignError
from .kinematics import wave_generator
from .material import STEEL  # (E N/mm^2, nu) of the default material

Pairs = namedtuple("Pairs", "phi gap arm alpha height radial kappa width section reach",
                   defaults=(None, None, None, None, None))
"""Per flexspline tooth (arrays of Z_F): its wave-generator angle phi (rad), gap (mm),
lever arm (mm), the normal's angle alpha to the tooth's tangential direction (rad),
the contact height above the flexspline root (mm), the normal's outward radial share
radial = n . q / |q| (a pair force F pushes the circular spline outward by F radial)
and the relative curvature kappa = kappa_F + kappa_C (1/mm; each convex positive) of
the flexspline flank and the circular-spline flank at the contact; width: the face
width each pair carries (mm) and section: its section's index (0 rear), for a drive
loaded over several sections (:class:`Section`; then the arrays are per section, one
block of Z_F after another); reach: the twist (rad, one per pair) up to which every
pair's contact is the one the twist closes first (:func:`pairs_at`), None: any."""

Section = namedtuple("Section", "design outline width")
"""One axial section of the face width as built: its single-section design (its own
omega*), its tooth outline (relief included) and the face width it carries (mm)."""

Load = namedtuple("Load", "torque twist mesh_twist forces loaded max_force pairs compliance")
"""torque (N mm); twist (rad): mesh twist plus the tube's torsion; forces (N, one per
pair of :class:`Pairs`: Z_F, or Z_F per section); loaded: how many tooth pairs carry
force; max_force (N): the largest force on one tooth (its sections summed, :func:`per_tooth`);
pairs: the :class:`Pairs`; compliance (mm/N, one per pair)."""


#: the longest outline segment (x m) the contact search takes: longer ones are split
DENSE = 0.02


#: the trapezoid rule (numpy 2 names it trapezoid, numpy 1.24 trapz)
_trapezoid = getattr(np, "trapezoid", None) or np.trapz


def densified(outline, step, where=False):
    """The outline with every segment longer than ``step`` (mm) split evenly (a polyline
    tooth of a few corner points has no vertex on its flanks otherwise). With
    ``where``, also (k, t): each point lies on the given outline's segment k at its
    parameter t in [0, 1] (t = 0 on vertex k)."""
    o = np.asarray(outline, dtype=float)
    length = np.hypot(*np.diff(o, axis=0).T)
    parts = np.maximum(1, np.ceil(length / step).astype(int))
    seg = np.repeat(np.arange(len(o) - 1), parts)
    t = np.concatenate([np.arange(1, n + 1) / n for n in parts])
    seg, t = np.r_[0, seg], np.r_[0.0, t]
    out = o if parts.max() == 1 else np.vstack([o[:1]] + [a + (np.arange(1, n + 1)[:, None] / n) * (b - a)
                                                           for a, b, n in zip(o[:-1], o[1:], parts)])
    return (out, (seg, t)) if where else out


#: pairs_at finds each pair's first contact exactly for twists up to this (rad, 6.9
#: arcmin; a drive twists some 1e-4 to 1e-3 rad at its rated torque): the teeth that
#: cannot close by then are not searched further; a load that twists the mesh beyond
#: it is solved again with every tooth searched (:class:`Unreached`)
REACH = 2e-3


def pairs_at(design, outline, curves, progress=0.0, flank="right", reach=REACH):
    """The :class:`Pairs` of every flexspline tooth at wave-generator progress s (rad)
    for the loaded flank ``flank``; ``curves``: clearance.Curves, whose whole profile
    (tip lands and fillets included: a flank that touches them there is loaded as
    well) gives the gaps, nearest points and normals. Each pair's contact is the point
    of the tooth's loaded side that the twist closes first (:func:`_closing_vertex`,
    :func:`_contact`), exact for every pair that closes within ``reach`` (rad).
    ``progress`` an array (P,): every tooth at each, in one search, the arrays P blocks
    of Z_F (:func:`meshes_over`). The wave repeats every pi: for an even Z_F the teeth
    k and k + Z_F / 2 share their phi and their pair, which is found once."""
    curves = getattr(curves, "full", curves)
    z_f = design.z_flex
    repeat = math.gcd(z_f, 2)
    k = np.arange(z_f // repeat)
    s = np.atleast_1d(np.asarray(progress, dtype=float))
    phi = (2 * np.pi * k / z_f)[None, :] - s[:, None]
    phi = ((phi + np.pi / 2) % np.pi - np.pi / 2).ravel()  # the wave each tooth is in
    pairs = _pairs_of(design, outline, curves, phi, flank, reach)
    if repeat == 1:
        return pairs
    return Pairs(*[None if v is None else np.tile(v.reshape(len(s), 1, len(k)), (1, repeat, 1)).ravel()
                   for v in pairs])


def _pairs_of(design, outline, curves, phi, flank, reach):
    """:func:`pairs_at` of flexspline teeth at the wave-generator angles ``phi`` (z,)."""
    z = len(phi)
    wg = wave_generator(design)
    original = np.asarray(outline, dtype=float)
    outline, (seg, par) = densified(original, DENSE * design.module, where=True)
    left, right = halves(outline, design.r_m)
    side = right if flank == "right" else left
    pts = outline[side]
    pose = wg.pose(phi)
    q, shape = placed(pts, wg, phi)
    q = q.reshape(shape + (2,))
    # each tooth's flank vertex nearest the curves (the teeth taken in order of phi as
    # the samples of a sweep, pruned by clearance.flank_sampled: bitwise the smallest
    # over every vertex), then the vertex that the twist brings into contact first
    order = np.argsort(phi, kind="stable")
    inside = curves.inside(q.reshape(-1, 2)).reshape(shape)
    j, floor = np.empty(z, dtype=int), np.empty(shape)
    _, j[order], floor[order] = flank_sampled(curves, q[order], inside[order], SLACK * design.module, bounds=True)
    sense = -1.0 if flank == "right" else 1.0  # the twist of a positive torque closes the right flanks
    j = _closing_vertex(curves, q, j, floor, sense, reach)
    at, (gap, pk, n, arm, _) = _contact(curves, pts, pose, j, sense, reach)
    contact = _along(pts, at)  # in the tooth frame
    qk = place_each(contact, pose)
    tangential = np.column_stack([np.cos(pose.psi), -np.sin(pose.psi)])  # the tooth frame's +x, placed
    alpha = np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", n, tangential)), 0.0, 1.0))
    r_root = np.hypot(outline[:, 0], outline[:, 1] + design.r_m).min()
    height = np.hypot(contact[:, 0], contact[:, 1] + design.r_m) - r_root
    radial = np.einsum("ij,ij->i", n, qk) / np.hypot(*qk.T)
    # the flank's curvature on the outline as given (a split segment would put its turn
    # into one vertex): at its vertices, and between them linearly along the outline
    # (a point midway between two vertices takes neither's alone: which one is nearer
    # would be decided by rounding)
    bend = _convex_curvature(original, np.arange(len(original)))
    where = _along((seg + par)[side][:, None], at)[:, 0]  # the given outline's vertex index, fractional
    k = np.minimum(np.floor(where).astype(int), len(original) - 2)
    t = where - k
    kappa = (1 - t) * bend[k] + t * bend[k + 1] + _curve_curvature(curves, pk)
    return Pairs(phi, np.maximum(gap, 0.0), arm, alpha, np.maximum(height, 0.0), radial, kappa,
                 reach=np.full(z, float(reach)))


def halves(outline, r_m):
    """(left, right) index arrays of an outline's two sides, split at its tip (the
    vertex farthest from the flexspline centre), each whole from the tip to its root
    end: any point of a side may carry a pair's load, the tip's rounding and the root
    fillet included; which one does is the one the twist closes first."""
    r = np.hypot(outline[:, 0], outline[:, 1] + r_m)
    tip = int(np.argmax(r))
    return np.arange(tip + 1), np.arange(tip, len(outline))


def _along(points, at):
    """Points (z, d) at fractional positions ``at`` (z,) along the rows of ``points``
    (n, d): linear between neighbouring rows."""
    v = np.clip(np.floor(at).astype(int), 0, len(points) - 2)
    f = (at - v)[:, None]
    return points[v] + f * (points[v + 1] - points[v]) if len(points) > 1 else points[np.zeros(len(at), int)]


def _approach(curves, q, sense):
    """(gap, foot, normal, arm, closing) of placed flank points q (m, 2): the signed
    distance to the curves (the whole profile; negative inside the circular spline),
    its nearest point, the normal there into the circular spline
    (:meth:`.clearance.Curves.normal`: it turns continuously along the curves), the
    lever arm a = sense (q x n) of the twist that closes this side (mm; a <= 0: the
    twist opens it) and the twist that closes the gap, gap / a (rad; inf where a <= 0)."""
    gap, foot, n = curves.normal(q)
    arm = sense * (q[:, 0] * n[:, 1] - q[:, 1] * n[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        closing = np.where(arm > 0, gap / np.where(arm > 0, arm, 1.0), np.inf)
    return gap, foot, n, arm, closing


def _closing_vertex(curves, q, j, floor, sense, reach=np.inf):
    """Each tooth's flank vertex (z,) that the twist brings into contact first: the
    smallest closing twist gap / a over the flank (:func:`_approach`), from the vertex
    j nearest the curves and the lower bounds ``floor`` (z, n) of every vertex's gap.
    a <= |q|, so a vertex whose floor exceeds the best closing twist times |q| cannot
    close sooner and is not measured. The nearest vertex is not always the one: near
    the tip the nearest point of the curves can lie straight out from the axis (a
    lever arm of 0.07 mm against 19.9 on the flank of the same tooth). Only twists up
    to ``reach`` (rad) are searched: a tooth whose vertices cannot close by then keeps
    a vertex that closes later, which carries nothing below it."""
    z = len(j)
    rows = np.arange(z)
    best = _approach(curves, q[rows, j], sense)[4]
    limit = np.clip(best, 0.0, reach)  # a negative closing twist needs a negative gap
    cand = floor <= limit[:, None] * np.hypot(q[..., 0], q[..., 1])
    cand[rows, j] = False
    ri, vi = np.nonzero(cand)
    if len(ri):
        tau = _approach(curves, q[ri, vi], sense)[4]
        better = np.full(z, np.inf)
        np.minimum.at(better, ri, tau)
        win = tau == better[ri]
        first = np.full(z, np.iinfo(np.int64).min)
        np.maximum.at(first, ri[win], -vi[win])  # minus the lowest vertex index among equals
        take = better < best
        j = np.where(take, -first, j)
    return j


#: golden-section steps of a pair's contact between the vertices either side of its
#: vertex (two segments, about 2 DENSE m, narrowed 0.618^16 = 4.5e-4 times: 4 nm on the
#: default)
CONTACT_ITERATIONS = 16


def _contact(curves, pts, pose, j, sense, reach=np.inf):
    """(at, (gap, foot, normal, arm, closing)): each tooth's contact along its side's
    vertices ``pts`` (n, 2) placed at ``pose`` (z,), from its vertex j (z,) of the
    smallest closing twist: the smallest closing twist between the vertices j - 1 and
    j + 1 by golden section (``at``: the position as a fractional vertex index), taken
    where it is smaller than at j itself. Between two vertices the contact so moves
    continuously as the wave generator turns; a vertex alone would jump from one to
    the next (the contact height by a vertex spacing, DENSE m, and the loaded twist
    with it: 0.28 against 0.03 arcsec of transmission error on the default). Teeth
    whose vertex closes only beyond ``reach`` (rad) keep it: they carry nothing below."""
    n = len(pts)
    at = j.astype(float)
    vertex = _approach(curves, place_each(pts[j], pose), sense)
    near = vertex[4] < reach
    if near.any():
        sub = type(pose)(*[np.asarray(v)[near] for v in pose])
        jn = j[near]
        lo, hi = np.maximum(jn - 1, 0).astype(float), np.minimum(jn + 1, n - 1).astype(float)

        def minus_closing(x):
            return -_approach(curves, place_each(_along(pts, x), sub), sense)[4]

        f, x = golden_max(minus_closing, lo, hi, CONTACT_ITERATIONS)
        at[near] = np.where(-f < vertex[4][near], x, at[near])
    there = _approach(curves, place_each(_along(pts, at), pose), sense)
    return at, there


def _menger(a, b, c):
    """Signed curvature (1/mm) of the circle through a, b, c (n, 2): positive when
    the path a -> b -> c turns left."""
    ab, bc, ac = b - a, c - b, c - a
    cross = ab[:, 0] * bc[:, 1] - ab[:, 1] * bc[:, 0]
    return 2 * cross / np.maximum(np.hypot(*ab.T) * np.hypot(*bc.T) * np.hypot(*ac.T), 1e-300)


def _convex_curvature(points, vertex):
    """Curvature (1/mm) of a polyline at its vertices ``vertex``, positive where it
    turns right: convex for the tooth outline (it runs left root, tip, right root with
    the tooth below it) and for the circular spline's curves (they run with rising
    polar angle, clockwise, the circular spline's material on their left)."""
    i = np.clip(vertex, 1, len(points) - 2)
    return -_menger(points[i - 1], points[i], points[i + 1])


def _curve_curvature(curves, points):
    """Curvature (1/mm) of the circular spline's curves at their vertices nearest
    ``points``, the circular spline's tooth convex positive."""
    return _convex_curvature(curves.p, curves.tree.query(points)[1])


#: the height above the root circle, as a share of the tooth height, where the root
#: thickness s_f of the foundation term is measured (the root fillets end below it)
ROOT_LEVEL = 0.1


def widths(outline, heights):
    """The tooth outline's width (mm) at ``heights`` (mm above its lowest point)."""
    o = np.asarray(outline, dtype=float)
    tip = int(np.argmax(o[:, 1]))
    low = o[:, 1].min()
    left, right = o[: tip + 1], o[tip:][::-1]  # both rising towards the tip
    level = low + np.asarray(heights, dtype=float)
    x_left = np.interp(level, np.maximum.accumulate(left[:, 1]), left[:, 0])
    x_right = np.interp(level, np.maximum.accumulate(right[:, 1]), right[:, 0])
    return x_right - x_left


def root_thickness(outline):
    """s_f (mm): the tooth outline's width at ROOT_LEVEL of its height above the root."""
    o = np.asarray(outline, dtype=float)
    return float(widths(o, ROOT_LEVEL * (o[:, 1].max() - o[:, 1].min())))


#: heights of the integration along the tooth (:func:`_beam_integrals`), from its root
#: to its tip: 1e-3 of the tooth height apart (4e-4 of the module on the default)
BEAM_POINTS = 4001

#: the layer factor's integration: u = k s_f / 2 up to LAYER_U, LAYER_POINTS points
LAYER_U = 400.0
LAYER_POINTS = 40001


def _layer_kernel(t, kappa):
    """K(t), t = k h: the surface compliance of an elastic layer of depth h bonded to a
    rigid base against that of a half-plane, for a surface load of wave number k
    (plane elasticity by Fourier transform; Kolosov's kappa):

        K = (2 kappa sinh 2t - 4 t) / (2 kappa cosh 2t + 1 + kappa^2 + 4 t^2),

    written with sech 2t so that it stays finite; K -> 1 for t -> inf (half-plane) and
    K -> 4 t (kappa - 1) / (kappa + 1)^2 for t -> 0 (the thin layer: Winkler's
    foundation of the constrained modulus)."""
    sech = 2 * np.exp(-2 * t) / (1 + np.exp(-4 * t))
    return (2 * kappa * np.tanh(2 * t) - 4 * t * sech) / (2 * kappa + (1 + kappa ** 2 + 4 * t ** 2) * sech)


@functools.lru_cache(maxsize=256)
def layer_factor(depth, root, nu=STEEL[1]):
    """F (1): the root's turn on an elastic layer of ``depth`` h (mm, the rim under the
    tooth root, held on its lower face) against the turn on a half-plane, for the root
    moment spread over the root section of width ``root`` s_f (mm) as Navier's linear
    pressure p(x) ~ x, |x| < a = s_f / 2; plane stress, kappa = (3 - nu) / (1 + nu).
    With the transform p^(k) ~ (sin ka - ka cos ka) / k^2 and u = k a, the work of the
    moment through the turn gives

        F = int_0^inf g(u) K(u h / a) du / int_0^inf g(u) du,  g = (sin u - u cos u)^2 / u^5

    (the tail beyond LAYER_U, where g ~ cos^2 u / u^3 and K hardly changes, adds
    1 / (4 U^2) to the lower integral and K(U h / a) / (4 U^2) to the upper one).
    F -> 1 for h >> s_f; None or inf for h: 1."""
    if depth is None or not np.isfinite(depth):
        return 1.0
    kappa = (3 - nu) / (1 + nu)
    u = np.linspace(0.0, LAYER_U, LAYER_POINTS)
    g = np.zeros_like(u)  # g ~ u / 9 at u -> 0
    g[1:] = (np.sin(u[1:]) - u[1:] * np.cos(u[1:])) ** 2 / u[1:] ** 5
    tail = 1 / (4 * LAYER_U ** 2)
    k = _layer_kernel(u * 2 * depth / root, kappa)
    return float((_trapezoid(g * k, u) + tail * k[-1]) / (_trapezoid(g, u) + tail))


def _slide_kernel(t, kappa):
    """K_t(t), t = k h: the tangential surface compliance of an elastic layer of depth h
    bonded to a rigid base, for a tangential surface traction of wave number k, against
    the half-plane's (plane elasticity by Fourier transform, as :func:`_layer_kernel`):

        K_t = (2 kappa sinh 2t + 4 t) / (2 kappa cosh 2t + 1 + kappa^2 + 4 t^2);

    K_t -> 1 for t -> inf and K_t -> 4 t / (kappa + 1) for t -> 0 (the thin layer's
    shear, u = tau h / G)."""
    sech = 2 * np.exp(-2 * t) / (1 + np.exp(-4 * t))
    return (2 * kappa * np.tanh(2 * t) + 4 * t * sech) / (2 * kappa + (1 + kappa ** 2 + 4 * t ** 2) * sech)


#: the root slide's integral starts at SLIDE_FROM x min(1, a / h) (see slide_factor)
SLIDE_FROM = 1e-4
#: the depth (x s_f) of the layer under a tooth said to stand on a half-plane, for its
#: root slide (a half-plane has no finite slide)
SLIDE_DEPTH = 10.0


@functools.lru_cache(maxsize=256)
def slide_factor(depth, root, nu=STEEL[1]):
    """S (1): the tangential give of the root section (width ``root`` s_f mm, half-width
    a) as a rigid punch sliding on an elastic layer of ``depth`` h mm held below, the
    root's shear Q spread as the rigid punch's traction q(x) ~ 1 / sqrt(a^2 - x^2)
    (Johnson, Contact Mechanics, 2.8; its transform ~ J0(k a)), by the work of Q through
    the give u = 2 S Q / (pi E b):

        S = int_0^inf J0(u)^2 K_t(u h / a) / u du

    on a logarithmic grid (d u / u = d ln u: the kernel's step near u = a / h is resolved
    however deep the layer), from u_0 = SLIDE_FROM x min(1, a / h) (below it the
    integrand is 4 h / (a (kappa + 1)) and adds that times u_0) up to LAYER_U (beyond it,
    where J0^2 ~ 1 / (pi u) on average, the tail adds K_t(U h / a) / (pi U)). Finite for
    every finite h; a half-plane (h -> inf) has no finite give in plane strain or
    stress (S grows as ln(h / a)), so ``depth`` must be finite."""
    kappa = (3 - nu) / (1 + nu)
    ratio = 2 * depth / root  # h / a
    u0 = SLIDE_FROM * min(1.0, 1.0 / ratio)
    log_u = np.linspace(np.log(u0), np.log(LAYER_U), LAYER_POINTS)
    u = np.exp(log_u)
    k = _slide_kernel(u * ratio, kappa)
    return float(_trapezoid(j0(u) ** 2 * k, log_u) + 4 * ratio / (kappa + 1) * u0 + k[-1] / (np.pi * LAYER_U))


#: the tooth formula's terms (:func:`tooth_terms`) and the weight of each in the
#: compliance (:func:`tooth_compliance`), fitted to the project's CalculiX tooth model
#: (:func:`freecad_harmonic.cad.fem_checks.tooth_checks`) over the designs and contact
#: heights of docs/load.md, the way Sainsot, Velex and Duverger (2004) fitted the gear
#: body's term; the fit, its designs and the designs it was checked on are in docs/load.md
TOOTH_TERMS = ("bending", "shear", "root turn", "root slide", "compression")
TOOTH_FIT = (0.837, 0.524, 1.380, 1.007, 1.421)


def tooth_terms(design, height, alpha, outline, width=None, material=STEEL, depth=None):
    """The five terms of one tooth's compliance along the contact normal (mm/N, last
    axis: :data:`TOOTH_TERMS`), for the normal force F at ``alpha`` to the tooth's
    tangential direction pressing on its flank at ``height`` y above its root, x_c off
    the tooth's axis (half the outline's width there). The root moment at height eta,
    M = F (cos alpha (y - eta) - sin alpha x_c) (the radial share pushes towards the root
    and turns the other way), and the shear Q = F cos alpha, on the outline's width s(eta)
    (at most two pitches) and face width b:

    - bending: int_0^y (cos alpha (y - eta) - sin alpha x_c)^2 / (E b s^3 / 12) d eta;
    - shear: cos^2 alpha int_0^y 1.2 / (G b s) d eta (Timoshenko);
    - root turn: the root section s_f (:func:`root_thickness`) turned by the root moment
      like a rigid punch on a half-plane, 16 (cos alpha y - sin alpha x_c)^2 /
      (pi E b s_f^2) (plane stress; Johnson, Contact Mechanics, 5.2; Weber's foundation
      term), times :func:`layer_factor` on a rim of ``depth`` h held below (None: the
      half-plane);
    - root slide: the root section slid by Q on that layer, cos^2 alpha 2 S / (pi E b)
      (:func:`slide_factor`; for ``depth`` None, a layer of SLIDE_DEPTH x s_f);
    - compression: the radial share's squeeze of the tooth, sin^2 alpha int_0^y
      1 / (E b s) d eta.

    The integrals of every height come from one table (:func:`_beam_integrals`): with
    A = cos alpha y - sin alpha x_c the moment is A - cos alpha eta, so the bending is
    12 / (E b) (A^2 J_0 - 2 A cos alpha J_1 + cos^2 alpha J_2), J_k(y) = int_0^y
    eta^k / s^3 d eta."""
    e, nu = material
    g = e / (2 * (1 + nu))
    b = width or design.face_width
    o = np.asarray(outline, dtype=float)
    y = np.atleast_1d(np.maximum(height, 0.05 * design.module)).astype(float)
    alpha = np.broadcast_to(alpha, y.shape)
    ca, sa = np.cos(alpha), np.sin(alpha)
    x_c = 0.5 * widths(o, y)
    j0_, j1_, j2_, j_inv = _beam_integrals(o, design.module, y)
    lever = ca * y - sa * x_c  # A: the moment's lever at the root
    bend = 12 * (lever ** 2 * j0_ - 2 * lever * ca * j1_ + ca ** 2 * j2_) / (e * b)
    shear = ca ** 2 * 1.2 * j_inv / (g * b)
    s_f = root_thickness(o)
    turn = 16 * lever ** 2 / (np.pi * e * b * s_f ** 2) * layer_factor(depth, s_f, nu)
    layer = SLIDE_DEPTH * s_f if depth is None or not np.isfinite(depth) else depth
    slide = ca ** 2 * 2 * slide_factor(float(layer), float(s_f), nu) / (np.pi * e * b)
    squeeze = sa ** 2 * j_inv / (e * b)
    out = np.stack([bend, shear, turn, slide, squeeze], axis=-1)
    return out if np.ndim(height) else out[0]


def _beam_integrals(outline, module, heights):
    """(J_0, J_1, J_2, I) at ``heights`` y (mm): J_k = int_0^y eta^k / s^3 d eta and
    I = int_0^y 1 / s d eta over the outline's width s(eta) (:func:`widths`, held
    within 1e-3 m and two pitches, 2 pi m) at eta above its root; the cumulative
    trapezoid rule on BEAM_POINTS heights from the root up to the tip or the highest
    y (scipy's cumulative_trapezoid), linear between them."""
    o = np.asarray(outline, dtype=float)
    top = max(float(np.ptp(o[:, 1])), float(np.max(heights)))
    eta = np.linspace(0.0, top, BEAM_POINTS)
    s = np.clip(widths(o, eta), 1e-3 * module, 2 * np.pi * module)
    cubed = 1.0 / s ** 3
    table = cumulative_trapezoid([cubed, eta * cubed, eta ** 2 * cubed, 1.0 / s], eta, initial=0.0)
    return [np.interp(heights, eta, t) for t in table]


def tooth_compliance(design, height, alpha, outline, width=None, material=STEEL, depth=None):
    """One tooth's compliance along the contact normal (mm/N), loaded at ``height`` above
    its root with the normal at ``alpha`` to the tangential direction: the weighted sum
    TOOTH_FIT . :func:`tooth_terms` (bending, shear, the root's turn and slide on its rim
    as a layer of ``depth`` mm held below, the radial share's compression)."""
    return tooth_terms(design, height, alpha, outline, width, material, depth) @ np.asarray(TOOTH_FIT)


def pair_compliance(design, pairs, width=None, material=STEEL, outline=None, depth=None, outer_diameter=0.0):
    """Compliance of each pair along its normal (mm/N), see the module docstring: both
    teeth (:func:`tooth_compliance`; the flexspline's on its rim s as a layer, the
    circular spline's on its rim out to the outer diameter as built, a layer of depth
    D_o / 2 - r_G (:func:`.rims.outer_diameter` of ``outer_diameter`` mm, 0: the
    default), loaded at 1.8 m minus the flexspline's contact height from its root, taken
    with the flexspline tooth's widths) and the line contact."""
    e, nu = material
    b = width or design.face_width
    outline = design.outline() if outline is None else outline
    depth = design.rim if depth is None else depth
    cs_depth = rims.outer_diameter(design, outer_diameter) / 2 - design.r_g
    # pairs at the same height and angle (the teeth half a turn apart) are computed once
    key, back = np.unique(np.column_stack([pairs.height, pairs.alpha]), axis=0, return_inverse=True)
    y_fs = np.maximum(key[:, 0], 0.05 * design.module)
    tooth_height = 1.8 * design.module
    y_cs = np.maximum(tooth_height - y_fs, 0.05 * design.module)  # the circular spline's tooth, from its root
    teeth = (tooth_compliance(design, y_fs, key[:, 1], outline, b, material, depth=depth)
             + tooth_compliance(design, y_cs, key[:, 1], outline, b, material, depth=cs_depth))
    contact = 4 * (1 - nu ** 2) / (np.pi * e * b)
    return (teeth + contact)[np.ravel(back)]


def tube_compliance(design, material=STEEL):
    """Torsional compliance of a cup's or hat's tube (rad / (N mm)): L / (G J),
    J = 2 pi r_m^3 t; 0 for a ring."""
    if design.body_type == "ring":
        return 0.0
    e, nu = material
    g = e / (2 * (1 + nu))
    return design.length / (g * 2 * np.pi * design.r_m ** 3 * design.wall)


def solve(pairs, compliance, torque):
    """Mesh twist theta (rad) and pair forces (N) for the moment |torque| (N mm):
    sum_k max(0, a_k theta - g_k) a_k / c_k = |T|, exactly (breakpoints sorted)."""
    a, g, c = pairs.arm, pairs.gap, compliance
    moment = abs(torque)
    if moment == 0:
        return 0.0, np.zeros_like(a)
    live = a > 0
    close = np.where(live, g / np.where(live, a, 1.0), np.inf)
    order = np.argsort(close)
    slope = offset = 0.0
    theta = None
    for idx, k in enumerate(order):
        if not np.isfinite(close[k]):
            break
        slope += a[k] ** 2 / c[k]
        offset += g[k] * a[k] / c[k]
        nxt = close[order[idx + 1]] if idx + 1 < len(order) else np.inf
        t = (moment + offset) / slope  # the moment is slope theta - offset on this segment
        if t <= nxt:
            theta = t
            break
    if theta is None:
        raise DesignError("torque", "no tooth pair can carry the torque: no flank comes into contact")
    if pairs.reach is not None and theta > np.min(pairs.reach):
        raise Unreached(theta)
    forces = np.maximum(a * theta - g, 0.0) / c
    forces[~live] = 0.0
    return float(theta), forces


class Unreached(Exception):
    """The twist (rad) is beyond the pairs' reach: find the pairs again with every
    tooth searched (``reach`` inf) and solve again (:func:`torque_curve`,
    ratings.Mesh)."""

    def __init__(self, theta):
        super().__init__(f"twist {theta:.3g} rad beyond the pairs' reach")
        self.theta = theta


def solve_reaching(find, torque, found=None):
    """(pairs, compliance, theta, forces) of the moment ``torque`` (N mm) on the mesh
    ``find(reach)`` returns ((pairs, compliance), see :func:`mesh_pairs`): on
    ``found`` (that mesh at REACH, already found) or ``find(REACH)``, and when the load
    twists it beyond the pairs' reach (:class:`Unreached`), again on ``find(inf)``,
    every tooth searched."""
    pairs, comp = find(REACH) if found is None else found
    try:
        return (pairs, comp) + solve(pairs, comp, torque)
    except Unreached:
        pairs, comp = find(np.inf)
        return (pairs, comp) + solve(pairs, comp, torque)


def mesh_pairs(design, outline, curves, progress=0.0, flank="right", sections=None, material=STEEL,
               outer_diameter=0.0, reach=REACH):
    """(pairs, compliance) of the whole face width: for one section (``sections``
    None) the design's pairs over its face width; for several, every section's pairs
    (:func:`pairs_at` on its own design and outline) with the compliance of its share
    of the face width, one block of Z_F after another (the flexspline's rim, the
    design's, under all of them). The sections act in parallel: one twist closes every
    pair of every section. ``reach``: see :func:`pairs_at`."""
    return meshes_over(design, outline, curves, [progress], flank, sections, material, outer_diameter, reach)[0]


def per_tooth(pairs, values):
    """``values`` of every pair summed over the sections: one value per flexspline
    tooth (Z_F)."""
    values = np.asarray(values, dtype=float)
    if pairs.section is None:
        return values
    return values.reshape(int(pairs.section.max()) + 1, -1).sum(axis=0)


def torque_curve(design, outline, curves, torques, progress=0.0, sections=None, material=STEEL, outer_diameter=0.0):
    """A :class:`Load` per torque (N mm) at one wave-generator progress (``sections``:
    the face width's :class:`Section` list, see :func:`mesh_pairs`; ``material``: (E in
    MPa, nu) of both splines; ``outer_diameter``: the circular spline's, mm, 0 for the
    default)."""
    meshes = {}

    def mesh(side, reach=REACH):
        if side not in meshes or reach > meshes[side][0].reach[0]:
            meshes[side] = mesh_pairs(design, outline, curves, progress, side, sections, material, outer_diameter,
                                      reach)
        return meshes[side]

    tube = tube_compliance(design, material)
    out = []
    for t in torques:
        side = "right" if t >= 0 else "left"
        pairs, comp, theta, forces = solve_reaching(functools.partial(mesh, side), t)
        teeth = per_tooth(pairs, forces)
        out.append(Load(float(t), (theta + abs(t) * tube) * (1 if t >= 0 else -1), theta, forces,
                        int(np.count_nonzero(teeth > 0)), float(teeth.max()), pairs, comp))
    return out


def stiffness(torques, twists, t1, t2):
    """Catalogue torsional stiffness (N mm / rad) of a curve T(twist) for T >= 0:
    K1 = T1 / twist(T1), K2 = (T2 - T1) / (twist(T2) - twist(T1)), K3 the slope above
    T2 (to the curve's largest torque); twists interpolated on the curve."""
    t = np.asarray(torques, dtype=float)
    w = np.asarray(twists, dtype=float)
    keep = t >= 0
    t, w = t[keep], w[keep]
    order = np.argsort(t)
    t, w = t[order], w[order]
    w1, w2 = np.interp(t1, t, w), np.interp(t2, t, w)
    top = t[-1]
    k3 = (top - t2) / (w[-1] - w2) if top > t2 and w[-1] > w2 else None
    return {"T1": t1, "T2": t2, "K1": t1 / w1 if w1 > 0 else None,
            "K2": (t2 - t1) / (w2 - w1) if w2 > w1 else None, "K3": k3}


#: lost motion is read at +- this share of the rated torque (the catalogues' +-4 %)
LOST_MOTION_SHARE = 0.04


def lost_motion(design, outline, curves, torque, progress=0.0, sections=None, material=STEEL, outer_diameter=0.0):
    """The lost motion (rad) at +-``torque`` (N mm): twist(+T) - twist(-T), each flank
    loaded from its own gaps (the mesh's clearance on both flanks plus the
    deflections; no friction, so no hysteresis)."""
    up, down = torque_curve(design, outline, curves, [abs(torque), -abs(torque)], progress, sections, material,
                            outer_diameter)
    return up.twist - down.twist


#: progresses searched together by :func:`meshes_over`
TOGETHER = 16


def meshes_over(design, outline, curves, progress, flank="right", sections=None, material=STEEL,
                outer_diameter=0.0, reach=REACH):
    """:func:`mesh_pairs` at each of the wave-generator progresses ``progress`` (P,), as
    a list of (pairs, compliance): each section's teeth at every progress found in one
    search (:func:`pairs_at` over all of them: its pruning is tighter the closer the
    teeth lie in phi), then split per progress. More than TOGETHER progresses go in
    groups of TOGETHER, the groups side by side (:func:`.parallel.side_by_side`)."""
    if len(progress) > TOGETHER:
        groups = [progress[lo:lo + TOGETHER] for lo in range(0, len(progress), TOGETHER)]
        return [m for found in parallel.side_by_side(
                    functools.partial(meshes_over, design, outline, curves, g, flank, sections, material,
                                      outer_diameter, reach) for g in groups)
                for m in found]
    z, count = design.z_flex, len(progress)
    blocks = []  # per section: (pairs, compliance) of every progress, P blocks of Z_F
    for index, (d, o, b) in enumerate([(design, outline, design.face_width)] if not sections
                                      else [(s.design, s.outline, s.width) for s in sections]):
        p = pairs_at(d, o, curves, progress, flank, reach)
        p = p._replace(width=np.full(len(p.phi), b), section=np.full(len(p.phi), index))
        depth = None if not sections else design.rim
        comp = pair_compliance(d, p, b, material, o if sections else None, depth, outer_diameter)
        blocks.append((p, comp))
    out = []
    for i in range(count):
        part = slice(i * z, (i + 1) * z)
        pairs = Pairs(*[np.concatenate([getattr(p, f)[part] for p, _ in blocks]) for f in Pairs._fields])
        out.append((pairs, np.concatenate([c[part] for _, c in blocks])))
    return out


def transmission_error(design, outline, curves, torque, count=61, sections=None, material=STEEL,
                       outer_diameter=0.0):
    """The flexspline's twist (rad) at constant torque while the wave generator turns
    one mesh period: progress s = 0 .. 2 pi / Z_F (rad), after which every tooth stands
    where its neighbour stood (the ideal mesh repeats it Z_F times per turn of the
    wave generator); returns (progress, twist). Its peak to peak is the loaded
    transmission error of the mesh (the unloaded conjugate mesh has none). The pairs of
    every progress are found together (:func:`meshes_over`); a progress twisted beyond
    REACH is solved again with every tooth searched (:func:`solve_reaching`)."""
    progress = np.linspace(0.0, 2 * np.pi / design.z_flex, count)
    side = "right" if torque >= 0 else "left"
    tube = tube_compliance(design, material)
    twist = []
    for s, found in zip(progress, meshes_over(design, outline, curves, progress, side, sections, material,
                                              outer_diameter)):
        find = functools.partial(mesh_pairs, design, outline, curves, s, side, sections, material, outer_diameter)
        theta = solve_reaching(find, torque, found)[2]
        twist.append((theta + abs(torque) * tube) * (1 if torque >= 0 else -1))
    return progress, np.array(twist)


#: NASA SP-8007 knock-down factor for the torsional buckling of thin cylinders
GAMMA_TORSION = 0.67


def buckling_torque(design, material=STEEL, knock_down=GAMMA_TORSION):
    """Torsional buckling torque (N mm) of a cup's or hat's tube (None for a ring):
    tau_cr = 0.747 gamma^(3/4) E / (1 - nu^2)^(5/8) (t / r)^(5/4) (r / L)^(1/2)
    (moderately long cylinder, Batdorf; NASA SP-8007, 1968, gamma = ``knock_down``,
    0.67: the test scatter of real tubes below the classical figure, gamma = 1, which
    a linear buckling analysis gives), T_cr = 2 pi r^2 t tau_cr, r = r_m, t the wall,
    L the body length."""
    if design.body_type == "ring":
        return None
    e, nu = material
    r, t, length = design.r_m, design.wall, design.length
    tau = 0.747 * knock_down ** 0.75 * e / (1 - nu ** 2) ** 0.625 * (t / r) ** 1.25 * (r / length) ** 0.5
    return 2 * np.pi * r ** 2 * t * tau
