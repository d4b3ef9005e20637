"""The family of tooth positions and the exact outer boundary of the region it sweeps.

The circular-spline tooth space is the outer boundary of the region swept by the
flexspline tooth while the wave-generator angle phi runs continuously over
[-90, 90] deg. The polar extraction finds, for each polar angle theta of a uniform
grid over one circular-spline pitch [-pi/Z_R, pi/Z_R], the largest radius at which
the ray (sin theta, cos theta) meets the outline at any phi. Two stages:

1. **Sampled family** (:func:`polar_hits`): every segment of every sampled position
   is intersected exactly with the rays it spans, r = (A x d) / (u x d), d = B - A
   (not only the vertices); copies turned by +-2 pi / Z_R stand for the
   neighbouring tooth spaces. Each ray keeps its largest hit per position and the
   segment that made it.
2. **Continuous phi** (:func:`refine`): between two samples a tooth *corner* moves
   along its own trochoid-like path and the sampled maximum misses it to first
   order in the step (1.7 µm at 361 positions for a sharp 20 deg tooth on the
   default gear). Every sampled local maximum that could hold the ray's true
   maximum is refined over [phi_k-2, phi_k+2]: SCAN + 1 uniform samples, then a
   golden-section search around the best of them (r(phi) on a ray is not unimodal:
   every outline vertex crossing the ray makes its own narrow peak, up to the
   outline's chord error high, and a peak can lie past a neighbouring sample), on the exact ray intersection with the segments that formed them
   (and their neighbours), so each ray's radius is the maximum over continuous phi to about
   1e-9 m, whatever the tooth's corners.

Stabbing (stage 1): every segment covers the rays between its end angles; the
pairs are expanded with numpy and the largest hit per (position, ray) is kept.
Within one position a run of segments that is monotone in theta meets each ray at
most once, so each run is written without conflicts and runs are merged by a
maximum. This vectorised form is about 20 000 times faster than the plain loop
(measured in benchmarks/bench_engine.py), which is why it is written by hand.

The classic Cartesian extraction of the envelope-simulation method (largest Y_G along vertical lines X_G = const) is
kept as an option for comparison; it intersects the segments exactly too.
"""
from collections import namedtuple

import numpy as np

from .errors import DesignError

Boundary = namedtuple("Boundary", "theta r position phi")
"""theta (n,) rays; r (n,) boundary radius (maximum over continuous phi); position (n,)
index of the nearest sampled forming position; phi (n,) the forming wave-generator
angle (rad)."""


def _runs(ka, kb):
    """Index of the monotone run of each segment along each position (p, s)."""
    sign = np.sign(kb - ka)
    sign[sign == 0] = 1
    change = np.zeros_like(sign, dtype=int)
    change[:, 1:] = sign[:, 1:] != sign[:, :-1]
    return np.cumsum(change, axis=1)


def stab(ka, kb, grid, hits, hit, runs, keep=None, who=None, tag=0, spans=None):
    """Raise ``hits`` (p, n) in place to the largest hit per position and grid line.

    ka, kb (p, s): the keys of each segment's ends; ``grid`` (n,): the sorted keys of
    the grid lines; ``hit(flat_segment_index, grid_index) -> value``; ``runs`` (p, s): the monotone
    run of each segment (:func:`_runs`); ``keep`` (p, s) optionally drops segments
    known to lie below the boundary. ``who`` (p, n), when given, receives
    ``tag + segment index`` of the segment that made each kept hit. ``spans``, when
    given, is (i0, i1) (p * s,): the grid lines each segment covers,
    :func:`grid_index` of its smaller and larger key, when the caller has them already.
    """
    p, n = hits.shape
    s = ka.shape[1]
    if spans is None:
        spans = _spans(grid, ka, kb)
    i0, i1 = spans
    live = i1 > i0
    if keep is not None:
        live &= keep.ravel()
    idx = np.flatnonzero(live)
    if not len(idx):
        return
    count = i1[idx] - i0[idx]
    seg = np.repeat(idx, count)
    start = np.cumsum(count) - count
    line = np.arange(len(seg)) - np.repeat(start - i0[idx], count)
    value = hit(seg, line)
    flat = (seg // s) * n + line
    out = hits.reshape(-1)
    owner = who.reshape(-1) if who is not None else None
    layer = runs.ravel()[seg]
    for run in range(int(layer.max()) + 1):
        sel = np.flatnonzero(layer == run)
        f, v = flat[sel], value[sel]
        better = v > out[f]
        out[f[better]] = v[better]
        if owner is not None:
            owner[f[better]] = tag + seg[sel][better] % s


def _spans(grid, ka, kb):
    """(i0, i1) (p * s,): the first grid line at or above each segment's smaller key and
    at or above its larger one (:func:`grid_index`): the segment covers lines i0 .. i1 - 1."""
    return grid_index(grid, np.minimum(ka, kb).ravel()), grid_index(grid, np.maximum(ka, kb).ravel())


def grid_index(grid, keys):
    """Index of the first grid line >= each key (np.searchsorted), by arithmetic on a
    uniform grid: measured 8x faster on the envelope's 2049 rays."""
    n = len(grid)
    if n > 2:
        step = (grid[-1] - grid[0]) / (n - 1)
        if abs(grid[1] - grid[0] - step) < 1e-9 * step and abs(grid[n // 2] - grid[0] - (n // 2) * step) \
                < 1e-9 * step:
            return np.clip(np.ceil((keys - grid[0]) / step - 1e-9).astype(np.int64), 0, n)
    return np.searchsorted(grid, keys)


def _min_table(values):
    """The sparse table of ``values`` (n,) for :func:`_range_min`: row k holds the
    minimum of values[j : j + 2**k] at column j (+inf past the end)."""
    n = len(values)
    rows = [np.asarray(values, dtype=float)]
    width = 1
    while 2 * width <= n:
        prev = rows[-1]
        rows.append(np.concatenate([np.minimum(prev[:n - width], prev[width:n]), np.full(width, np.inf)]))
        width *= 2
    return np.vstack(rows)


def _range_min(table, i0, i1):
    """min(values[i0:i1]) for arrays of ranges, from the sparse table of the values
    (:func:`_min_table`); +inf for empty ranges."""
    length = np.maximum(i1 - i0, 1)
    level = np.frexp(length)[1] - 1  # floor(log2(length)), exact for integers
    start = np.minimum(i0, table.shape[1] - 1)
    out = np.minimum(table[level, start], table[level, np.maximum(i1 - (1 << level), 0)])
    out[i1 <= i0] = np.inf
    return out


#: the copies of the family: this tooth space and its two neighbours
COPIES = (-1, 0, 1)


def polar_hits(X, Y, rays, period, floor=None, slack=0.0, with_segments=False):
    """Largest radius per position along the sorted polar angles ``rays`` (n,).

    X, Y (p, v): the family. ``period`` = 2 pi / Z_R; copies turned by +-period
    are included. ``floor`` (n,), a known lower bound of the boundary, lets
    segments whose farther end lies more than ``slack`` below it on all their rays
    be skipped (a segment lies inside the circle through its farther end).
    Returns hits (p, n), and with ``with_segments`` also who (p, n): the segment
    that made each hit, coded (copy + 1) * s + segment (-1 where no hit).
    """
    theta = np.arctan2(X, Y)
    radius = np.hypot(X, Y)
    s = X.shape[1] - 1
    r_seg = np.maximum(radius[:, :-1], radius[:, 1:])
    dx, dy = (X[:, 1:] - X[:, :-1]).ravel(), (Y[:, 1:] - Y[:, :-1]).ravel()
    cross = (X[:, :-1].ravel() * dy - Y[:, :-1].ravel() * dx)
    n = len(rays)
    runs = _runs(theta[:, :-1], theta[:, 1:])
    hits = np.full((X.shape[0], n), -np.inf)
    who = np.full((X.shape[0], n), -1, dtype=np.int64) if with_segments else None
    if floor is not None:
        table = _min_table(floor)
        reach = (r_seg >= np.min(floor) - slack).ravel()
    for j in COPIES:
        shift = j * period
        ka, kb = theta[:, :-1] + shift, theta[:, 1:] + shift
        if np.max(np.maximum(ka, kb)) < rays[0] or np.min(np.minimum(ka, kb)) > rays[-1]:
            continue
        keep = None
        if floor is None:
            spans = _spans(rays, ka, kb)
        else:
            # only segments reaching the lowest floor can reach their rays' floor: the
            # others get empty spans, and the rest the floor over their own rays
            near = np.flatnonzero(reach)
            i0, i1 = np.zeros(reach.size, dtype=np.int64), np.zeros(reach.size, dtype=np.int64)
            i0[near], i1[near] = _spans(rays, ka.ravel()[near], kb.ravel()[near])
            spans = (i0, i1)
            keep = np.zeros(reach.size, dtype=bool)
            keep[near] = r_seg.ravel()[near] >= _range_min(table, i0[near], i1[near]) - slack
        ux, uy = np.sin(rays - shift), np.cos(rays - shift)

        def hit(seg, line, ux=ux, uy=uy):
            return cross[seg] / (ux[line] * dy[seg] - uy[line] * dx[seg])

        stab(ka, kb, rays, hits, hit, runs, keep, who, (j + 1) * s, spans)
    return (hits, who) if with_segments else hits


def cartesian_hits(X, Y, x0, step, n, period):
    """Largest Y per position along vertical lines x0 + i step (the classic extraction)."""
    hits = np.full((X.shape[0], n), -np.inf)
    grid = x0 + step * np.arange(n)
    for j in COPIES:
        c, s = np.cos(j * period), np.sin(j * period)
        Xr, Yr = X * c + Y * s, -X * s + Y * c
        ax, ay = Xr[:, :-1].ravel(), Yr[:, :-1].ravel()
        slope = ((Yr[:, 1:] - Yr[:, :-1]) / (Xr[:, 1:] - Xr[:, :-1])).ravel()

        def hit(seg, line, ax=ax, ay=ay, slope=slope):
            return ay[seg] + (x0 + step * line - ax[seg]) * slope[seg]

        with np.errstate(divide="ignore", invalid="ignore"):
            stab(Xr[:, :-1], Xr[:, 1:], grid, hits, hit, _runs(Xr[:, :-1], Xr[:, 1:]))
    return hits


class RayWindows:
    """Rays that each meet a window of outline segments, evaluated at any pose.

    outline (v, 2); theta (c,) the rays; lo, hi (c,) each ray's window, segments lo ..
    hi (at least one); shift (c,) the copy's turn (rad). The windows are laid end to
    end in one flat array (ragged, no padding), so that one call evaluates every ray
    at once. The ray is taken into the tooth frame, x = R(psi)^T (X - o), so that the
    segments' own data are computed once: with origin O' = -R^T o and direction
    u' = R^T u, r = ((A - O') x d) / (u' x d) and the crossing lies on the segment
    when t = ((A - O') x u') / (u' x d) is in [0, 1].
    """

    def __init__(self, outline, theta, lo, hi, shift):
        width = hi - lo + 1
        self.start = np.cumsum(width) - width  # each ray's first element
        self.owner = np.repeat(np.arange(len(lo)), width)
        segment = np.arange(int(width.sum())) - np.repeat(self.start - lo, width)
        a, b = outline[segment], outline[segment + 1]
        self.ax, self.ay = a[:, 0], a[:, 1]
        self.dx, self.dy = b[:, 0] - self.ax, b[:, 1] - self.ay
        self.axd = self.ax * self.dy - self.ay * self.dx
        ang = theta - shift
        self.ux, self.uy = np.sin(ang), np.cos(ang)

    def __call__(self, pose):
        """Largest radius of each ray at its poses: pose arrays (..., c), the result
        (..., c); -inf where the ray misses its window. Worked through in blocks of
        poses of about BLOCK elements, in place: measured 3x faster than whole-array
        temporaries on the default design's refinement (21,807 elements x 25 poses)."""
        c, s = np.cos(pose.psi), np.sin(pose.psi)
        ox, oy = pose.rho * np.sin(pose.gamma), pose.rho * np.cos(pose.gamma)
        shape = np.shape(c)
        rows = int(np.prod(shape[:-1], dtype=int))
        # per ray and pose: O' (px, py) and u' (vx, vy)
        PX, PY = (-(ox * c - oy * s)).reshape(rows, -1), (-(ox * s + oy * c)).reshape(rows, -1)
        VX, VY = (self.ux * c - self.uy * s).reshape(rows, -1), (self.ux * s + self.uy * c).reshape(rows, -1)
        out = np.empty((rows, len(self.start)))
        own, dx, dy = self.owner, self.dx, self.dy
        step = max(1, BLOCK // len(own))
        with np.errstate(divide="ignore", invalid="ignore"):
            for r0 in range(0, rows, step):
                rs = slice(r0, r0 + step)
                px, py, vx, vy = PX[rs][:, own], PY[rs][:, own], VX[rs][:, own], VY[rs][:, own]
                den = vx * dy  # u' x d
                tmp = vy * dx
                den -= tmp
                r = px * dy  # r = (A x d - O' x d) / den
                np.multiply(py, dx, out=tmp)
                r -= tmp
                np.subtract(self.axd, r, out=r)
                r /= den
                t = np.subtract(self.ax, px, out=px)  # t = ((A - O') x u') / den
                t *= vy
                np.subtract(self.ay, py, out=py)
                py *= vx
                t -= py
                t /= den
                ok = t >= 0
                ok &= t <= 1
                ok &= r > 0
                np.logical_not(ok, out=ok)
                r[ok] = -np.inf
                out[rs] = np.maximum.reduceat(r, self.start, axis=-1)
        return out.reshape(shape[:-1] + (len(self.start),))


#: elements (rays' window segments x poses) per block of :meth:`RayWindows.__call__`
BLOCK = 32768


#: golden-section iterations: the bracket of two steps shrinks by 0.618^16 = 4.5e-4
#: (1.6e-5 rad at 181 steps); a tooth corner's maximum is then found to 7e-6 m
#: (measured against 40 iterations), a smooth one to 1e-9 m
GOLDEN_ITERATIONS = 16
#: half-width of the segment window about the segments that formed a ray's maximum
WINDOW_MARGIN = 2
#: widest window (segments) searched for one candidate
WINDOW_MAX = 48


def _candidates(hits, best, skip=0.0):
    """(k, i): the sampled local maxima in phi of each ray i (best: each ray's largest
    sample) that may hold its true
    maximum. A concave maximum between the neighbours of sample k lies below
    hits[k] + rise, rise = max(hits[k] - hits[k-1], hits[k] - hits[k+1]) over the
    neighbours that hit the ray; a sample is kept when that bound reaches the ray's
    best sample, and when its rise exceeds ``skip`` (else the sample is within
    ``skip`` of the maximum already). A lone hit (no neighbour) is always kept."""
    p, n = hits.shape
    pad = np.full((1, n), -np.inf)
    ext = np.vstack([pad, hits, pad])
    local = (hits >= ext[:-2]) & (hits >= ext[2:]) & (hits > -np.inf)
    k, i = np.nonzero(local)  # few: sparse from here on
    h, up, down = hits[k, i], ext[k, i], ext[k + 2, i]
    rise = np.maximum(np.where(up > -np.inf, h - up, -np.inf), np.where(down > -np.inf, h - down, -np.inf))
    rise[rise == -np.inf] = np.inf
    keep = (h + rise >= best[i]) & (rise > skip)
    return k[keep], i[keep]


def golden_max(value, a, b, iterations=GOLDEN_ITERATIONS):
    """Largest value of ``value(x)`` (vectorised) on each bracket [a, b] by golden
    section; returns (f, x). Unimodal brackets give the maximum; kinks are fine."""
    g = (np.sqrt(5.0) - 1) / 2
    x1, x2 = b - g * (b - a), a + g * (b - a)
    f1, f2 = value(x1), value(x2)
    for _ in range(iterations):
        left = f1 >= f2  # the maximum lies in [a, x2], else in [x1, b]
        a, b = np.where(left, a, x1), np.where(left, x2, b)
        keep_x, keep_f = np.where(left, x1, x2), np.where(left, f1, f2)
        new_x = np.where(left, b - g * (b - a), a + g * (b - a))
        new_f = value(new_x)
        x1, f1 = np.where(left, new_x, keep_x), np.where(left, new_f, keep_f)
        x2, f2 = np.where(left, keep_x, new_x), np.where(left, keep_f, new_f)
    first = f1 >= f2
    return np.where(first, f1, f2), np.where(first, x1, x2)


#: uniform samples of a refinement bracket before the golden section: 24 over four
#: steps, a sixth of a step apart
SCAN = 24


def scan_max(value, a, b, scan=SCAN, iterations=GOLDEN_ITERATIONS, whole=False):
    """Largest value of ``value(x)`` on each bracket [a, b]: ``scan`` + 1 uniform
    samples, then :func:`golden_max` over the samples either side of the best.
    ``whole``: ``value`` takes all the samples (scan + 1, c) in one call."""
    t = np.linspace(0.0, 1.0, scan + 1)
    x = a[None, :] + (b - a)[None, :] * t[:, None]
    f = value(x) if whole else np.array([value(row) for row in x])
    j = np.argmax(f, axis=0)
    cols = np.arange(len(a))
    lo, hi = x[np.maximum(j - 1, 0), cols], x[np.minimum(j + 1, scan), cols]
    g, xg = golden_max(value, lo, hi, iterations)
    take = g >= f[j, cols]
    return np.where(take, g, f[j, cols]), np.where(take, xg, x[j, cols])


def refine(outline, table, phi, hits, who, theta, period, skip=0.0):
    """Each ray's maximum over continuous phi (see the module docstring, stage 2).

    ``table`` gives poses at any phi (:class:`~.kinematics.TabulatedPose`);
    ``hits``, ``who`` from :func:`polar_hits` with segments; maxima whose samples
    bound them within ``skip`` (mm) are not refined. Returns (r, phi_form).
    """
    p, n = hits.shape
    s = len(outline) - 1
    best_k = np.argmax(hits, axis=0)
    r_out, phi_out = hits[best_k, np.arange(n)], phi[best_k]
    k, i = _candidates(hits, r_out, skip)
    if not len(k):
        return r_out, phi_out
    code = who[k, i]
    copy, seg = code // s, code % s
    # the window: the segments that formed the maximum at k-2 .. k+2 (same copy)
    lo, hi = seg.copy(), seg.copy()
    for dk in (-2, -1, 1, 2):
        other = who[np.clip(k + dk, 0, p - 1), i]
        same = (other >= 0) & (other // s == copy)
        lo = np.where(same, np.minimum(lo, other % s), lo)
        hi = np.where(same, np.maximum(hi, other % s), hi)
    lo = np.maximum(lo - WINDOW_MARGIN, 0)
    hi = np.minimum(hi + WINDOW_MARGIN, s - 1)
    wide = hi - lo + 1 > WINDOW_MAX
    lo = np.where(wide, np.clip(seg - WINDOW_MAX // 2, 0, max(s - WINDOW_MAX, 0)), lo)
    hi = np.where(wide, np.minimum(lo + WINDOW_MAX - 1, s - 1), hi)
    found = hits[k, i].copy()
    at = phi[k].copy()
    windows = RayWindows(outline, theta[i], lo, hi, (copy - 1) * period)
    # two steps either side of the sampled maximum, scanned, then the best scan
    # bracket by golden section: r(phi) on a ray is not unimodal (each outline vertex
    # crossing the ray makes its own narrow peak)
    f, x = scan_max(lambda q: windows(table.pose(q)), phi[np.clip(k - 2, 0, p - 1)], phi[np.clip(k + 2, 0, p - 1)],
                    whole=True)
    better = f > found
    found[better], at[better] = f[better], x[better]
    # the largest candidate of each ray, where it beats the best sample
    order = np.lexsort((found, i))
    top = order[np.flatnonzero(np.diff(np.append(i[order], n)) != 0)]
    up = found[top] > r_out[i[top]]
    r_out[i[top][up]], phi_out[i[top][up]] = found[top][up], at[top][up]
    return r_out, phi_out


#: every how many positions the first, bounding pass of the polar extraction takes
COARSE = 16


def envelope_at(rays, X, Y, period, outline=None, table=None, phi=None, floor=None, skip=0.0):
    """The outer boundary on the sorted polar angles ``rays``: (r, phi_form).

    With ``outline``, ``table`` (poses at any phi) and the sampled ``phi`` each
    radius is the maximum over continuous phi (:func:`refine`); without them, over
    the sampled positions. ``floor``, a lower bound per ray, speeds it up; without
    one, a first pass over every COARSE-th position makes it.
    """
    if floor is None:
        floor = polar_hits(X[::COARSE], Y[::COARSE], rays, period).max(axis=0)
    exact = outline is not None
    finite = np.isfinite(floor)
    # segments a little below the floor may still rise to it between two samples
    slack = SLACK * float(np.max(floor[finite])) * period if exact and finite.any() else 0.0
    out = polar_hits(X, Y, rays, period, floor, slack=slack, with_segments=exact)
    hits, who = out if exact else (out, None)
    position = np.argmax(hits, axis=0)
    r = hits[position, np.arange(len(rays))]
    if not np.all(np.isfinite(r)):
        raise DesignError("tooth", "the swept outline does not cover the whole circular-spline pitch: "
                          "the tooth outline is too narrow or lies far from the neutral layer")
    if not exact:
        return r, (phi[position] if phi is not None else position)
    return refine(outline, table, phi, hits, who, rays, period, skip)


#: slack of the floor test, as a fraction of one pitch's arc length (about 0.06 m):
#: far more than a segment moves radially between two sampled positions
SLACK = 0.02


def polar_boundary(X, Y, period, n, outline=None, table=None, phi=None, skip=0.0):
    """Outer boundary over one pitch [-period/2, period/2] sampled at n rays
    (see :func:`envelope_at`)."""
    theta = -period / 2 + period * np.arange(n) / (n - 1)
    r, phi_form = envelope_at(theta, X, Y, period, outline, table, phi, skip=skip)
    if phi is None:
        return Boundary(theta, r, phi_form, None)
    position = np.clip(np.searchsorted(phi, phi_form), 0, len(phi) - 1)
    return Boundary(theta, r, position, phi_form)


#: a chord of the polar boundary longer than STEEP times the arc between its rays
#: (the boundary within 14 deg of radial) is split by a new ray, at most STEEP_LEVELS times
STEEP = 4.0
STEEP_LEVELS = 10


def densify_steep(boundary, X, Y, period, outline, table, phi, skip=0.0, scale=1.0, above=-np.inf,
                  budget=None):
    """The boundary with rays added where it is nearly radial.

    Rays at equal polar angles resolve a steep stretch of the boundary (a tooth corner
    moving almost radially near the major axis) in few, long chords; the fit and the
    check between them would see a chord, not the boundary. Such chords are halved by
    a ray (its exact maximum over continuous phi) until each is at most STEEP times
    its arc, or STEEP_LEVELS halvings. Only chords reaching above ``above`` (mm: where
    the tooth space follows the envelope) are split, and at most ``budget`` rays are
    added (default: half the rays). ``scale`` (the module, mm) sets the floor margin.
    """
    theta, r, ph = boundary.theta, boundary.r, boundary.phi
    base = (theta[-1] - theta[0]) / (len(theta) - 1)
    budget = len(theta) // 2 if budget is None else budget
    for _ in range(STEEP_LEVELS):
        x, y = r * np.sin(theta), r * np.cos(theta)
        chord = np.hypot(np.diff(x), np.diff(y))
        arc = 0.5 * (r[:-1] + r[1:]) * np.diff(theta)
        steep = np.flatnonzero((chord > STEEP * arc) & (np.diff(theta) > base / 2 ** STEEP_LEVELS)
                               & (np.maximum(r[:-1], r[1:]) > above))
        if not steep.size or steep.size > budget:
            break
        budget -= steep.size
        mid = 0.5 * (theta[steep] + theta[steep + 1])
        floor = np.minimum(r[steep], r[steep + 1]) - 0.05 * scale
        r_new, ph_new = envelope_at(mid, X, Y, period, outline, table, phi, floor=floor, skip=skip)
        order = np.argsort(np.concatenate([theta, mid]), kind="stable")
        theta = np.concatenate([theta, mid])[order]
        r = np.concatenate([r, r_new])[order]
        ph = np.concatenate([ph, ph_new])[order]
    position = np.clip(np.searchsorted(phi, ph), 0, len(phi) - 1)
    return Boundary(theta, r, position, ph)


def cartesian_boundary(X, Y, period, n, half_width):
    """The classic boundary: largest Y_G per X_G over [-half_width, half_width]."""
    x0, step = -half_width, 2 * half_width / (n - 1)
    hits = cartesian_hits(X, Y, x0, step, n, period)
    position = np.argmax(hits, axis=0)
    y = hits[position, np.arange(n)]
    return x0 + step * np.arange(n), y, position
