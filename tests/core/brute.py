"""An independent brute force of the swept boundary, for the tests.

Nothing of the engine's envelope code is used: the tooth is placed with the wave
generator's exact pose (no table) at a uniform grid of thousands of wave-generator
angles, every placed segment is intersected exactly with every ray that its angular span
covers, and the largest radius is kept. A uniform grid can only miss the
boundary between its angles, so the brute force is a *lower bound* of the exact
boundary (to within its step, about 1e-4 m for a sharp corner at 40 001 angles):
the engine may lie above it by that much, never below it. (Only the ray-segment pairs
that cannot meet are left out: those outside the segment's angular span.)
"""
import numpy as np

from freecad_harmonic.core.kinematics import wave_generator


def tooth_in_cs_frame(outline, wg, phi):
    """X, Y (p, v) of the outline at wave-generator angles phi (exact pose)."""
    pose = wg.pose(np.asarray(phi, float))
    c, s = np.cos(pose.psi)[:, None], np.sin(pose.psi)[:, None]
    x, y = outline[None, :, 0], outline[None, :, 1]
    return (x * c + y * s + (pose.rho * np.sin(pose.gamma))[:, None],
            -x * s + y * c + (pose.rho * np.cos(pose.gamma))[:, None])


def envelope(outline, wg, rays, period, n_phi, budget=4e6):
    """Largest radius on each ray over n_phi uniform angles in [-90, 90] deg and the
    three copies (this tooth space and its neighbours).

    Every placed segment a -> b is intersected with every ray its angular span covers
    (the polar angles atan2(x, y) of its ends, clockwise from +Y like the rays; a ray
    outside that span cannot meet a segment that stays clear of the axis): there the ray
    u = (sin t, cos t) meets it at r = (a x d) / (u x d), d = b - a, the same formula as
    intersecting every ray with every segment, only without the pairs that miss."""
    rays = np.asarray(rays, float)
    order = np.argsort(rays, kind="stable")
    sorted_rays = rays[order]
    phi_all = np.linspace(-np.pi / 2, np.pi / 2, n_phi)
    best = np.full(len(rays), -np.inf)
    chunk = max(1, int(budget // (4 * len(outline))))
    for start in range(0, n_phi, chunk):
        X, Y = tooth_in_cs_frame(outline, wg, phi_all[start:start + chunk])
        assert np.all(Y > 0), "the brute force takes teeth above the axis (polar angles within 90 deg of +Y)"
        ax, ay, bx, by = X[:, :-1].ravel(), Y[:, :-1].ravel(), X[:, 1:].ravel(), Y[:, 1:].ravel()
        dx, dy = bx - ax, by - ay
        cross = ax * dy - ay * dx
        ta, tb = np.arctan2(ax, ay), np.arctan2(bx, by)
        low, high = np.minimum(ta, tb), np.maximum(ta, tb)
        for copy in (-1, 0, 1):
            ang = sorted_rays - copy * period  # still ascending
            i0 = np.searchsorted(ang, low, "left")
            count = np.searchsorted(ang, high, "right") - i0
            hit = np.flatnonzero(count > 0)
            ends = np.cumsum(count[hit])
            first = 0
            while first < len(hit):  # blocks of about ``budget`` pairs
                last = max(first + 1, int(np.searchsorted(ends, ends[first] + budget, "right")))
                block = hit[first:last]
                n = count[block]
                seg = np.repeat(block, n)  # each (segment, ray) pair the span covers
                ray = i0[seg] + np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n)
                ux, uy = np.sin(ang[ray]), np.cos(ang[ray])
                den = ux * dy[seg] - uy * dx[seg]
                with np.errstate(divide="ignore", invalid="ignore"):
                    r = cross[seg] / den
                ok = (den != 0) & (r > 0)
                np.maximum.at(best, order[ray[ok]], r[ok])
                first = last
    return best


def angles_for(outline):
    """Enough angles for the brute force: sharp polygons (few vertices) need many,
    finely sampled smooth outlines converge to second order with fewer."""
    return 40001 if len(outline) < 60 else 2001


def profile_radius(result, rays):
    """Radius of the engine's written profile (profile.csv) on each ray."""
    prof = result.profile
    return np.interp(rays, np.arctan2(prof[:, 0], prof[:, 1]), np.hypot(*prof.T))


def check_rays(result, count=96, seed=0):
    """Rays over the flanks (where the clearance is small), the profile's junctions
    and the engine's own worst ray, in polar order."""
    sp = result.space
    rng = np.random.default_rng(seed)
    lo, hi = sp.flank_range
    rays = [rng.uniform(lo, hi, count), rng.uniform(-result.design.pitch_angle / 2,
                                                    result.design.pitch_angle / 2, count // 4)]
    from freecad_harmonic.core.profile import junctions
    rays.append(junctions(result.pieces))
    rays.append([result.figures["min_clearance_theta_deg"] * np.pi / 180])
    period = result.design.pitch_angle
    out = np.clip(np.concatenate(rays), -period / 2, period / 2)
    return np.sort(out)


def penetration(result, count=96, seed=0):
    """Largest radial penetration (mm) of the brute-force boundary into profile.csv
    (a lower bound of the true penetration: positive means interference)."""
    d = result.design
    rays = check_rays(result, count, seed)
    env = envelope(result.outline, wave_generator(d), rays, d.pitch_angle, angles_for(result.outline))
    return float(np.max(env - profile_radius(result, rays)))


def envelope_error(result, count=64, seed=1):
    """(lowest, highest) of engine envelope minus brute force on a sample of the
    engine's rays (mm)."""
    d = result.design
    rng = np.random.default_rng(seed)
    idx = np.sort(rng.choice(len(result.boundary.theta), count, replace=False))
    env = envelope(result.outline, wave_generator(d), result.boundary.theta[idx], d.pitch_angle,
                   angles_for(result.outline))
    diff = result.boundary.r[idx] - env
    return float(diff.min()), float(diff.max())


def achieved(result, count=48, seed=2):
    """Largest |engine radius - radius the tooth really reaches on that ray at the
    engine's forming angle| (mm): the engine's boundary is reached by a real position."""
    d = result.design
    rng = np.random.default_rng(seed)
    idx = np.sort(rng.choice(len(result.boundary.theta), count, replace=False))
    wg = wave_generator(d)
    worst = 0.0
    for i in idx:
        r = envelope_at_angle(result.outline, wg, result.boundary.theta[i], result.boundary.phi[i],
                              d.pitch_angle)
        worst = max(worst, abs(r - result.boundary.r[i]))
    return worst


def envelope_at_angle(outline, wg, ray, phi, period):
    """Largest radius on one ray of the tooth at one wave-generator angle (exact pose)."""
    X, Y = tooth_in_cs_frame(outline, wg, [phi])
    a = np.column_stack([X[0, :-1], Y[0, :-1]])
    d = np.column_stack([X[0, 1:], Y[0, 1:]]) - a
    best = -np.inf
    for copy in (-1, 0, 1):
        u = np.array([np.sin(ray - copy * period), np.cos(ray - copy * period)])
        den = u[0] * d[:, 1] - u[1] * d[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            r = (a[:, 0] * d[:, 1] - a[:, 1] * d[:, 0]) / den
            t = (a[:, 0] * u[1] - a[:, 1] * u[0]) / den
        ok = (den != 0) & (t >= 0) & (t <= 1) & (r > 0)
        if ok.any():
            best = max(best, float(r[ok].max()))
    return best


# ---- outlines users draw ---------------------------------------------------------
def trapezoid(m, z, e=0.0, left=20.0, right=20.0, addendum=1.0, dedendum=1.25, land=0.95):
    """A straight-sided tooth with sharp corners (tooth frame, mm): flanks inclined by
    ``left`` / ``right`` deg to the tooth axis, half a tooth thickness pi m / 4 on the
    pitch line (height e above the neutral layer), root lands reaching ``land`` of the
    half pitch."""
    r_f = m * z / 2
    top, root = e + addendum * m, e - dedendum * m
    tl, tr = np.tan(np.radians(left)), np.tan(np.radians(right))
    w = land * (np.pi * m / 2) * (r_f - e - dedendum * m) / r_f
    return [[-w, root], [-np.pi * m / 4 - dedendum * m * tl, root], [-np.pi * m / 4 + addendum * m * tl, top],
            [np.pi * m / 4 - addendum * m * tr, top], [np.pi * m / 4 + dedendum * m * tr, root], [w, root]]


def _turned(points, angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.column_stack([points[:, 0] * c + points[:, 1] * s, -points[:, 0] * s + points[:, 1] * c])


def band_penetration(result, omega, n_phi=2881):
    """The deepest a vertex of the tooth at ``omega`` comes into the circular spline as
    built (mm, 0: none), by brute force: the tooth placed at n_phi uniform angles (the
    exact pose), each vertex beyond the final profile (a polar graph r(theta) over five
    pitches) measured to its nearest segment. Its depth is at most its radial gap g, so
    only segments within the polar angle asin(g / r) of it can hold its nearest point,
    and vertices are taken deepest gap first until g falls below the depth found. A grid
    only samples the angles, so this is a lower bound of the depth over continuous phi."""
    d = result.design
    chain = np.vstack([_turned(result.profile, k * d.pitch_angle) for k in range(-2, 3)])
    theta = np.arctan2(chain[:, 0], chain[:, 1])
    order = np.argsort(theta)
    chain, theta = chain[order], theta[order]
    x, y = tooth_in_cs_frame(np.asarray(result.outline), wave_generator(d.replace(omega_star=omega)),
                             np.linspace(-np.pi / 2, np.pi / 2, n_phi))
    pts = np.column_stack([x.ravel(), y.ravel()])
    th, r = np.arctan2(pts[:, 0], pts[:, 1]), np.hypot(pts[:, 0], pts[:, 1])
    gap = r - np.interp(th, theta, np.hypot(*chain.T))
    into = np.flatnonzero((np.abs(th) < 1.5 * d.pitch_angle) & (gap > 0))
    best = 0.0
    for k in into[np.argsort(-gap[into])]:
        if gap[k] <= best:
            break
        span = np.arcsin(min(gap[k] / r[k], 1.0)) * (1 + 1e-9)
        lo = max(int(np.searchsorted(theta, th[k] - span)) - 1, 0)
        hi = min(int(np.searchsorted(theta, th[k] + span)) + 1, len(chain) - 1)
        a, ab = chain[lo:hi], chain[lo + 1:hi + 1] - chain[lo:hi]
        length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)  # a copy's last point is the next one's first
        u = np.clip(np.einsum("ij,ij->i", pts[k] - a, ab) / length2, 0, 1)
        best = max(best, float(np.hypot(*(pts[k] - a - u[:, None] * ab).T).min()))
    return best
