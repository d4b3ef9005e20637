"""The flexspline stress picture (stress.png): the von Mises stress in the middle
plane of the face width at the major and at the minor axis (a few teeth each, where
the tooth roots are seen), and the hoop stress round the quarter ring at the tooth
roots (outer surface) and the bore beside thin-ring theory."""
import numpy as np

from ..core import stress


def _slice(points, values, half_width, z=0.0):
    mid = np.abs(points[:, 2] - z) <= 1e-9 * max(1.0, half_width)
    return points[mid], values[mid]


def _zoom(ax, points, triangles, vm, centre_deg, span, vmax, title):
    """The mesh's own faces in the middle plane near one axis, turned so that the
    axis points up (u along the ring, v radial)."""
    import matplotlib.tri as mtri

    theta = np.arctan2(points[:, 0], points[:, 1])
    near = np.abs(theta - np.radians(centre_deg)) <= span
    tri = triangles[near[triangles].all(axis=1)]
    c = np.radians(centre_deg)
    u = points[:, 0] * np.cos(c) - points[:, 1] * np.sin(c)
    v = points[:, 0] * np.sin(c) + points[:, 1] * np.cos(c)
    art = ax.tripcolor(mtri.Triangulation(u, v, tri), vm, shading="gouraud", cmap="jet", vmin=0.0, vmax=vmax)
    used = np.unique(tri)
    ax.set_xlim(u[used].min(), u[used].max())
    ax.set_ylim(v[used].min(), v[used].max())
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("along the ring [mm]")
    ax.set_ylabel("radius [mm]")
    return art


def stress_figure(design, settings, figures, points, tensor, triangles, path):
    """Write the stress picture to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    geometry = stress.Geometry(**{k: figures["geometry"][k] for k in ("bore", "root", "tip", "half_width")},
                               pitch=2 * np.pi / design.z_flex)
    vm = stress.von_mises(tensor)
    hoop = stress.hoop_stress(points, tensor)
    z = figures.get("slice_z", 0.0)
    where = "the open end" if figures.get("coned") else "middle of the face width"
    mid, vm_mid = _slice(points, vm, geometry.half_width, z)
    _, hoop_mid = _slice(points, hoop, geometry.half_width, z)
    fig = plt.figure(figsize=(13, 7.5), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[1.0, 1.1])
    span = 2.6 * geometry.pitch
    vmax = float(vm_mid.max())
    art = None
    for k, (centre, name) in enumerate(((0.0, "major axis"), (90.0, "minor axis"))):
        ax = fig.add_subplot(grid[0, k])
        art = _zoom(ax, points, triangles, vm, centre, span, vmax,
                    f"von Mises stress at the {name}, {where}")
    fig.colorbar(art, ax=fig.axes, shrink=0.9, label="von Mises [MPa]", location="right")
    ax = fig.add_subplot(grid[1, :])
    r = np.hypot(mid[:, 0], mid[:, 1])
    deg = np.degrees(np.arctan2(mid[:, 0], mid[:, 1]))
    t = geometry.root - geometry.bore
    toothed = geometry.tip > geometry.root
    outer = r >= geometry.root - 1e-6 * max(design.module, t)
    if toothed:  # the root lands and fillets: up to 0.1 m above the root circle
        outer &= r <= geometry.root + 0.1 * design.module
    bore = r <= geometry.bore + 1e-6 * max(design.module, geometry.bore)
    pitch = np.round(np.radians(deg) / geometry.pitch)  # tooth spaces sit at whole pitches
    for mask, label, style in ((outer, "FEM, tooth roots: the largest |hoop| of each tooth space" if toothed
                                else "FEM, outer surface", "C3.-"), (bore, "FEM, bore", "C0.-")):
        xs, ys = [], []
        for k in np.unique(pitch[mask]):  # one point per pitch: the extreme of that space's root
            sel = np.flatnonzero(mask & (pitch == k))
            i = sel[np.argmax(np.abs(hoop_mid[sel]))]
            xs.append(deg[i])
            ys.append(hoop_mid[i])
        ax.plot(xs, ys, style, ms=3, lw=0.8, label=label)
    grid_deg = np.linspace(0, 90, 361)
    beam, shell = stress.ring_theory(design, settings, t, np.radians(grid_deg))
    if figures.get("coned"):  # the deformation at the slice: w0 times the coning factor there
        factor = float(stress.coning_factor(design, z))
        beam, shell = beam * factor, shell * factor
    ax.plot(grid_deg, shell, "k-", lw=1, label="thin-ring theory, wall only: E t / (2 (1 - nu^2)) d_kappa")
    ax.plot(grid_deg, -shell, "k-", lw=1)
    ax.plot(grid_deg, beam, "k--", lw=1, label="the same with E (a narrow ring)")
    ax.plot(grid_deg, -beam, "k--", lw=1)
    ax.axhline(0, color="0.7", lw=0.5)
    ax.set_xlim(0, 90)
    ax.set_xlabel("angle from the major axis [deg]")
    ax.set_ylabel(f"hoop stress, {where} [MPa]")
    fat = figures["fatigue"]
    sf = fat["safety_factor"]
    ax.set_title(f"{design.z_flex} teeth, m = {design.module:g} mm, w0 = {design.w0:g} mm, "
                 f"{figures['model']} ring, {figures['nodes']} nodes: largest von Mises "
                 f"{figures['von_mises']['value']:.0f} MPa ({figures['von_mises']['where']}), "
                 f"fatigue safety factor {sf:.2f}" if sf else "", fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
