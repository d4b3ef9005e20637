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
The flank figures' distance to the working flanks alone takes its sign from the
whole profile and jumps where a vertex crosses a tip land, so it is not Lipschitz;
its size is bounded by two distances that are (:meth:`Curves.measure`), and its sign
costs no query (:meth:`Curves.inside`): :func:`flank_sampled` prunes with those. Both
measure every vertex at every 16th sample, then bound every 4th from those and the
rest from all of them (:func:`levels`).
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
        # the segments of the polyline padded with its end points once more: segment j
        # runs from vertex j - 1 to vertex j, zero-long at either end
        pad = np.vstack([self.p[:1], self.p, self.p[-1:]])
        self._a, self._ab = pad[:-1], np.diff(pad, axis=0)
        self._den = np.maximum(np.einsum("ij,ij->i", self._ab, self._ab), 1e-300)
        tangent = self._ab[1:] + self._ab[:-1]  # from each vertex's neighbour before to the one after
        self._tangent = tangent / np.hypot(*tangent.T)[:, None]
        seg = np.hypot(*np.diff(self.p, axis=0).T)
        self.excess = 0.5 * float(seg.max())
        # the working polyline's segments longer than the whole profile's longest are
        # the gaps across a tip or root land between two working flanks: the lower
        # bound of :meth:`measure` takes its distance to them exactly, and to the rest
        # within half the longest of them
        long = seg > 2 * self.full.excess if working is not None else np.zeros(len(seg), dtype=bool)
        self.short_excess = 0.5 * float(seg[~long].max()) if (~long).any() else 0.0
        self.long_a, self.long_b = self.p[:-1][long], self.p[1:][long]

    def nearest(self, q):
        """(signed distance, nearest point of the polyline) of points q (n, 2): the
        distance positive in the tooth space, to the nearer of the two segments at the
        nearest vertex."""
        return self._nearest(q)[:2]

    def measure(self, q):
        """(signed distance c, lower, upper) of points q (n, 2): c as :meth:`signed`,
        and bounds of the distance that are exactly 1-Lipschitz in the point,

            lower <= D(q) <= |c| <= upper,

        D the distance to the polyline with all its segments, upper the distance to
        the nearest vertex (one of the measured segments' ends), lower the smaller of
        upper - short_excess (the nearest point on a segment no longer than
        2 short_excess is within short_excess of one of its ends, which is no nearer
        than the nearest vertex) and the exact distance to the long segments."""
        c, _, upper = self._nearest(q)
        lower = upper - self.short_excess
        if len(self.long_a):
            ab = self.long_b - self.long_a  # (s, 2)
            rel = q[:, None, :] - self.long_a[None]  # (n, s, 2)
            u = np.clip(np.einsum("nsk,sk->ns", rel, ab) / np.einsum("sk,sk->s", ab, ab), 0.0, 1.0)
            gap = np.hypot(*np.moveaxis(rel - u[..., None] * ab[None], -1, 0)).min(axis=1)
            lower = np.minimum(lower, gap)
        return c, lower, upper

    def _nearest(self, q, where=False):
        dv, j = self.tree.query(q)
        best = np.full(len(q), np.inf)
        foot = np.zeros_like(q, dtype=float)
        seg, par = np.zeros(len(q), dtype=int), np.zeros(len(q))
        for s in (j, j + 1):  # the segments (j - 1, j) and (j, j + 1), of the padded polyline
            pa, ab, den = self._a[s], self._ab[s], self._den[s]
            u = np.minimum(np.maximum(np.einsum("ij,ij->i", q - pa, ab) / den, 0.0), 1.0)
            at = pa + u[:, None] * ab
            d = np.hypot(*(q - at).T)
            closer = d < best
            best[closer], foot[closer] = d[closer], at[closer]
            seg[closer], par[closer] = s[closer], u[closer]
        inside = self.inside(q)
        out = np.where(inside, best, -best), foot, dv
        return out + (seg, par) if where else out

    def normal(self, q):
        """(signed distance, nearest point, normal) of points q (n, 2): the unit normal
        of the curves at the nearest point, into the circular spline (the curves run
        clockwise with its material on their left), turning continuously along them:
        the vertices' tangents (the chord of their two neighbours) interpolated along
        each segment. A segment's own normal would turn in steps of the angle between
        two segments (4e-3 rad at a curvature of 10 / mm and the default sampling)."""
        c, foot, _, s, u = self._nearest(q, where=True)
        last = len(self.p) - 1
        a, b = np.clip(s - 1, 0, last), np.clip(s, 0, last)  # the padded segment's two vertices
        t = (1 - u)[:, None] * self._tangent[a] + u[:, None] * self._tangent[b]
        t /= np.hypot(*t.T)[:, None]
        return c, foot, np.column_stack([-t[:, 1], t[:, 0]])

    def inside(self, q):
        """Whether each point q (n, 2) lies in the tooth space (nearer the axis than the
        whole profile's polar graph at its polar angle): the sign of :meth:`signed`,
        without a nearest-point query."""
        graph = getattr(self, "full", self)
        return np.hypot(q[:, 0], q[:, 1]) < np.interp(np.arctan2(q[:, 0], q[:, 1]), graph.theta, graph.r)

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
    full = curves.full  # the clearance against all the curves, tip arcs included
    both, _, bound = sampled(full, q, slack)
    found = []
    for side in flanks(outline, design.r_m, corners):
        if len(side):
            inside = curves.inside(q[:, side].reshape(-1, 2)).reshape(len(phi), len(side))
            c, k = flank_sampled(curves, q[:, side], inside, SLACK * design.module)
            found.append((c, side[k]))
        else:
            found.append((np.full(len(phi), np.inf), np.zeros(len(phi), dtype=int)))
    (left, left_vertex), (right, right_vertex) = found
    worst, at = float(both.min()), float(phi[int(np.argmin(both))])
    if refine:
        centre = np.argsort(both)[:REFINED]
        keep = candidates(bound, centre, speed * step / 2 + slack)
        value, where = _refined(full, outline, wg, phi[centre], step, speed, slack, keep)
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


#: the samples at which every vertex is measured (every COARSE[0]-th), then the finer
#: levels of samples each bounded from the levels before it (see :func:`sampled`)
COARSE = (16, 4)


def levels(p, every=COARSE):
    """Rows of p samples by level: (rows, below, above) for each level, coarsest first:
    level 0 every every[0]-th sample and the last (below, above None), each finer
    level the samples at multiples of its spacing (then of 1) not in a level before,
    with the nearest earlier-level samples either side of each."""
    every = (every,) if np.isscalar(every) else tuple(every)
    known = np.unique(np.r_[np.arange(0, p, every[0]), p - 1])
    out = [(known, None, None)]
    for e in every[1:] + (1,):
        rows = np.setdiff1d(np.arange(0, p, e), known)
        if len(rows):
            after = np.searchsorted(known, rows)
            out.append((rows, known[after - 1], known[after]))
            known = np.union1d(known, rows)
    return out


def _moved(q, rows, other):
    """|q_v(rows) - q_v(other)| (r, n)."""
    return np.hypot(*np.moveaxis(q[rows] - q[other], -1, 0))


def _finish(c):
    value = np.where(np.isnan(c), np.inf, c)
    k = np.argmin(value, axis=1)
    return value[np.arange(len(c)), k], k


def _fine(c, rows, below, above, bound, measure, q):
    """Measure at ``rows`` the vertices smallest at the rows ``below`` and ``above``
    (their measured c there is exact: the smallest), then the vertices whose lower
    ``bound`` (r, n) does not exceed the smallest so found. ``measure(points)``
    returns (c, ...); returns the (row, vertex) pairs measured and the rest of what
    ``measure`` gave for them, in that order."""
    first = np.stack([np.argmin(np.where(np.isnan(c[below]), np.inf, c[below]), axis=1),
                      np.argmin(np.where(np.isnan(c[above]), np.inf, c[above]), axis=1)], axis=1)
    rr, vv = np.repeat(rows, 2), first.ravel()
    got = measure(q[rr, vv])
    c[rr, vv] = got[0]
    least = np.nanmin(c[rows], axis=1)
    ri, vi = np.nonzero((bound <= least[:, None]) & np.isnan(c[rows]))
    if len(ri):
        more = measure(q[rows[ri], vi])
        c[rows[ri], vi] = more[0]
        got = tuple(np.r_[a, b] for a, b in zip(got, more))
    return np.r_[rr, rows[ri]], np.r_[vv, vi], got[1:]


def sampled(curves, q, slack, every=COARSE):
    """(smallest signed distance (p,), the vertex that has it (p,), bounds (p, n)) of
    the vertices q (p, n, 2) placed at the samples, against ``curves``.

    Exact at every sample, without measuring every vertex there: all the vertices are
    measured at every ``every[0]``-th sample (and the last); each finer level of
    :func:`levels` is bounded from the samples j0 < i < j1 of the levels before it.
    The signed distance is 1-Lipschitz in the point, so

        c_v(i) >= max(B_v(j0) - |q_v(i) - q_v(j0)|, B_v(j1) - |q_v(i) - q_v(j1)|) - slack

    where B_v(j) is c_v(j) where measured and its own lower bound elsewhere
    (``slack``, mm: how far the measured distance may depart from 1-Lipschitz, the
    sweep's Curves.excess plus the sign's tolerance SLACK), and c(i) is at most the
    measured c of the vertices smallest at j0 and j1. Only the vertices whose bound
    does not exceed that are measured at i; the others cannot be the smallest.
    ``bounds`` holds c_v(i) where measured and the lower bound elsewhere."""
    p, n, _ = q.shape
    c = np.full((p, n), np.nan)
    bound = np.full((p, n), np.nan)
    for rows, below, above in levels(p, every):
        if below is None:
            c[rows] = curves.signed(q[rows].reshape(-1, 2)).reshape(len(rows), n)
            bound[rows] = c[rows]
            continue
        lower = np.maximum(bound[below] - _moved(q, rows, below), bound[above] - _moved(q, rows, above)) - slack
        _fine(c, rows, below, above, lower, lambda pts: (curves.signed(pts),), q)
        bound[rows] = np.where(np.isnan(c[rows]), lower, c[rows])
    value, k = _finish(c)
    return value, k, bound


def flank_sampled(curves, q, inside, slack, every=COARSE, bounds=False):
    """(smallest signed distance (p,), the vertex that has it (p,)) of the vertices
    q (p, n, 2) placed at the samples, against the working ``curves``; ``inside``
    (p, n) where the vertex lies in the tooth space (:meth:`Curves.inside`, or where
    the whole profile's clearance is known to be positive): its distance to the
    working flanks counts positive there.

    Exact at every sample, as :func:`sampled`, though this distance is not Lipschitz:
    its sign is the whole profile's, and it jumps where a vertex crosses a tip land.
    Its size is bounded by distances that are (:meth:`Curves.measure`: lower <= |c|
    <= upper, both exactly 1-Lipschitz), carried from level to level as L_v, U_v
    (measured, or bounded from the levels before); between the samples j0 < i < j1

        c_v(i) >= max_j L_v(j) - |q_v(i) - q_v(j)|        where inside (c = +|c|),
        c_v(i) >= -min_j (U_v(j) + |q_v(i) - q_v(j)|)     elsewhere,

    less ``slack`` (mm, for rounding); the vertices whose bound exceeds the measured c
    of those smallest at j0 or j1 are not measured. With ``bounds``, also (p, n) the
    measured c where measured and that lower bound elsewhere."""
    p, n, _ = q.shape
    c = np.full((p, n), np.nan)
    low, up, floor = np.full((p, n), np.nan), np.full((p, n), np.nan), np.full((p, n), np.nan)
    steps = levels(p, every)
    for depth, (rows, below, above) in enumerate(steps):
        if below is None:
            value, lower, upper = (a.reshape(len(rows), n) for a in curves.measure(q[rows].reshape(-1, 2)))
            c[rows], low[rows], up[rows] = value, lower, upper
            floor[rows] = value
            continue
        m0, m1 = _moved(q, rows, below), _moved(q, rows, above)
        lower = np.maximum(low[below] - m0, low[above] - m1)
        upper = np.minimum(up[below] + m0, up[above] + m1)
        bound = np.where(inside[rows], lower, -upper) - slack
        last = depth == len(steps) - 1  # no level after it needs the measured ones' own bounds
        measure = (lambda pts: (curves.signed(pts),)) if last else curves.measure
        ri, vi, got = _fine(c, rows, below, above, bound, measure, q)
        low[rows], up[rows] = lower, upper
        floor[rows] = np.where(np.isnan(c[rows]), bound, c[rows])
        if not last:
            exact_low, exact_up = got
            low[ri, vi], up[ri, vi] = np.maximum(low[ri, vi], exact_low), np.minimum(up[ri, vi], exact_up)
    return _finish(c) + ((floor,) if bounds else ())


def candidates(each, centre, reach):
    """Boolean masks (b, n), one per sample of ``centre`` (indices into ``each`` (p, n),
    the signed distance of every vertex at every sample, or a lower bound of it), of
    the vertices that can hold the smallest clearance within one step either side of
    that sample. The signed distance is 1-Lipschitz in the point and a vertex moves by
    at most ``reach`` (mm) from either end of a half step, so over [phi_i-1, phi_i+1]

        c_v(phi) >= min(c_v(phi_i-1), c_v(phi_i), c_v(phi_i+1)) - reach;

    a vertex whose bound exceeds the sampled smallest clearance at phi_i (which the
    bracket contains) is never the smallest there, and leaving it out of that
    bracket's refinement changes none of its values."""
    p = len(each)
    centre = np.atleast_1d(centre)
    keep = np.zeros((len(centre), each.shape[1]), dtype=bool)
    for b, i in enumerate(centre):
        near = each[max(i - 1, 0):min(i + 2, p)].min(axis=0)
        keep[b] = near - reach <= each[i].min()
    return keep


def place_each(points, pose):
    """Tooth-frame points (m, 2), each at its own pose (arrays (m,)), placed as
    :func:`placed` places them."""
    c, s = np.cos(pose.psi), np.sin(pose.psi)
    return np.column_stack([points[:, 0] * c + points[:, 1] * s + pose.rho * np.sin(pose.gamma),
                            -points[:, 0] * s + points[:, 1] * c + pose.rho * np.cos(pose.gamma)])


def _smallest_each(curves, outline, sets, wg, phi):
    """The smallest signed distance of the vertices ``sets[b]`` (index arrays) of the
    outline placed at phi[b], for each b: one pose call and one query for all."""
    pose = wg.pose(np.atleast_1d(phi))
    count = [len(v) for v in sets]
    each = type(pose)(*[np.repeat(np.asarray(f), count) for f in pose])
    pts = place_each(outline[np.concatenate(sets)], each)
    return np.minimum.reduceat(curves.signed(pts), np.r_[0, np.cumsum(count)[:-1]])


def _refined(curves, outline, wg, phi, step, speed=None, slack=0.0, keep=None):
    """(smallest clearance, at phi) of the outline over continuous phi within one
    sampling step either side of any of ``phi`` (b,): each bracket scanned at SCAN + 1
    angles (one call for all), then a golden section of REFINE_ITERATIONS steps (to
    1e-7 rad) between the scan's neighbours of its best, as :func:`.envelope.scan_max`
    does for the largest of minus the clearance. The scan is needed: the clearance is
    the smallest over the outline's vertices, a sawtooth in phi whose narrow dips a
    golden section alone walks past (5e-5 m missed on m 0.05, Z_R - Z_F = 4, omega*
    1.568, found by the property test's brute force).

    ``keep`` (b, n): the vertices each bracket scans (:func:`candidates`; all of them
    by default). ``speed`` (mm/rad, :func:`speed_bound`) and ``slack`` (mm): the golden
    section searches within h of a scan's best (h the scan's spacing), where no
    vertex's clearance is below its smallest at the three scanned angles by more than
    speed h / 2 + slack; it is run only on the brackets, and with only the vertices,
    whose bound is not above the scan's best: the result is that of every bracket
    with every vertex."""
    phi = np.asarray(phi, dtype=float)
    keep = np.ones((len(phi), len(outline)), dtype=bool) if keep is None else keep
    lo, hi = np.maximum(phi - step, -np.pi / 2), np.minimum(phi + step, np.pi / 2)
    x = lo[None, :] + (hi - lo)[None, :] * np.linspace(0.0, 1.0, SCAN + 1)[:, None]  # (SCAN + 1, b)
    # each bracket's own vertices at its own angles, measured in one call; the
    # vertices a bracket leaves out count as +inf there
    cols = np.arange(len(phi))
    blocks = [placed(outline[keep[b]], wg, x[:, b])[0] for b in cols]
    values = np.split(curves.signed(np.vstack(blocks)), np.cumsum([len(k) for k in blocks])[:-1])
    c = np.full(x.shape + (len(outline),), np.inf)  # (SCAN + 1, b, n)
    for b in cols:
        c[:, b, keep[b]] = values[b].reshape(SCAN + 1, -1)
    m = c.min(axis=2)
    j = np.argmin(m, axis=0)
    best = m[j, cols]
    k = int(np.argmin(best))
    value, where = float(best[k]), float(x[j[k], k])
    if speed is None:
        live, sets = cols, [np.flatnonzero(keep[b]) for b in cols]
    else:
        reach = speed * (hi - lo) / SCAN / 2 + slack
        live = cols[best - reach <= value]
        sets = [np.flatnonzero(c[max(j[b] - 1, 0):j[b] + 2, b].min(axis=0) - reach[b] <= best[b]) for b in live]
    a, z = x[np.maximum(j[live] - 1, 0), live], x[np.minimum(j[live] + 1, SCAN), live]
    g, xg = golden_max(lambda f: -_smallest_each(curves, outline, sets, wg, f), a, z, REFINE_ITERATIONS)
    i = int(np.argmax(g))
    if -g[i] < value:
        value, where = float(-g[i]), float(xg[i])
    return value, where
