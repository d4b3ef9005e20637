"""What a strain wave gear is rated by, from the loaded mesh of :mod:`.load`:
contact pressure, ratcheting torque, fatigue at torque and the rated torque.

Contact pressure (Hertz, line contact of two steel cylinders of length b, the face
width; Johnson, Contact Mechanics, 1985, eq. 4.45):

    p0 = sqrt(F E* kappa / (pi b)),   E* = E / (2 (1 - nu^2))                  (MPa)

kappa the relative curvature of the two flanks at the contact, from the exact
profiles (:class:`.load.Pairs`); a conformal contact (relative radius beyond
CONFORMAL m, the half-width then reaching the working depth) is taken at that radius,
so that its figure is an upper bound.

Ratcheting. The pair forces push the circular spline outward and the flexspline inward
by their radial shares; at each major axis the resultant is
W = 1/2 sum_k F_k (n_k . q_k / |q_k|) cos phi_k (both waves carry half). The circular
spline's rim gives way outward by c_r W (:func:`.rims.radial_compliance`), the wave
generator's flexible bearing inward by u_b(W) (its balls' Hertz contacts under the ring
of its outer ring and the flexspline's rim, :func:`.bearing.give`); the teeth skip when
the two reach the meshing depth h_m:

    c_r W* + u_b(W*) = h_m,   the ratcheting torque T_r: W(T_r) = W*

The balls carry the cam's preload (it bends the ring into the wave generator's shape)
before any torque, and u_b is the give beyond it. The cam's own give and the teeth's
radial give are left out (:mod:`.bearing`); rollers and discs are taken as rigid.

Fatigue at torque (closed form; the FEM of :mod:`.stress` is at zero torque). At the
tooth root, y = e - h_r outside the neutral layer, the wave generator bends the rim
by sigma_wg = E y d_kappa (:func:`.stress.curvature_change`) at the major and the minor
axis; a loaded tooth adds its root stress sigma_t = F s_F once per pass through the
mesh, F its pair force and s_F the fillet's largest principal stress per newton
(:func:`.tooth_root.root_stress`: from the tooth outline as built, the contact's height
and angle and the rim; weights fitted to the project's CalculiX tooth model). With sigma_max = sigma_wg(major) + sigma_t,
sigma_min = sigma_wg(minor): amplitude (sigma_max - sigma_min) / 2, mean (sigma_max +
sigma_min) / 2 combined by von Mises with the tube's shear tau = T / (2 pi r_m^2 t) of
a cup or hat (the rim's for a ring), and Goodman's factor n = 1 / (sigma_a / sigma_f +
sigma_m / sigma_u) (:func:`.stress.goodman`, the stress settings' material). A custom
tooth is outside the formula's fit: ``load --fem-check`` gives the fatigue limit again
with CalculiX's root stress per newton at every pair
(:meth:`Mesh.fatigue_limit` with ``per_newton``).

Rated torque: the largest torque that keeps every limit,

    ratcheting  T <= T_ratchet / SAFETY["ratcheting"]
    buckling    T <= T_cr / SAFETY["buckling"]  (cup, hat; :func:`.load.buckling_torque`)
    fatigue     n(T) >= SAFETY["fatigue"]
    contact     p0(T) <= CONTACT_LIMIT
    bearing     the balls' p0 <= bearing.STATIC_LIMIT / SAFETY["bearing"] (:func:`.bearing.pressure`)

each found by bisection of the exact load solution; the limiting one is named.
"""
import functools
import math

import numpy as np
from scipy.optimize import brentq

from . import bearing, load, rims, tooth_root
from .coning import load_sections, working_curves
from .errors import DesignError
from .stress import StressSettings, curvature_change, goodman

#: the largest relative radius of curvature a contact is given (x m, see the docstring)
CONFORMAL = 10.0
#: allowed Hertz pressure (MPa): ISO 6336-5 sigma_Hlim of a through-hardened alloy
#: steel of about 300 HB, quality MQ (1.313 HB + 373)
CONTACT_LIMIT = 767.0
#: safety factors of the rated torque's limits (design choices, stated in docs/load.md)
SAFETY = {"ratcheting": 2.0, "buckling": 2.0, "fatigue": 1.0, "bearing": 1.0}
#: the torques (N mm) of the stiffness that studies and the optimiser compare: K2 of
#: the load command's default curve (15 % and 50 % of 60 N m)
STIFFNESS_TORQUES = (9000.0, 30000.0)
#: bisection of a limit's torque: relative tolerance, and the largest torque tried (N mm)
RELATIVE = 1e-6
CEILING = 1e10


def contact_pressure(design, pairs, forces, material=load.STEEL):
    """Hertz p0 (MPa) of every pair (0 where it carries nothing)."""
    e, nu = material
    e_star = e / (2 * (1 - nu ** 2))
    kappa = np.maximum(np.nan_to_num(pairs.kappa, nan=0.0), 1.0 / (CONFORMAL * design.module))
    width = pairs.width if pairs.width is not None else design.face_width  # each pair's share of b
    return np.sqrt(np.maximum(forces, 0.0) * e_star * kappa / (np.pi * width))


def radial_load(pairs, forces):
    """W (N): the outward resultant at one major axis (module docstring)."""
    return 0.5 * float(np.sum(forces * pairs.radial * np.cos(pairs.phi)))


class Mesh:
    """The loaded mesh of one design at one wave-generator progress, for any torque:
    its pairs and compliances on both flanks, the rim's radial compliance, the meshing
    depth and the stresses of the wave generator's bending at the tooth root."""

    def __init__(self, design, outline, curves, meshing_depth, r_root, progress=0.0, settings=None,
                 outer_diameter=0.0, sections=None):
        self.design = design
        self.outline, self.sections = outline, sections
        self._root = (None, None)  # (the pairs, their root stress per newton)
        self._given_root = None  # CalculiX's root stress (take_root_stress), or the closed form
        self.settings = settings or StressSettings()
        self.material = (self.settings.youngs_modulus, self.settings.poisson_ratio)
        self._find = functools.partial(load.mesh_pairs, design, outline, curves, progress, "right", sections,
                                       self.material, outer_diameter)
        self.pairs, self.compliance = self._find(reach=load.REACH)
        self.tube = load.tube_compliance(design, self.material)
        self.depth = meshing_depth
        self.c_r = rims.radial_compliance(design, r_root, outer_diameter, self.material[0])
        self.bearing = bearing.for_design(design, self.material[0])
        self._ratcheting_load = None
        y = design.e - design.neutral.root_depth  # the tooth root outside the neutral layer
        bend = self.settings.youngs_modulus * y * curvature_change(design, np.array([0.0, np.pi / 2]))
        self.sigma_major, self.sigma_minor = float(bend[0]), float(bend[1])
        self.buckling = load.buckling_torque(design, self.material)

    def solve(self, torque):
        """(twist, forces) at torque (N mm >= 0)."""
        # twisted beyond load.REACH, every tooth is searched, from then on
        self.pairs, self.compliance, theta, forces = load.solve_reaching(
            self._find, torque, (self.pairs, self.compliance))
        return theta + torque * self.tube, forces

    def radial(self, torque):
        """W (N): the radial resultant at one major axis at ``torque`` (N mm)."""
        return radial_load(self.pairs, self.solve(torque)[1])

    def gives(self, load_n):
        """(rim, bearing): the circular spline's and the bearing's radial give (mm) under
        the radial load ``load_n`` W (N) at each major axis."""
        return self.c_r * load_n, bearing.give(self.bearing, load_n)

    def lift(self, torque):
        """The teeth's radial separation at the major axis (mm): the rim's and the
        bearing's give at ``torque`` (N mm)."""
        return sum(self.gives(self.radial(torque)))

    def ratcheting_load(self):
        """W* (N): the radial load at which the two gives reach the meshing depth
        (found once a mesh: the rating and the report both ask)."""
        if self._ratcheting_load is None:
            self._ratcheting_load = self._solve_ratcheting_load()
        return self._ratcheting_load

    def _solve_ratcheting_load(self):
        if not self.c_r < math.inf:
            return 0.0
        rigid = self.depth / self.c_r  # W* of a rigid bearing
        short = lambda w: sum(self.gives(w)) - self.depth  # noqa: E731
        if self.bearing is None or short(rigid) <= 0:
            return rigid
        return brentq(short, 0.0, rigid, xtol=1e-12 * rigid, rtol=RELATIVE / 10)

    def pressure(self, torque):
        """The largest Hertz pressure (MPa)."""
        return float(contact_pressure(self.design, self.pairs, self.solve(torque)[1], self.material).max())

    def root_stress(self, torque, per_newton=None):
        """The largest tooth-root stress of a loaded tooth (MPa); ``per_newton`` each
        pair's root stress per newton (MPa/N; default :meth:`root_per_newton`)."""
        forces = self.solve(torque)[1]
        if per_newton is None:
            per_newton = self.root_per_newton()
        return float(np.max(forces * per_newton, initial=0.0))

    def take_root_stress(self, heights, per_newton):
        """From now on, each pair's root stress per newton is ``per_newton`` (MPa/N, for
        example CalculiX's) at its contact height among ``heights`` (mm above the root;
        linear between them, the nearest beyond), not the closed form's: the fatigue
        limit is then given on any tooth."""
        self._given_root = (heights, per_newton)
        self._root = (None, None)

    def root_at(self, heights, per_newton):
        """Each pair's root stress per newton from ``per_newton`` (MPa/N) at ``heights``
        (mm above the root): linear between them at the pair's contact height, the
        nearest beyond."""
        order = np.argsort(heights)
        return np.interp(self.pairs.height, np.asarray(heights, dtype=float)[order],
                         np.asarray(per_newton, dtype=float)[order])

    def root_stress_source(self):
        """What each pair's root stress comes from, in words."""
        return "CalculiX (load --fem-check)" if self._given_root is not None else "closed form (core.tooth_root)"

    def root_per_newton(self):
        """Each pair's root stress per newton (MPa/N, :func:`.tooth_root.root_stress`
        on its own section's outline as built, or that of :meth:`take_root_stress`),
        found once for the pairs in use."""
        pairs = self.pairs
        if self._root[0] is not pairs:
            if self._given_root is not None:
                out = self.root_at(*self._given_root)
            elif pairs.section is None or not self.sections:
                out = tooth_root.root_stress(self.design, pairs.alpha, pairs.height, self.outline, pairs.width)
            else:
                out = np.empty(len(pairs.alpha))
                for i, section in enumerate(self.sections):
                    at = pairs.section == i
                    out[at] = tooth_root.root_stress(self.design, pairs.alpha[at], pairs.height[at],
                                                     section.outline, pairs.width[at])
            self._root = (pairs, out)
        return self._root[1]

    def shear(self, torque):
        """The wall's shear stress tau = T / (2 pi r_m^2 t) (MPa), t the tube wall of a
        cup or hat, the rim of a ring."""
        d = self.design
        t = d.wall if d.body_type != "ring" else d.rim
        return torque / (2 * math.pi * d.r_m ** 2 * t)

    def fatigue(self, torque, per_newton=None):
        """Goodman's factor at the tooth root under torque (module docstring);
        ``per_newton`` as in :meth:`root_stress`."""
        high = self.sigma_major + self.root_stress(torque, per_newton)
        amplitude = abs(high - self.sigma_minor) / 2
        mean = (high + self.sigma_minor) / 2
        mean = math.copysign(math.sqrt(mean ** 2 + 3 * self.shear(torque) ** 2), mean or 1.0)
        return goodman(amplitude, mean, self.settings)

    def stiffness(self, torques=None):
        """The secant torsional stiffness (N mm / rad) of the mesh between two torques
        (N mm; default STIFFNESS_TORQUES): (T2 - T1) / (twist(T2) - twist(T1))."""
        t1, t2 = torques or STIFFNESS_TORQUES
        return load.stiffness([t1, t2], [self.solve(t1)[0], self.solve(t2)[0]], t1, t2)["K2"]

    def ratcheting_torque(self, rigid_bearing=False):
        """T_r (N mm) where the rim's and the bearing's gives reach the meshing depth
        (``rigid_bearing``: the rim's alone), or None."""
        limit = self.depth / self.c_r if rigid_bearing else self.ratcheting_load()
        return _first(lambda t: self.radial(t) >= limit)

    def limits(self):
        """{limit: torque (N mm) or None}: the largest torque each limit allows."""
        ratchet = self.ratcheting_torque()
        out = {"ratcheting": ratchet / SAFETY["ratcheting"] if ratchet else None,
               "buckling": self.buckling / SAFETY["buckling"] if self.buckling else None}
        if "fatigue" not in self.unchecked():
            out["fatigue"] = self.fatigue_limit()
        if "contact" not in self.unchecked():
            out["contact"] = _first(lambda t: self.pressure(t) > CONTACT_LIMIT)
        if self.bearing is not None:
            out["bearing"] = self.bearing_torque()
        return out, ratchet

    def fatigue_limit(self, per_newton=None):
        """The torque (N mm) at which Goodman's factor falls to SAFETY["fatigue"]
        (``per_newton`` as in :meth:`root_stress`), or None."""
        return _first(lambda t: self.fatigue(t, per_newton) < SAFETY["fatigue"])

    def bearing_torque(self):
        """The largest torque (N mm) at which the bearing's balls keep their static limit
        (0 where the cam's preload alone passes it)."""
        allowed = bearing.STATIC_LIMIT / SAFETY["bearing"]
        if bearing.pressure(self.bearing, 0.0) > allowed:
            return 0.0
        hi = 1.0
        while bearing.pressure(self.bearing, hi) <= allowed:
            hi *= 4
        limit = brentq(lambda w: bearing.pressure(self.bearing, w) - allowed, hi / 4 if hi > 1 else 0.0, hi,
                       rtol=RELATIVE / 10)
        return _first(lambda t: self.radial(t) >= limit)

    def unchecked(self):
        """{limit: why}: the limits this mesh cannot vouch for. CONTACT_LIMIT is a
        steel's allowable contact pressure: with another material it is no limit. The
        root-stress formula (:mod:`.tooth_root`) is fitted on the built-in tooth forms:
        on a custom tooth (a sharp root corner's stress is CalculiX's mesh's, and the
        formula was 22 to 59 % above it on the straight and asymmetric examples) the
        fatigue limit is not the formula's to give."""
        out = {}
        if self.design.tooth["form"] == "custom" and self._given_root is None:
            out["fatigue"] = ("the root-stress formula is fitted on the built-in tooth forms, not a custom tooth: "
                              "`load --fem-check` gives the fatigue limit with CalculiX's root stress")
        if tuple(self.material) != tuple(load.STEEL):
            out["contact"] = (f"its allowable pressure ({CONTACT_LIMIT:g} MPa) is steel's, not that of E = "
                              f"{self.material[0]:g} MPa")
        return out

    def rating(self):
        """The rated torque (N mm), its limiting limit, every limit's torque and the
        ratcheting torque (N mm; None where a limit is not reached below CEILING)."""
        limits, ratchet = self.limits()
        found = {k: v for k, v in limits.items() if v is not None}
        common = {"limits": limits, "ratcheting_torque": ratchet, "unchecked": self.unchecked()}
        if not found:
            return {"rated_torque": None, "limited_by": None, **common}
        name = min(found, key=found.get)
        return {"rated_torque": found[name], "limited_by": name, **common}


def _first(broken):
    """The smallest torque (N mm) at which ``broken(T)`` holds (monotone in T), by
    bisection to RELATIVE; 0 when it holds at no torque, None below CEILING."""
    if broken(0.0):
        return 0.0
    hi = 1e3
    while not broken(hi):
        hi *= 4
        if hi > CEILING:
            return None
    lo = hi / 4 if hi > 1e3 else 0.0
    while hi - lo > RELATIVE * hi:
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if broken(mid) else (mid, hi)
    return hi


def mesh_of(result, progress=0.0, settings=None, outer_diameter=0.0):
    """The :class:`Mesh` of an engine result (pipeline.run_design)."""
    f = result.figures
    if f["meshing_depth"] <= 0:
        raise DesignError("omega_star", "the teeth do not mesh: no load can be carried")
    return Mesh(result.design, result.outline, working_curves(result), f["meshing_depth"],
                f["circular_spline_root_radius"], progress, settings, outer_diameter, load_sections(result))


def verdict(rating, required=None):
    """The Load section of the verdict: {"overall", "summary", "findings"}; with a
    ``required`` torque (N mm), "fails" when the rated torque is below it (naming the
    limit), else "good"; without one, "good" with the rated torque and its limit
    stated (a finding of kind "info")."""
    rated, limit = rating["rated_torque"], rating["limited_by"]
    findings = []
    if rated is None:
        findings.append({"figure": "rated_torque", "kind": "info",
                         "text": f"no limit is reached below {CEILING / 1e3:g} N m"})
    else:
        findings.append({"figure": "rated_torque", "kind": "info", "value_Nm": rated / 1e3, "limited_by": limit,
                         "text": f"rated torque {rated / 1e3:.4g} N m, limited by {limit}"})
    overall = "good"
    if required is not None:
        if required <= 0:
            raise DesignError("required", f"{required / 1e3:g} N m: allowed a torque > 0")
        if rated is not None and rated < required:
            overall = "fails"
            findings.append({"figure": "rated_torque", "kind": "fails", "required_Nm": required / 1e3,
                             "text": f"rated torque {rated / 1e3:.4g} N m below the required {required / 1e3:g} N m "
                                     f"({limit} limits it)"})
    summary = f"{overall}: " + "; ".join(f["text"] for f in findings)
    return {"overall": overall, "summary": summary, "findings": findings}
