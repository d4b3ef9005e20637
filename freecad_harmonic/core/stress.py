"""Flexspline stress: the settings of the FEM analysis, thin-ring theory to check it,
and the figures read from its nodal stresses (numpy only; the FEM model itself is
built and solved in :mod:`freecad_harmonic.cad.fem`).

Frames and signs: angles theta clockwise from the major axis (+Y), as everywhere in
the engine; the wave generator's major axis is at theta = 0 in the analysis.

Load. The wave generator prescribes the radial displacement of the bore,
    u_r(theta) = w(theta) - mean(w),  w(theta) = rho(theta) - r_m             (mm)
with rho the neutral curve's radius of the material point at undeformed angle theta
(:mod:`.kinematics`; w = w0 cos 2 theta for the cosine model); the tangential and
axial displacements are free (inextensional bending chooses them). The mean is taken
off because the analysis is linear (see :func:`bore_displacement`).

Thin-ring theory (linear, Timoshenko's curved bar). The neutral curve's change of
curvature is
    d_kappa(theta) = -(w + w'') / r_m^2                                        (1/mm)
(w'' = d^2 w / d theta^2), and the bending stress at distance y outside the neutral
layer is sigma = E y d_kappa: at the surfaces of a wall of thickness t
    sigma_beam = E t / 2 * d_kappa                                             (MPa)
(w = w0 cos 2 theta: 3 E t w0 / (2 r_m^2) at the major axis). A ring whose face
width is large against sqrt(r_m t) bends as a cylindrical shell: the axial strain is
held, sigma_z = nu sigma, and sigma_shell = sigma_beam / (1 - nu^2) in the middle of
the face width; the free end faces stay at sigma_beam. The von Mises stress is within
2.5 % of sigma_beam in both states (nu = 0.3: sqrt(1 - nu + nu^2) / (1 - nu^2) = 0.977).

Fatigue. Every point of the flexspline passes the major and the minor axis twice per
revolution of the wave generator; with the hoop stresses sigma_major and sigma_minor
there, the stress amplitude and mean are
    sigma_a = |sigma_major - sigma_minor| / 2,  sigma_m = (sigma_major + sigma_minor) / 2,
and the safety factor is Goodman's
    n = 1 / (sigma_a / sigma_f + max(sigma_m, 0) / sigma_u)
with sigma_f the fatigue limit in fully reversed bending and sigma_u the ultimate
tensile strength (a compressive mean is not credited).
"""
from dataclasses import dataclass, field, fields, make_dataclass

import numpy as np

from .errors import DesignError
from . import coning
from .kinematics import wave_generator
from .material import PARAMS  # the stress settings table: one source of the keys and defaults
PARAM = {p.key: p for p in PARAMS}

#: element sizes per mesh, in multiples of m and of the wall thickness t (the smaller
#: wins); the element layers over a ring's half face width, half of them (rounded
#: down) over its first ``split`` share from the middle plane and the rest over the
#: share up to the free end, where the stresses change along the width; a coned tooth
#: ring's ``coned`` layers over its whole face width, half up to its middle. The
#: default's 4 layers split at 0.8 (two of 2 mm, two of 0.5 mm at the free end on the
#: default ring) are within 4.1 % of 12 layers on every stress figure, as 6 layers split
#: at 0.6 were within 4.6 %, in half the time (docs/BENCHMARKS.md, session 24)
MESHES = {
    "default": dict(per_module=0.5, per_wall=0.25, layers=4, split=0.8, coned=12),
    "coarse": dict(per_module=1.0, per_wall=0.5, layers=3, split=0.6, coned=6),
}


_Fields = make_dataclass("_StressFields", [(p.key, p.kind, field(default=p.default)) for p in PARAMS], frozen=True)


class StressSettings(_Fields):
    """The checked stress settings: one field per key of :data:`PARAMS` (core.material),
    with its default; :meth:`from_dict` checks a design file's "stress" object."""

    @property
    def holds(self):
        """"bore" or "midline": where the bore's radial displacement is prescribed."""
        if self.support != "auto":
            return self.support
        return "midline" if self.model == "plain" else "bore"

    @classmethod
    def from_dict(cls, data):
        """Checked settings from a dict (the design JSON's "stress" object)."""
        data = dict(data or {})
        unknown = set(data) - set(PARAM)
        if unknown:
            raise DesignError("stress." + sorted(unknown)[0], f"unknown key: allowed {', '.join(PARAM)}")
        values = {}
        for f in fields(cls):
            p = PARAM[f.name]
            try:
                values[f.name] = p.check(data.get(f.name, p.default))
            except DesignError as err:
                raise DesignError("stress." + p.key, str(err).split(": ", 1)[1]) from None
        if values["fatigue_limit"] > values["ultimate_strength"]:
            raise DesignError("stress.fatigue_limit", f"{values['fatigue_limit']:g} MPa: allowed at most the "
                              f"ultimate strength {values['ultimate_strength']:g} MPa")
        return cls(**values)

    def to_dict(self):
        return {f.name: getattr(self, f.name) for f in fields(self)}


def element_size(design, settings, wall):
    """In-plane element size h = min(c_m m, c_t t) (mm) of the settings' mesh."""
    spec = MESHES[settings.mesh]
    return min(spec["per_module"] * design.module, spec["per_wall"] * wall)


def radial_displacement(design, theta):
    """w(theta) = rho(theta) - r_m (mm): the wave generator's radial displacement of the
    neutral layer at undeformed angle theta (rad from the major axis); two waves, so
    theta is folded into [-pi/2, pi/2)."""
    theta = np.asarray(theta, dtype=float)
    local = (theta + np.pi / 2) % np.pi - np.pi / 2
    return wave_generator(design).neutral(local)[0] - design.r_m


def bore_displacement(design, theta, samples=4096):
    """The radial displacement the linear FEM prescribes: w(theta) minus its mean over
    the circle (mm). The neutral layer keeps its length; the exact curve's mean w is of
    second order in w0 (the ellipse: about -w0^2 / (4 r_m)) and a linear model would
    read it as a uniform stretch of the whole ring (-11 MPa at the default design)."""
    grid = np.linspace(-np.pi / 2, np.pi / 2, samples, endpoint=False)
    return radial_displacement(design, theta) - float(np.mean(radial_displacement(design, grid)))


def coned(design, settings):
    """True when the analysed tooth ring belongs to a cup or hat: its bore then follows
    the coned deformation (:func:`coning_factor`) over the whole face width."""
    return design.body_type in coning.CONED and settings.model == "toothed"


def coning_factor(design, z):
    """w(z) / w0 over the tooth ring of a cup or hat, z (mm) from its rear end (0) to
    the open end (b): omega*(zeta) / omega* with zeta = L - b + z the distance from
    the diaphragm (:mod:`.coning`: w grows linearly from the diaphragm); 1 for a ring."""
    z = np.asarray(z, dtype=float)
    if design.body_type not in coning.CONED:
        return np.ones_like(z)
    zeta = coning.body_length(design) - design.face_width + z
    return coning.omega_at(design, zeta) / design.omega_star


def curvature_change(design, theta, step=1e-3):
    """d_kappa(theta) = -(w + w'') / r_m^2 (1/mm), w'' by a central difference of
    step ``step`` rad (error ~ step^2 w'''' / 12: 1e-6 relative)."""
    theta = np.asarray(theta, dtype=float)
    w = radial_displacement(design, theta)
    w2 = (radial_displacement(design, theta + step) - 2 * w + radial_displacement(design, theta - step)) / step ** 2
    return -(w + w2) / design.r_m ** 2


def ring_theory(design, settings, wall, theta):
    """Thin-ring bending stress at the outer surface (MPa) at theta: (beam, shell) =
    (E t / 2 d_kappa, the same / (1 - nu^2)); the bore carries the opposite sign."""
    beam = settings.youngs_modulus * wall / 2 * curvature_change(design, theta)
    return beam, beam / (1 - settings.poisson_ratio ** 2)


def hoop_stress(points, tensor):
    """Hoop stress e_t . S . e_t (MPa) at points (n, 3) from stress tensors (n, 6) in
    the order xx, yy, zz, xy, yz, zx; e_t = (cos theta, -sin theta, 0) is the
    direction of rising theta (clockwise from +Y)."""
    theta = np.arctan2(points[:, 0], points[:, 1])
    c, s = np.cos(theta), -np.sin(theta)
    sxx, syy, _, sxy = tensor[:, 0], tensor[:, 1], tensor[:, 2], tensor[:, 3]
    return sxx * c * c + syy * s * s + 2 * sxy * c * s


def von_mises(tensor):
    sxx, syy, szz, sxy, syz, szx = tensor.T
    return np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2)
                   + 3 * (sxy ** 2 + syz ** 2 + szx ** 2))


def principal_max(tensor):
    sxx, syy, szz, sxy, syz, szx = tensor.T
    m = np.stack([np.stack([sxx, sxy, szx], -1), np.stack([sxy, syy, syz], -1),
                  np.stack([szx, syz, szz], -1)], -2)
    return np.linalg.eigvalsh(m)[:, -1]


def goodman(amplitude, mean, settings):
    """Goodman's fatigue safety factor n = 1 / (sigma_a / sigma_f + max(sigma_m, 0) / sigma_u)."""
    load = amplitude / settings.fatigue_limit + max(mean, 0.0) / settings.ultimate_strength
    return float("inf") if load <= 0 else 1.0 / load


@dataclass(frozen=True)
class Geometry:
    """Radii of the analysed ring (mm): bore, root circle (the lowest tooth point, or
    the outer surface of a plain ring), tooth tip; the half face width; the pitch (rad)."""
    bore: float
    root: float
    tip: float
    half_width: float
    pitch: float


def where(r, geometry, module):
    """Name of the region at radius r: "tooth root" (within 0.3 m above the root
    circle, or 0.01 m below it: the built tooth's B-spline and the short lines that
    join neighbouring teeth lie that little inside the root circle), "tooth" (higher),
    "bore" (within 0.05 t of it) or "wall"."""
    t = geometry.root - geometry.bore
    if geometry.tip > geometry.root and r >= geometry.root - 0.01 * module:
        return "tooth root" if r <= geometry.root + 0.3 * module else "tooth"
    if r <= geometry.bore + 0.05 * t:
        return "bore"
    return "outer surface" if r >= geometry.root - 0.05 * t else "wall"


def _cycle(hoop, near_major, near_minor):
    """(amplitude, mean, sigma_major, sigma_minor) of the worst pair of extremes."""
    a, b = hoop[near_major], hoop[near_minor]
    pairs = [(a.max(), b.min()), (a.min(), b.max())]
    major, minor = max(pairs, key=lambda p: abs(p[0] - p[1]))
    return abs(major - minor) / 2, (major + minor) / 2, major, minor


def summarize(design, settings, geometry, points, tensor):
    """The figures of one solved analysis from nodal stresses (MPa) at points (n, 3)
    (mm, the major axis at theta = 0, z = 0 the middle of the face width):
    the largest von Mises and principal stresses and where, the fatigue cycle of the
    tooth roots (outer surface of a plain ring) and of the bore, the safety factor,
    and thin-ring theory beside the FEM's own bending stress."""
    m = design.module
    r = np.hypot(points[:, 0], points[:, 1])
    theta = np.arctan2(points[:, 0], points[:, 1])
    vm, p1, hoop = von_mises(tensor), principal_max(tensor), hoop_stress(points, tensor)

    def spot(values):
        i = int(np.argmax(values))
        return dict(value=float(values[i]), where=where(r[i], geometry, m),
                    theta_deg=float(np.degrees(theta[i])), z=float(points[i, 2]), radius=float(r[i]))

    t = geometry.root - geometry.bore
    near = 1.01 * geometry.pitch
    major = np.abs(theta) <= near
    minor = np.abs(np.abs(theta) - np.pi / 2) <= near
    outer = r >= geometry.root - (1e-6 * m if geometry.tip > geometry.root else 0.05 * t)
    bore = r <= geometry.bore + 0.05 * t
    cycles = {}
    for name, region in (("root" if geometry.tip > geometry.root else "outer", outer), ("bore", bore)):
        if np.any(region & major) and np.any(region & minor):
            amp, mean, s_major, s_minor = _cycle(hoop, region & major, region & minor)
            cycles[name] = dict(amplitude=float(amp), mean=float(mean), major=float(s_major),
                                minor=float(s_minor), safety_factor=goodman(amp, mean, settings))
    worst = min(cycles.values(), key=lambda c: c["safety_factor"]) if cycles else None
    beam, shell = ring_theory(design, settings, t, np.array([0.0, np.pi / 2]))
    mid = np.abs(points[:, 2]) <= 1e-6 * geometry.half_width + 1e-9
    edge = np.abs(points[:, 2]) >= geometry.half_width * (1 - 1e-6)
    axis = np.abs(theta) <= 1e-6 + np.radians(1e-3)
    surf = {"outer": outer & ~(r > geometry.root + 1e-6 * m), "bore": bore & (r <= geometry.bore + 1e-6 * m)}

    def at(mask):
        return float(np.mean(hoop[mask])) if np.any(mask) else None

    ring = dict(wall=t, theory_beam=float(beam[0]), theory_shell=float(shell[0]),
                mid_outer=at(axis & mid & surf["outer"]), mid_bore=at(axis & mid & surf["bore"]),
                edge_outer=at(axis & edge & surf["outer"]), edge_bore=at(axis & edge & surf["bore"]),
                von_mises_max=float(vm.max()))
    for where_, a, b in (("mid", "mid_outer", "mid_bore"), ("edge", "edge_outer", "edge_bore")):
        # the bending part: half the difference of the two surfaces (their mean is membrane)
        ring["bending_" + where_] = (ring[a] - ring[b]) / 2 if None not in (ring[a], ring[b]) else None
    if ring["bending_edge"] is not None:
        # thin-ring theory's own state is the free end face (sigma_z = 0); a narrow ring
        # (the plain model's default) is in it across the whole width
        ring["check"] = dict(theory=ring["theory_beam"], fem=ring["bending_edge"],
                             ratio=ring["bending_edge"] / ring["theory_beam"],
                             where="free end face, major axis: (sigma_outer - sigma_bore) / 2",
                             formula="sigma = E t / 2 * d_kappa, d_kappa = -(w + w'') / r_m^2")
        ring["shell_check"] = dict(theory=ring["theory_shell"], fem=ring["bending_mid"],
                                   ratio=ring["bending_mid"] / ring["theory_shell"],
                                   where="middle of the face width, major axis",
                                   formula="sigma = E t / (2 (1 - nu^2)) * d_kappa (a wide ring)")
    return dict(von_mises=spot(vm), principal=spot(p1), cycles=cycles,
                fatigue=dict(safety_factor=worst["safety_factor"] if worst else None,
                             formula="n = 1 / (sigma_a / sigma_f + max(sigma_m, 0) / sigma_u)",
                             sigma_f=settings.fatigue_limit, sigma_u=settings.ultimate_strength),
                ring_theory=ring)
