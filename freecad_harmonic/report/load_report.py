"""The load analysis of one drive as a report (report.json of the ``load`` command)
and the lines that summarise it: the torque curve, K1-K3, the transmission error,
the buckling torque and the rating, all from :mod:`..core.load` and
:mod:`..core.ratings`; the command line and any other caller print what the report
holds (one source for every figure)."""
import math
from collections import namedtuple

import numpy as np

from ..core import bearing, coning, flexspline, load, ratings

ARCSEC = 180 * 3600 / math.pi

MODEL = ("pairs around the whole circumference, gaps and normals from the exact geometry; compliance of "
         "both teeth (bending, shear and compression over the outline's widths, the root's turn and slide on "
         "its rim as an elastic layer: the flexspline's rim held below, the circular spline's out to its outer "
         "diameter; weighted as fitted to the project's CalculiX tooth model) and of "
         "the line contact, the tube's torsion for a cup or hat (checked against CalculiX with "
         "--fem-check); the wave generator, its bearing and the circular spline's rim rigid in torsion: "
         "the stiffness is that of the mesh alone")
RATING_MODEL = ("ratcheting: the radial resultant of the pair forces at each major axis pushes the circular "
                "spline's rim out (an annulus in plane stress, Michell's series) and the flexspline in on the wave "
                "generator's flexible bearing (Hertz ball contacts under the ring of its outer ring and the "
                "flexspline's rim, preloaded by the cam that bends it into the wave generator's shape) until "
                "the two gives reach the meshing depth (cam rigid; rollers and discs rigid); "
                "contact: Hertz line contact from the exact flank curvatures; fatigue: Goodman at the "
                "tooth root with the wave generator's bending, the loaded tooth's root stress (its "
                "fillet's, from the outline as built: a closed form fitted to CalculiX) and the wall's "
                "shear")
BUCKLING_FORMULA = ("T_cr = 2 pi r^2 t tau_cr, tau_cr = 0.747 gamma^0.75 E / (1 - nu^2)^0.625 (t/r)^1.25 "
                    "(r/L)^0.5, gamma 0.67 (NASA SP-8007)")

LoadRun = namedtuple("LoadRun", "report curve stiffness te mesh")
"""report (the dict of report.json), curve (core.load.Load per torque), stiffness
(core.load.stiffness, N mm/rad), te ((turn, twist, torque) of the transmission error),
mesh (core.ratings.Mesh)."""


def _nm(value):
    return value / 1e3 if value is not None else None


def mesh_at(result, psi_deg, settings, outer_diameter=0.0):
    """The loaded mesh (core.ratings.Mesh) of an engine ``result`` at the wave-generator
    angle ``psi_deg``."""
    return ratings.mesh_of(result, flexspline.progress(result.design, psi_deg), settings, outer_diameter)


def build(design, result, torques, psi_deg, t1, t2, te_torque, settings, outer_diameter=0.0, required=None,
          mesh=None):
    """The :class:`LoadRun` of an engine ``result`` of ``design`` (the design asked
    for) at the wave-generator angle ``psi_deg``; torques, t1, t2, te_torque and
    required in N mm; ``mesh``: its :func:`mesh_at` when the caller has it already (the
    FEM checks', with CalculiX's root stress taken for a custom tooth)."""
    d = result.design
    curves = coning.working_curves(result)
    sections = coning.load_sections(result)
    progress = flexspline.progress(d, psi_deg)
    mesh = mesh_at(result, psi_deg, settings, outer_diameter) if mesh is None else mesh
    material = mesh.material  # the stress settings' E and nu (steel unless the design file says)
    curve = load.torque_curve(d, result.outline, curves, torques, progress, sections, material, outer_diameter)
    stiff = load.stiffness([c.torque for c in curve], [c.twist for c in curve], t1, t2)
    turn, twist = load.transmission_error(d, result.outline, curves, te_torque, sections=sections,
                                          material=material, outer_diameter=outer_diameter)
    buckling = load.buckling_torque(d, material)
    rating = mesh.rating()
    rated = rating["rated_torque"]
    unchecked = rating["unchecked"]
    pressure = [float(ratings.contact_pressure(d, c.pairs, c.forces, material).max()) for c in curve]
    radial = [ratings.radial_load(c.pairs, c.forces) for c in curve]
    ratchet_load = mesh.ratcheting_load()
    rim_give, bearing_give = mesh.gives(ratchet_load)
    rigid = mesh.ratcheting_torque(rigid_bearing=True) if mesh.bearing is not None else rating["ratcheting_torque"]
    held = mesh.bearing
    lost = (load.lost_motion(d, result.outline, curves, load.LOST_MOTION_SHARE * rated, progress, sections,
                             material, outer_diameter) if rated else None)
    last = curve[-1]
    report = {
        "design": design.to_dict(), "derived": d.derived(), "model": MODEL, "psi_deg": psi_deg,
        "material": {"youngs_modulus_MPa": material[0], "poisson_ratio": material[1]},
        "torques": [{"torque_Nm": c.torque / 1e3, "twist_arcsec": c.twist * ARCSEC, "twist_rad": c.twist,
                     "mesh_twist_rad": c.mesh_twist, "loaded_pairs": c.loaded,
                     "max_force_N": c.max_force, "forces_N": c.forces, "max_contact_pressure_MPa": p,
                     "radial_load_N": w, "rim_lift_mm": mesh.c_r * w,
                     "fatigue_safety": (mesh.fatigue(c.torque) if c.torque >= 0 and "fatigue" not in unchecked
                                        else None)}
                    for c, p, w in zip(curve, pressure, radial)],
        "pairs": {"phi_deg": [math.degrees(v) for v in last.pairs.phi], "gap_mm": last.pairs.gap,
                  "lever_arm_mm": last.pairs.arm, "compliance_mm_per_N": last.compliance,
                  "radial_share": last.pairs.radial, "relative_curvature_per_mm": last.pairs.kappa,
                  "face_width_mm": last.pairs.width, "section": last.pairs.section,
                  "sections": len(sections) if sections else 1},
        "rating": {"rated_torque_Nm": _nm(rated), "limited_by": rating["limited_by"],
                   "limits_Nm": {k: _nm(v) for k, v in rating["limits"].items()},
                   "unchecked": rating["unchecked"], "root_stress_from": mesh.root_stress_source(),
                   "ratcheting_torque_Nm": _nm(rating["ratcheting_torque"] or None),
                   "ratcheting": {"radial_load_N": ratchet_load, "rim_give_mm": rim_give,
                                  "bearing_give_mm": bearing_give, "rigid_bearing_torque_Nm": _nm(rigid or None),
                                  "bearing": None if held is None else {
                                      "balls": held.balls, "ball_diameter_mm": held.ball_diameter,
                                      "pitch_diameter_mm": 2 * held.pitch_radius, "ring_thickness_mm": held.ring,
                                      "contact_mm_per_N2_3": held.contact,
                                      "preload_N": float(bearing.preload(held).max()),
                                      "static_limit_MPa": bearing.STATIC_LIMIT}},
                   "lost_motion_arcmin": lost * ARCSEC / 60 if lost is not None else None,
                   "lost_motion_at_Nm": load.LOST_MOTION_SHARE * rated / 1e3 if rated else None,
                   "rim_radial_compliance_mm_per_N": mesh.c_r, "meshing_depth_mm": mesh.depth,
                   "safety_factors": ratings.SAFETY, "contact_limit_MPa": ratings.CONTACT_LIMIT,
                   "model": RATING_MODEL},
        "stiffness_Nm_per_rad": {k: (v / 1e3 if v is not None else None) if k[0] in "KT" else v
                                 for k, v in stiff.items()},
        "transmission_error": {"torque_Nm": te_torque / 1e3, "peak_to_peak_arcsec": float(np.ptp(twist) * ARCSEC)},
        "buckling_torque_Nm": _nm(buckling),
        "buckling_formula": None if buckling is None else BUCKLING_FORMULA,
        "verdict": ratings.verdict(rating, required)}
    return LoadRun(report, curve, stiff, (turn, twist, te_torque), mesh)


def summary(report, body_type):
    """The lines the ``load`` command prints, read from ``report`` alone."""
    last = report["torques"][-1]
    stiff, te, rating = report["stiffness_Nm_per_rad"], report["transmission_error"], report["rating"]
    buckling = report["buckling_torque_Nm"]
    lines = [f"load at psi = {report['psi_deg']:g} deg: {last['torque_Nm']:g} N m on {last['loaded_pairs']} tooth "
             f"pairs, largest force {last['max_force_N']:.4g} N, twist {last['twist_arcsec']:.4g} arcsec",
             "mesh stiffness (wave generator rigid): " + ", ".join(
                 f"{k} {stiff[k]:.4g} N m/rad" for k in ("K1", "K2", "K3") if stiff[k]),
             f"loaded transmission error at {te['torque_Nm']:g} N m: {te['peak_to_peak_arcsec']:.3g} arcsec peak to "
             "peak" + (f"; torsional buckling of the {body_type}: {buckling:.4g} N m" if buckling else "")]
    if rating["rated_torque_Nm"] is not None:
        lines.append(f"rated torque {rating['rated_torque_Nm']:.4g} N m (limited by {rating['limited_by']}); "
                     + ", ".join(f"{k} {v:.4g} N m" for k, v in rating["limits_Nm"].items() if v is not None)
                     + (f"; ratcheting torque {rating['ratcheting_torque_Nm']:.4g} N m"
                        if rating["ratcheting_torque_Nm"] else ""))
    ratchet = rating["ratcheting"]
    if rating["ratcheting_torque_Nm"] and ratchet["bearing"]:
        lines.append(f"ratcheting at a radial load of {ratchet['radial_load_N']:.4g} N a major axis: the circular "
                     f"spline's rim gives {ratchet['rim_give_mm'] * 1e3:.3g} um, the wave generator's bearing "
                     f"({ratchet['bearing']['balls']} balls of {ratchet['bearing']['ball_diameter_mm']:.3g} mm) "
                     f"{ratchet['bearing_give_mm'] * 1e3:.3g} um, together the meshing depth "
                     f"{rating['meshing_depth_mm'] * 1e3:.3g} um (with a rigid bearing: "
                     f"{ratchet['rigid_bearing_torque_Nm']:.4g} N m)")
    for name, why in rating["unchecked"].items():
        lines.append(f"not checked: {name} ({why})")
    lines.append("Load: " + report["verdict"]["summary"])
    if rating["lost_motion_arcmin"] is not None:
        lines.append(f"lost motion at +-{load.LOST_MOTION_SHARE * 100:g} % of the rated torque "
                     f"(+-{rating['lost_motion_at_Nm']:.3g} N m): {rating['lost_motion_arcmin']:.3g} arcmin")
    return lines
