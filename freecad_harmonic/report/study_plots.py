"""Pictures of design studies and of the optimiser (Matplotlib, no pyplot).

- :func:`draw_study`: one parameter: the tooth spaces coloured by the value (a colour
  bar, readable for 50 values), the figures against the value with the verdict
  of every design marked (green good, orange warnings, red fails) and the failing
  stretches shaded, and the load figures (rated torque with its limit, ratcheting
  torque, the mesh's stiffness) against the value.
- :func:`draw_map`: two parameters: a heat map of each figure (tooth pairs in
  contact, meshing depth, true minimum clearance, meshing-out gap), the designs with
  warnings hatched with dots and the failing ones with crosses; refused designs grey.
- :func:`draw_convergence`: the optimiser's best goal value against the designs
  evaluated, with the starting design's value.
"""
import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.patches import Patch, Rectangle

from ..core.design import OMEGA_WINDOW
from ..core.optimize import FIGURE_WORDS, GOALS, PENALTY
from ..core.study import MAP_FIGURES, label
from .plots import _save

VERDICT_COLOURS = {"good": "tab:green", "warnings": "tab:orange", "fails": "tab:red"}
TITLES = {
    "teeth_in_contact": ("tooth pairs in contact", 1.0, ""),
    "meshing_depth": ("meshing depth", 1e3, "µm"),
    "min_clearance": ("true minimum clearance", 1e3, "µm"),
    "max_meshing_out_gap": ("largest meshing-out gap", 1e3, "µm"),
}


def _label(study, key):
    """The parameter's label (words and unit, as the GUI shows it)."""
    return label(study.base, key)


def _axis(values):
    """(positions, tick names): numbers as they are; names (a wave generator) at 0, 1, ..."""
    if all(isinstance(v, str) for v in values):
        return np.arange(len(values), dtype=float), list(values)
    return np.array(values, dtype=float), None


def _name_ticks(ax, names, axis="x"):
    if names:
        getattr(ax, f"set_{axis}ticks")(range(len(names)))
        getattr(ax, f"set_{axis}ticklabels")([n.replace("_", " ") for n in names], fontsize=7, rotation=20)


def draw_study(fig, study):
    ax0, ax1, ax3 = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.2, 1, 1]})
    values, names = _axis(study.values)
    norm = Normalize(values.min(), values.max() if values.max() > values.min() else values.min() + 1)
    cmap = colormaps["viridis"]
    for v, row in zip(values, study.rows):
        if row.get("envelope") is None:
            continue
        env, prof = np.array(row["envelope"]), np.array(row["profile"])
        ax0.plot(env[:, 0], env[:, 1] - row["r_g"], color=cmap(norm(v)), lw=0.9)
        ax0.plot(prof[:, 0], prof[:, 1] - row["r_g"], color=cmap(norm(v)), lw=0.5, ls="--")
    ax0.set_aspect("equal")
    ax0.set_xlabel("X_G [mm]")
    ax0.set_ylabel("Y_G - r_G [mm]")
    ax0.set_title("envelopes (solid) and final profiles (dashed)", fontsize=9)
    bar = fig.colorbar(ScalarMappable(norm, cmap), ax=ax0, label=_label(study, study.param), shrink=0.8)
    _name_ticks(bar.ax, names, "y")

    ok = [i for i, r in enumerate(study.rows) if r["figures"]]
    x = values[ok]
    fig_of = lambda key, scale: np.array([study.rows[i]["figures"][key] * scale for i in ok])  # noqa: E731
    line = "-" if names is None else "o"  # names are not a scale: points, no lines between them
    if ok:
        ax1.plot(x, fig_of("meshing_depth", 1e3), line, color="tab:blue", lw=1, ms=4, label="meshing depth [µm]")
        ax1.plot(x, fig_of("max_meshing_out_gap", 1e3), line, color="tab:purple", lw=1, ms=4,
                 label="largest meshing-out gap [µm]")
    ax1.set_xlabel(_label(study, study.param))
    ax1.set_ylabel("µm")
    ax2 = ax1.twinx()
    if ok:
        ax2.plot(x, fig_of("teeth_in_contact", 1.0), line, color="0.2", lw=1.2, label="tooth pairs in contact")
        colours = [VERDICT_COLOURS[study.rows[i]["verdict"]] for i in ok]
        ax2.scatter(x, fig_of("teeth_in_contact", 1.0), c=colours, s=22, zorder=5, edgecolors="k", linewidths=0.3)
    ax2.set_ylabel("tooth pairs in contact (weaker flank)")
    step = np.min(np.diff(np.sort(values))) if len(values) > 1 else 1.0
    for v, row in zip(values, study.rows):
        if row["verdict"] == "fails":
            ax1.axvspan(v - step / 2, v + step / 2, color="tab:red", alpha=0.12, lw=0)
    if study.param == "omega_star":
        ax1.axvspan(*OMEGA_WINDOW, color="tab:green", alpha=0.06)
    handles = ax1.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    handles += [Patch(color=c, label=f"verdict: {k}") for k, c in VERDICT_COLOURS.items()]
    # below the axes, off the curves
    ax1.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, framealpha=0.85)
    ax1.grid(alpha=0.3)
    refused = len(study.rows) - len(ok)
    failing = sum(row["verdict"] == "fails" for row in study.rows)
    title = f"{len(study.rows)} designs, " + (f"{refused} refused" if refused else "none refused")
    if failing:
        title += f"; {failing} failing (shaded red: the table says why)"
    ax1.set_title(title, fontsize=9)
    _draw_load(ax3, study, x, ok, names is not None)
    for ax in (ax1, ax3):
        _name_ticks(ax, names)
    fig.tight_layout()


#: the marker of a design's rated torque by the limit that sets it (core.ratings' names)
LIMIT_MARKERS = {"contact": "o", "ratcheting": "s", "fatigue": "v", "buckling": "D", "bearing": "P"}


def _draw_load(ax, study, x, ok, points=False):
    """Rated and ratcheting torque (N m) and the mesh's stiffness against the value
    (``points``: markers only, for values that are names)."""
    def of(key):
        return np.array([np.nan if study.rows[i]["figures"].get(key) is None else study.rows[i]["figures"][key]
                         for i in ok], dtype=float)

    if ok and "rated_torque_Nm" in study.rows[ok[0]]["figures"]:
        rated = of("rated_torque_Nm")
        if not points:
            ax.plot(x, rated, "-", color="tab:red", lw=1.2)
        # each design's marker names the limit that sets its rated torque
        limited = np.array([study.rows[i]["figures"].get("limited_by") or "" for i in ok])
        for name, marker in LIMIT_MARKERS.items():
            at = limited == name
            if at.any():
                ax.plot(np.asarray(x)[at], rated[at], marker, ls="none", color="tab:red", ms=4,
                        label=f"rated torque [N m], limited by {name}")
        ax.plot(x, of("ratcheting_torque_Nm"), "x" if points else "x--", color="tab:orange", ms=4, lw=1,
                label="ratcheting torque [N m]")
        twin = ax.twinx()
        twin.plot(x, of("stiffness_Nm_per_rad") / 1e3, "^" if points else "^-", color="tab:blue", ms=3, lw=1,
                  label="stiffness K2 [kN m/rad]")
        twin.set_ylabel("mesh stiffness K2, 9 to 30 N m [kN m/rad]", color="tab:blue")
        handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
        ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2,
                  framealpha=0.85)
    ax.set_xlabel(_label(study, study.param))
    ax.set_ylabel("torque [N m]")
    ax.set_yscale("log")
    ax.set_title("under load: rated and ratcheting torque, stiffness K2", fontsize=9)
    ax.grid(alpha=0.3)


def draw_map(fig, study):
    axes = fig.subplots(2, 2).ravel()
    (x, xnames), (y, ynames) = _axis(study.values), _axis(study.values2)
    verdict = study.verdict_grid()
    for ax, key in zip(axes, MAP_FIGURES):
        title, scale, unit = TITLES[key]
        z = np.ma.masked_invalid(study.grid(key) * scale)
        cmap = colormaps["viridis"].copy()
        cmap.set_bad("0.8")
        mesh = ax.pcolormesh(x, y, z, shading="nearest", cmap=cmap)
        fig.colorbar(mesh, ax=ax, label=f"{title} [{unit}]" if unit else title)
        ex, ey = _edges(x), _edges(y)
        for (j, i), code in np.ndenumerate(verdict):
            if code:  # the cell of a design with warnings (dots) or failing (crosses)
                ax.add_patch(Rectangle((ex[i], ey[j]), ex[i + 1] - ex[i], ey[j + 1] - ey[j], fill=False,
                                       hatch=".." if code == 1 else "xx", lw=0.4, edgecolor="k"))
        ax.set_xlabel(_label(study, study.param))
        ax.set_ylabel(_label(study, study.param2))
        _name_ticks(ax, xnames)
        _name_ticks(ax, ynames, "y")
        ax.set_title(title, fontsize=9)
    handles = [Patch(facecolor="white", edgecolor="k", hatch="..", label="warnings"),
               Patch(facecolor="white", edgecolor="k", hatch="xx", label="fails"),
               Patch(facecolor="0.8", label="refused (no figures)")]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.04, 1, 1))


def _edges(v):
    """Cell edges about sorted centres (midpoints; half a step beyond the ends)."""
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def draw_convergence(fig, optimum):
    ax = fig.subplots()
    figure, sign, unit, words = GOALS[optimum.problem.goal]
    scale = 1e3 if unit == "mm" else 1.0
    shown = "µm" if unit == "mm" else unit
    # every design run, in order (the start design, when it was run to time the budget, first),
    # and the best feasible one so far (the least objective: the optimiser's own choice)
    first = optimum.evaluations - len(optimum.evaluated) + 1
    feasible = [(first + i, v * scale) for i, (v, j) in enumerate(optimum.evaluated) if j < PENALTY and v is not None]
    others = [(first + i, v * scale) for i, (v, j) in enumerate(optimum.evaluated) if j >= PENALTY and v is not None]
    if feasible:
        ax.plot(*zip(*feasible), ".", color="tab:blue", alpha=0.5, label="a design, feasible")
    if others:
        ax.plot(*zip(*others), "x", color="0.6", ms=4, label="a design, a constraint not met")
    ev, best, least = [], [], PENALTY
    for i, (v, j) in enumerate(optimum.evaluated):
        if j < least and v is not None:
            least, value = j, v * scale
        ev.append(first + i)
        best.append(value if least < PENALTY else np.nan)
    ax.step(ev, best, where="post", color="tab:blue", lw=1.4, label="best feasible design")
    start = optimum.goal_value(optimum.start_row)
    if start is not None:
        ax.axhline(start * scale, color="0.4", ls="--", lw=1, label=f"starting design: {start * scale:.4g} {shown}")
    final = optimum.goal_value(optimum.best_row)
    if final is not None:
        ax.plot([ev[-1]], [final * scale], "o", color="tab:red", label=f"best: {final * scale:.4g} {shown}")
    ax.set_xlabel("designs evaluated")
    ax.set_ylabel(f"{FIGURE_WORDS[figure]} [{shown}]" if shown else FIGURE_WORDS[figure])
    ax.set_title(f"goal: {words}; {optimum.evaluations} designs in {optimum.seconds:.1f} s ({optimum.status})",
                 fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()


def study_figure(study, path):
    if study.is_map:
        return _save(draw_map, path, (12, 9), study)
    return _save(draw_study, path, (18, 5.2), study)


def convergence_figure(optimum, path):
    return _save(draw_convergence, path, (8, 4.8), optimum)
