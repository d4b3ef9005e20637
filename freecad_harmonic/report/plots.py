"""Matplotlib figures of the engine. Each ``draw_*`` fills a given Figure (the GUI puts
it on a Qt canvas); each ``*_figure`` draws on a new Figure and saves it. No pyplot:
files render with Agg and no display is needed.

- :func:`envelope_figure`: the envelope-simulation picture: the family of tooth
  positions, the envelope, the contact points coloured by the wave-generator angle that forms them, the
  final profile with its tip and root circles; left the whole tooth space, right a
  zoom on the right working flank.
- :func:`deviation_figure`: the signed deviation of each fit along each flank.
Studies and the optimiser are drawn by :mod:`.study_plots`.
All plot coordinates are mm relative to the pitch circle of the circular spline.
"""
import os

import numpy as np
from matplotlib import colormaps
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from ..core.coning import EVEN_SHARE
from ..core.figures import working_rays
from ..core.fitting import evaluate
from .files import envelope_draws

FAMILY_CURVES = 90


def _frame(result):
    """Shift so that y = 0 is the circular-spline pitch circle."""
    return result.design.r_g


def contact_points(result, every=8):
    """Envelope points of the working flanks (every ``every``-th ray) and the
    wave-generator angle (deg) that forms each: the points of contact."""
    left, right = working_rays(result.boundary, result.space)
    sel = np.flatnonzero(left | right)[::every]
    env = result.envelope_points()[sel]
    return env, np.degrees(result.boundary.phi[sel])


def _draw_space(ax, result, zoom=None, curves=FAMILY_CURVES):
    y0 = _frame(result)
    d, sp = result.design, result.space
    every = max(1, len(result.phi) // curves)
    family = [np.column_stack([result.X[k], result.Y[k] - y0]) for k in range(0, len(result.phi), every)]
    ax.add_collection(LineCollection(family, colors="0.78", linewidths=0.35, zorder=1))
    env = result.envelope_points()
    ax.plot(env[:, 0], env[:, 1] - y0, color="k", lw=1.1, label="envelope (exact polar boundary)", zorder=3)
    ax.plot(result.profile[:, 0], result.profile[:, 1] - y0, color="tab:red", lw=1.0, ls="--",
            label=f"circular-spline profile ({d.fit_method})", zorder=4)
    pts, angle = contact_points(result)
    sc = ax.scatter(pts[:, 0], pts[:, 1] - y0, c=angle, s=6, cmap="viridis", zorder=5,
                    label="contact points (forming angle)")
    th = np.linspace(-d.pitch_angle / 2, d.pitch_angle / 2, 200)
    for radius, name in ((sp.r_tip, "tip circle"), (sp.r_root, "root circle")):
        ax.plot(radius * np.sin(th), radius * np.cos(th) - y0, color="tab:blue", lw=0.6, ls=":")
    ax.set_aspect("equal")
    ax.set_xlabel("X_G [mm]")
    ax.set_ylabel("Y_G - r_G [mm]")
    if zoom:
        ax.set_xlim(*zoom[0])
        ax.set_ylim(*zoom[1])
    return sc


def _save(draw, path, size, *args):
    """Draw on a new Figure and write a PNG: zlib level 1 writes these line plots in a
    third of the default level's time for files about 20 % larger (measured)."""
    fig = Figure(figsize=size)
    draw(fig, *args)
    fig.savefig(path, dpi=110, pil_kwargs={"compress_level": 1})
    return path


def envelope_figures(result, folder):
    """Draw the figures of :func:`.files.envelope_draws` one after another."""
    for name, *args in envelope_draws(result, folder):
        globals()[name](*args)


def sections_figure(result, path):
    return _save(draw_sections, path, (13, 4.8), result)


def draw_sections(fig, result):
    """Left: each section's smallest clearance to the final curves at each
    wave-generator angle (the exact sweep of core.clearance). Right: per section the
    tooth pairs in contact and the tooth's profile shift and thickness change."""
    f = result.figures
    rows = f["sections"]
    ax0, ax1 = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.6, 1]})
    cmap = colormaps["viridis"]
    for row, (phi, gap) in zip(rows, result.section_curves):
        colour = cmap(row["index"] / max(1, len(rows) - 1))
        label = (f"z = {row['z']:.2f} mm, omega* = {row['omega_star']:.3f}"
                 + (" (generating)" if row["generating"] else ""))
        ax0.plot(np.degrees(phi), gap * 1e3, color=colour, lw=2.2 if row["generating"] else 1.2, label=label)
    ax0.axhline(0, color="k", lw=0.8)
    top = max(5.0, 3e3 * max(r["min_clearance"] for r in rows))  # the working flanks, not the tip lands
    ax0.set_ylim(min(-0.5, min(r["min_clearance"] for r in rows) * 1.2e3), top)
    ax0.axhline(result.design.fit_tol * 1e3, color="k", lw=0.8, ls=":", label="fit band (contact)")
    ax0.set_xlabel("wave-generator angle phi (deg)")
    ax0.set_ylabel("clearance to the profile (µm)")
    ax0.set_title(f"{result.design.body_type} flexspline, {len(rows)} sections: smallest clearance "
                  "at each wave-generator angle", fontsize=9)
    ax0.legend(fontsize=7, loc="upper right")
    ax0.grid(alpha=0.3)
    z = [r["z"] for r in rows]
    pairs = [r["teeth_in_contact"] for r in rows]
    ax1.plot(z, pairs, "o-", color="tab:blue", label="tooth pairs in contact")
    ax1.axhline(EVEN_SHARE * max(pairs), color="tab:blue", lw=0.8, ls=":", label=f"{EVEN_SHARE:g} x the best section's")
    ax1.set_ylim(0, 1.15 * max(max(pairs), 1e-9))
    ax1.legend(fontsize=7, loc="lower left")
    ax1.set_xlabel("z from the diaphragm (mm)")
    ax1.set_ylabel("tooth pairs in contact", color="tab:blue")
    ax2 = ax1.twinx()
    ax2.plot(z, [r["shift"] * 1e3 for r in rows], "s--", color="tab:red", label="profile shift")
    ax2.plot(z, [r["thickness"] * 1e3 for r in rows], "^:", color="tab:orange", label="thickness change")
    ax2.set_ylabel("profile shift, thickness change (µm)", color="tab:red")
    ax2.legend(fontsize=7, loc="lower right")
    ax1.set_title(f"3-D tooth ({result.design.relief} law): tooth pairs per section", fontsize=9)
    ax1.grid(alpha=0.3)
    fig.tight_layout()


def envelope_figure(result, path):
    return _save(draw_envelope, path, (13, 6.2), result)


def deviation_figure(result, path):
    return _save(draw_deviation, path, (12, 4.2), result)


def draw_envelope(fig, result):
    d, sp = result.design, result.space
    ax0, ax1 = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.4, 1], "wspace": 0.32})  # room for ax1's label
    y0 = _frame(result)
    half = d.r_g * np.sin(d.pitch_angle / 2)
    ax0.set_xlim(-half, half)
    ax0.set_ylim(sp.r_tip - y0 - 0.35 * d.module, sp.r_root - y0 + 0.25 * d.module)
    sc = _draw_space(ax0, result)
    ax0.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=7, framealpha=0.9)  # off the curves
    fig.suptitle(f"{d.tooth['form']} tooth, m = {d.module:g} mm, Z_F = {d.z_flex}, Z_R = {d.z_circular}, "
                 f"omega* = {d.omega_star:g}, {d.wave_generator}", fontsize=10)
    ax0.set_title("one tooth space", fontsize=9)
    right = np.vstack(sp.right)
    xs, ys = right[:, 0], right[:, 1] - y0
    pad = 0.15 * (ys.max() - ys.min())
    _draw_space(ax1, result, zoom=((xs.min() - pad, xs.max() + pad), (ys.min() - pad, ys.max() + pad)))
    ax1.set_title("right flank", fontsize=9)
    fig.subplots_adjust(left=0.08, right=0.9, bottom=0.24, top=0.86)
    cb = fig.colorbar(sc, ax=[ax0, ax1], shrink=0.8, pad=0.02)
    cb.set_label("wave-generator angle phi of contact [°]")


def draw_preview(fig, result):
    """The task panel's preview: one tooth space, a light family, envelope, contact
    points and profile (drawn in well under 100 ms)."""
    d, sp = result.design, result.space
    ax = fig.subplots()
    y0 = _frame(result)
    half = d.r_g * np.sin(d.pitch_angle / 2)
    ax.set_xlim(-half, half)
    ax.set_ylim(sp.r_tip - y0 - 0.35 * d.module, sp.r_root - y0 + 0.25 * d.module)
    _draw_space(ax, result, curves=24)
    ax.tick_params(labelsize=7)
    ax.xaxis.label.set_size(7)
    ax.yaxis.label.set_size(7)
    fig.tight_layout()


def _along(results):
    """(arc length, deviation) of the fits of a flank, piece after piece (each
    piece's deviations are at points spread evenly along it)."""
    xs, ys, start = [], [], 0.0
    for res in results:
        pts = evaluate(res.curve, np.linspace(0.0, 1.0, 65))
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        xs.append(start + np.linspace(0.0, length, len(res.deviation)))
        ys.append(res.deviation)
        start += length
    return np.concatenate(xs), np.concatenate(ys)


def draw_deviation(fig, result):
    d = result.design
    axes = fig.subplots(1, 2, sharey=True)
    band = d.fit_tol / 2 * 1e3
    for ax, side in zip(axes, ("left", "right")):
        for method, fits in result.fits.items():
            res = fits[side]
            s, dev = _along(res)
            poles = sum(len(r.curve.poles) for r in res)
            worst = max(r.max_dev for r in res)
            dev_text = f"max {worst * 1e3:.3f} µm" if np.isfinite(worst) else "leaves its flank"
            label = f"{method}: {dev_text}, {poles} poles, {len(res)} piece(s)"
            out = not np.isfinite(worst) or worst * 1e3 > 3 * band  # off the scale: drawn faint
            ax.plot(s, np.clip(dev, -1e3, 1e3) * 1e3, lw=0.8 if out else 1, alpha=0.5 if out else 1, label=label)
        ax.axhline(band, color="k", lw=0.6, ls=":")
        ax.axhline(-band, color="k", lw=0.6, ls=":")
        ax.set_title(f"{side} flank (tip -> apex); dotted: +-{band:.3g} µm about the band centre", fontsize=9)
        ax.set_xlabel("arc length along the flank [mm]")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.17))  # below: off the curves
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("deviation from the target [µm]")
    lim = 3 * band
    axes[0].set_ylim(-lim, lim)
    fig.subplots_adjust(left=0.08, right=0.99, bottom=0.34, top=0.92, wspace=0.05)  # no tight_layout: one draw
