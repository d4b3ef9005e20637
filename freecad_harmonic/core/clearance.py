"""The true clearance of a flexspline tooth against the final circular-spline curves,
at every wave-generator angle, per flank: the figures of a cup's or hat's sections.

The final curves (:mod:`.profile`, sampled within 1e-6 m) are a polar graph
r_CS(theta) over one pitch; copies turned by k 2 pi / Z_R (k = -3 .. 3) stand for the
neighbouring tooth spaces. At a wave-generator angle phi every vertex q of the placed
tooth outline has the signed distance

    c(q) = +|q - P| where |q| < r_CS(theta_q) (in the space),  -|q - P| beyond it,

P the nearest point of the curves' polyline (the nearest vertex's two segments: the
exact normal distance, not the radial gap turned by a slope). Per flank, c(phi) is the
smallest c of its vertices (the left flank: the outline from its start to the tip,
the right flank from the tip on). The tooth's smallest clearance is min over phi of
both, sampled at the design's steps and refined around the worst samples in
continuous phi (:func:`_refined`: a scan of each bracket, then golden section). A
tooth at phi is in contact on a flank when c(phi) - backlash <= fit_tolerance (within
the band the flanks are fitted in, once the design's backlash is taken up); the share
of the half turn that is in contact gives the tooth pairs in contact, 2 Z_F
width / 360 deg.

Against the whole profile c is 1-Lipschitz in q, to within Curves.excess: a vertex
that has moved by |dq| has changed its c by at most |dq| + excess. The smallest
clearance over the whole outline therefore measures only the vertices that can be
the smallest (:func:`sampled`, :func:`candidates`); what it leaves out it bounds,
and the values are those of measuring every vertex (tests/core/test_clearance.py).
The flank figures measure every vertex: their distance to the working flanks alone
takes its sign from the whole profile, and jumps where a vertex crosses a tip land.
"""
from collections import namedtuple

import numpy as np
from scipy.spatial import cKDTree

from .envelope import SCAN, golden_max
from .kinematics import wave_generator
from .profile import Arc, sample

Sweep = namedtuple("Sweep", "phi left right min_clearance min_phi min_theta pairs contact_range_deg "
                             "left_vertex right_vertex")
"""phi (p,) sampled angles (rad); left, right (p,) each working flank's smallest
distance to the working flanks of the curves there (mm); min_clearance (mm) over continuous phi at min_phi (rad), where the tooth
point that comes closest sits at polar angle min_theta (rad); pairs: tooth pairs in
contact per flank {"left", "right"}; contact_range_deg per flank; left_vertex,
right_vertex (p,) the outline vertex nearest the curves at each phi."""

#: copies of the tooth space either side
COPIES = 3
#: worst samples refined over continuous phi
REFINED = 6
#: golden-section steps of a refinement, after its scan of SCAN + 1 angles over two
#: sampling steps (2 deg at the default 181 steps): the scan's best bracket of a sixth of
#: a step shrinks by 0.618^22, to 1e-7 rad
REFINE_ITERATIONS = 22


class Curves:
    """The final curves as a polyline over several pitches, with a nearest-point tree;
    with ``working`` (r_low, r_high), only the flank curves between those radii (the
    working flanks: contact there is flank contact)."""

    def __init__(self, parts, pitch, module, working=None):
        pts = sample(parts, arc_sagitta=1e-6 * module)
        if working is not None:
            flank = sample([p for p in parts if not isinstance(p, Arc)], arc_sagitta=1e-6 * module)
            r = np.hypot(*flank.T)
            self.full = Curves(parts, pitch, module)
            pts = flank[(r > working[0]) & (r < working[1])]
        copies = []
        for k in range(-COPIES, COPIES + 1):
            a = k * pitch
            c, s = np.cos(a), np.sin(a)
            copies.append(np.column_stack([pts[:, 0] * c + pts[:, 1] * s, -pts[:, 0] * s + pts[:, 1] * c]))
        p = np.vstack(copies)
        theta = np.arctan2(p[:, 0], p[:, 1])
        order = np.argsort(theta, kind="stable")
        self.p, self.theta, self.r = p[order], theta[order], np.hypot(*p[order].T)
        # unbalanced and uncompacted: the same nearest points, queried 1.66x faster
        # (the default sweep's 37,829 queries: 30.5 against 50.6 ms, the fastest of 12
        # interleaved runs; a query on every core gains 1.13x more and was left out,
        # the studies already run one design per core)
        self.tree = cKDTree(self.p, balanced_tree=False, compact_nodes=False)
        #: how far :meth:`nearest`'s distance can exceed the polyline's, at most: half the
        #: longest segment (the nearest point lies on a segment one of whose ends is
        #: within half its length of it, and that end is at least as far as the nearest
        #: vertex, whose two segments are measured)
        self.excess = 0.5 * float(np.hypot(*np.diff(self.p, axis=0).T).max())

    def nearest(self, q):
        """(signed distance, nearest point of the polyline) of points q (n, 2): the
        distance positive in the tooth space, to the nearer of the two segments at the
        nearest vertex."""
        _, j = self.tree.query(q)
        best = np.full(len(q), np.inf)
        foot = np.zeros_like(q, dtype=float)
        last = len(self.p) - 1
        for a, b in ((j - 1, j), (j, j + 1)):
            a, b = np.clip(a, 0, last), np.clip(b, 0, last)
            pa, ab = self.p[a], self.p[b] - self.p[a]
            den = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
            u = np.clip(np.einsum("ij,ij->i", q - pa, ab) / den, 0.0, 1.0)
            at = pa + u[:, None] * ab
            d = np.hypot(*(q - at).T)
            closer = d < best
            best[closer], foot[closer] = d[closer], at[closer]
        graph = getattr(self, "full", self)  # the sign from the whole tooth space
        inside = np.hypot(q[:, 0], q[:, 1]) < np.interp(np.arctan2(q[:, 0], q[:, 1]), graph.theta, graph.r)
        return np.where(inside, best, -best), foot

    def signed(self, q):
        """Signed distance of points q (n, 2): positive in the tooth space."""
        return self.nearest(q)[0]


#: the working part of a flexspline flank: from this share of the tooth height above
#: the root circle up to this share below the tip (root land and tip land left out)
WORKING = (0.1, 0.02)


def pairs(design, phi, mask):
    """Tooth pairs (both waves) for the sampled angles ``phi`` (uniform over the half
    turn) where ``mask`` holds: 2 Z_F x their share of the turn."""
    return 2 * design.z_flex * float(np.count_nonzero(mask)) * (phi[1] - phi[0]) / (2 * np.pi)


def flanks(outline, r_m, also=None):
    """(left, right) index arrays of the working flanks of an outline (left to right):
    split at its tip (the vertex farthest from the flexspline centre), each without the
    root and tip lands (WORKING), but with the vertices ``also`` (bool mask: the
    corners, whose contact is edge contact) wherever they lie above the root land."""
    r = np.hypot(outline[:, 0], outline[:, 1] + r_m)
    tip = int(np.argmax(r))
    h = r.max() - r.min()
    work = (r >= r.min() + WORKING[0] * h) & (r <= r.max() - WORKING[1] * h)
    if also is not None:
        work |= also & (r >= r.min() + WORKING[0] * h)
    idx = np.arange(len(outline))
    return idx[work & (idx <= tip)], idx[work & (idx >= tip)]


def placed(points, wg, phi):
    """Points (n, 2) of the tooth frame at each wave-generator angle phi (p,): (p n, 2)
    and the shape (p, n)."""
    pose = wg.pose(np.atleast_1d(phi))
    c, s = np.cos(pose.psi)[:, None], np.sin(pose.psi)[:, None]
    x = points[None, :, 0] * c + points[None, :, 1] * s + (pose.rho * np.sin(pose.gamma))[:, None]
    y = -points[None, :, 0] * s + points[None, :, 1] * c + (pose.rho * np.cos(pose.gamma))[:, None]
    return np.column_stack([x.ravel(), y.ravel()]), x.shape


def smallest(curves, points, wg, phi, where=False):
    """The smallest signed distance of the placed points at each phi (p,); with
    ``where``, also the polar angle of the point that has it and its index."""
    q, shape = placed(points, wg, phi)
    c = curves.signed(q).reshape(shape)
    if not where:
        return c.min(axis=1)
    k = np.argmin(c, axis=1)
    at = q.reshape(shape + (2,))[np.arange(shape[0]), k]
    return c.min(axis=1), np.arctan2(at[:, 0], at[:, 1]), k


def sweep(design, outline, curves, steps=None, refine=True, corners=None):
    """The :class:`Sweep` of ``outline`` (tooth frame of ``design``) against ``curves``
    (working Curves: the clearance against all the curves, the contact of the tooth's
    working flanks against the working flanks); ``refine`` False: the smallest
    clearance of the samples only; ``corners``: outline vertices to count wherever
    they are (see :func:`flanks`)."""
    wg = wave_generator(design)
    phi = np.linspace(-np.pi / 2, np.pi / 2, steps or design.steps)
    step = phi[1] - phi[0]
    q, shape = placed(outline, wg, phi)
    q = q.reshape(shape + (2,))  # (p, n, 2): every vertex at every sample
    speed = speed_bound(q, step)  # mm/rad: no vertex moves faster
    slack = SLACK * design.module + curves.full.excess
    found = []
    for side in flanks(outline, design.r_m, corners):
        if len(side):
            # every vertex at every sample: against the working flanks alone the signed
            # distance jumps (its sign is the whole profile's), so no bound prunes it
            c = curves.signed(q[:, side].reshape(-1, 2)).reshape(len(phi), len(side))
            k = np.argmin(c, axis=1)
            found.append((c[np.arange(len(phi)), k], side[k]))
        else:
            found.append((np.full(len(phi), np.inf), np.zeros(len(phi), dtype=int)))
    (left, left_vertex), (right, right_vertex) = found
    full = curves.full  # the clearance against all the curves, tip arcs included
    both, _, bound = sampled(full, q, slack)
    worst, at = float(both.min()), float(phi[int(np.argmin(both))])
    if refine:
        centre = np.argsort(both)[:REFINED]
        keep = candidates(bound, centre, speed * step / 2 + slack)
        value, where = _refined(full, outline[keep], wg, phi[centre], step, speed, slack)
        if value < worst:
            worst, at = value, where
    theta = float(smallest(full, outline, wg, at, where=True)[1][0])
    found_pairs, ranges = {}, {}
    for name, c in (("left", left), ("right", right)):
        touch = c - design.backlash <= design.fit_tol
        found_pairs[name] = pairs(design, phi, touch)
        ranges[name] = ([float(np.degrees(phi[touch].min())), float(np.degrees(phi[touch].max()))]
                        if touch.any() else [None, None])
    return Sweep(phi, left, right, worst, at, theta, found_pairs, ranges, left_vertex, right_vertex)


def given_minimum(design, simple, given, curves, slack):
    """(smallest clearance (mm), at phi (rad)) of the outline ``given`` against all the
    curves, where ``simple`` is a simplification of it within slack / 2 mm: every
    point of ``given`` lies within slack / 2 of ``simple``, so its clearance at any phi
    is at least that of ``simple`` less slack / 2; ``given`` is therefore swept
    exactly only at the sampled angles where ``simple`` comes within slack of its own
    smallest clearance, and refined over continuous phi around the best of them."""
    wg = wave_generator(design)
    full = getattr(curves, "full", curves)
    phi = np.linspace(-np.pi / 2, np.pi / 2, design.steps)
    rough = smallest(full, simple, wg, phi)
    near = phi[rough <= rough.min() + slack]
    exact = smallest(full, given, wg, near)
    k = int(np.argmin(exact))
    value, where = _refined(full, given, wg, near[k:k + 1], phi[1] - phi[0])
    return (value, where) if value < exact[k] else (float(exact[k]), float(near[k]))


#: the vertices' speed bound is this many times the fastest chord between two samples
SPEED_SAFETY = 2.0
#: slack of the pruning bound, in modules: the polyline distance's sign is taken from
#: the polar graph through the same points, which departs from its segments by less
#: than their sagitta (1e-6 m; twice that here)
SLACK = 2e-6


def speed_bound(q, step):
    """An upper bound (mm/rad) of how fast any vertex moves with phi: SPEED_SAFETY x
    the longest chord |q_v(phi_i+1) - q_v(phi_i)| / step of the placed vertices
    q (p, n, 2). The path of a vertex over one step (1 deg by default) is smooth (its
    speed changes by a few per cent), so the chord's speed is within a few per cent of
    its largest speed there; the factor 2 covers that many times over."""
    chord = np.hypot(*np.moveaxis(np.diff(q, axis=0), -1, 0))
    return SPEED_SAFETY * float(chord.max()) / step


#: every this many samples, all the vertices are measured (see :func:`sampled`)
COARSE = 4


def sampled(curves, q, slack, every=COARSE):
    """(smallest signed distance (p,), the vertex that has it (p,), bounds (p, n)) of
    the vertices q (p, n, 2) placed at the samples, against ``curves``.

    Exact at every sample, without measuring every vertex there: all the vertices are
    measured at every ``every``-th sample (and the last). The signed distance is
    1-Lipschitz in the point, so at a sample i between two such samples j0 < i < j1

        c_v(i) >= max(c_v(j0) - |q_v(i) - q_v(j0)|, c_v(j1) - |q_v(i) - q_v(j1)|) - slack

    (``slack``, mm: how far the measured distance may depart from 1-Lipschitz, the
    sweep's Curves.excess plus the sign's tolerance SLACK), and c(i) is at most the
    measured c of the vertices smallest at j0 and j1. Only the vertices whose bound
    does not exceed that are measured at i; the others cannot be the smallest.
    ``bounds`` holds c_v(i) where measured and the lower bound elsewhere. On the
    default's sweep 36 % of the 181 x 209 vertex samples are measured."""
    p, n, _ = q.shape
    rows = np.unique(np.r_[np.arange(0, p, every), p - 1])
    c = np.full((p, n), np.nan)
    c[rows] = curves.signed(q[rows].reshape(-1, 2)).reshape(len(rows), n)
    i = np.arange(p)
    after = np.searchsorted(rows, i)
    j1, j0 = rows[after], rows[np.maximum(after - 1, 0)]
    between = ~np.isin(i, rows)
    lower = np.maximum(c[j0] - np.hypot(*np.moveaxis(q - q[j0], -1, 0)),
                       c[j1] - np.hypot(*np.moveaxis(q - q[j1], -1, 0))) - slack
    lower[rows] = c[rows]
    fine = i[between]
    if len(fine):
        # the vertices smallest at either neighbouring full sample, measured: a bound above
        first = np.stack([np.argmin(c[j0[fine]], axis=1), np.argmin(c[j1[fine]], axis=1)], axis=1)
        rr = np.repeat(fine, 2)
        c[rr, first.ravel()] = curves.signed(q[rr, first.ravel()])
        above = np.nanmin(c[fine], axis=1)
        need = (lower[fine] <= above[:, None]) & np.isnan(c[fine])
        ri, vi = np.nonzero(need)
        if len(ri):
            c[fine[ri], vi] = curves.signed(q[fine[ri], vi])
    measured = ~np.isnan(c)
    value = np.where(measured, c, np.inf)
    k = np.argmin(value, axis=1)
    return value[i, k], k, np.where(measured, c, lower)


def candidates(each, centre, reach):
    """Boolean mask (n,) of the vertices that can hold the smallest clearance within one
    step either side of the samples ``centre`` (indices into ``each`` (p, n), the
    signed distance of every vertex at every sample). The signed distance is
    1-Lipschitz in the point and a vertex moves by at most ``reach`` (mm) from
    either end of a half step, so over [phi_i-1, phi_i+1]

        c_v(phi) >= min(c_v(phi_i-1), c_v(phi_i), c_v(phi_i+1)) - reach;

    a vertex whose bound exceeds the sampled smallest clearance at phi_i (which the
    bracket contains) is never the smallest there, and leaving it out of the
    refinement changes none of its values."""
    p = len(each)
    keep = np.zeros(each.shape[1], dtype=bool)
    for i in np.atleast_1d(centre):
        near = each[max(i - 1, 0):min(i + 2, p)].min(axis=0)
        keep |= near - reach <= each[i].min()
    return keep


def _refined(curves, outline, wg, phi, step, speed=None, slack=0.0):
    """(smallest clearance, at phi) of the outline over continuous phi within one
    sampling step either side of any of ``phi`` (p,): each bracket scanned at SCAN + 1
    angles (one call for all), then a golden section of REFINE_ITERATIONS steps (to
    1e-7 rad) between the scan's neighbours of its best, as :func:`.envelope.scan_max`
    does for the largest of minus the clearance. The scan is needed: the clearance is
    the smallest over the outline's vertices, a sawtooth in phi whose narrow dips a
    golden section alone walks past (5e-5 m missed on m 0.05, Z_R - Z_F = 4, omega*
    1.568, found by the property test's brute force).

    ``speed`` (mm/rad, :func:`speed_bound`) and ``slack`` (mm): the golden section
    searches within h of a scan's best (h the scan's spacing), where no vertex's
    clearance is below its smallest at the three scanned angles by more than
    speed h / 2 + slack; it is run only on the brackets, and with only the vertices,
    whose bound is not above the scan's best: the result is that of every bracket
    with every vertex."""
    phi = np.asarray(phi, dtype=float)
    lo, hi = np.maximum(phi - step, -np.pi / 2), np.minimum(phi + step, np.pi / 2)
    x = lo[None, :] + (hi - lo)[None, :] * np.linspace(0.0, 1.0, SCAN + 1)[:, None]  # (SCAN + 1, b)
    q, shape = placed(outline, wg, x.ravel())
    c = curves.signed(q).reshape(x.shape + (len(outline),))  # (SCAN + 1, b, n)
    m = c.min(axis=2)
    j = np.argmin(m, axis=0)
    cols = np.arange(len(phi))
    best = m[j, cols]
    k = int(np.argmin(best))
    value, where = float(best[k]), float(x[j[k], k])
    if speed is None:
        live, keep = cols, np.ones(len(outline), dtype=bool)
    else:
        reach = speed * (hi - lo) / SCAN / 2 + slack
        live = cols[best - reach <= value]
        keep = np.zeros(len(outline), dtype=bool)
        for b in live:
            near = c[max(j[b] - 1, 0):j[b] + 2, b].min(axis=0)
            keep |= near - reach[b] <= best[b]
    a, z = x[np.maximum(j[live] - 1, 0), live], x[np.minimum(j[live] + 1, SCAN), live]
    g, xg = golden_max(lambda f: -smallest(curves, outline[keep], wg, f), a, z, REFINE_ITERATIONS)
    i = int(np.argmax(g))
    if -g[i] < value:
        value, where = float(-g[i]), float(xg[i])
    return value, where
