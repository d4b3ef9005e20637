"""The omega* study: the same design at several radial deformation coefficients.

Each row holds the comparison of the envelope-simulation literature with measured
numbers where it has words: meshing depth, envelope-forming range and positions,
tooth pairs in contact, clearances, minimum clearance and the largest meshing-out
gap. ``verdict`` places each omega* against the recommended window
0.8 <= omega* <= 1.2; a design the engine refuses (it does not mesh, or its curves
cannot be vouched for) is a row with its reason and no figures.
"""
import warnings

from .design import OMEGA_WINDOW, DesignWarning
from .errors import DesignError
from .pipeline import run_design

DEFAULT_OMEGAS = (0.8, 1.0, 1.2)

COLUMNS = [
    # key, header, unit, scale
    ("omega_star", "omega*", "", 1.0),
    ("meshing_depth", "depth", "um", 1e3),
    ("contact_width_deg", "range", "deg", 1.0),
    ("contact_positions", "curves", "", 1.0),
    ("teeth_in_contact", "pairs", "", 1.0),
    ("root_clearance_major", "c_root", "um", 1e3),
    ("tip_clearance_minor", "c_minor", "um", 1e3),
    ("min_clearance", "c_min", "um", 1e3),
    ("max_meshing_out_gap", "gap_out", "um", 1e3),
]


def verdict(omega):
    lo, hi = OMEGA_WINDOW
    if omega < lo:
        return "below window: interference risk"
    if omega > hi:
        return "above window: jumping risk"
    return "inside window"


def row(result):
    f = result.figures
    right = f["flanks"]["right"]
    return {
        "omega_star": result.design.omega_star,
        "meshing_depth": f["meshing_depth"],
        "contact_width_deg": right["contact_width_deg"],
        "contact_positions": right["contact_positions"],
        "teeth_in_contact": right["teeth_in_contact"],
        "root_clearance_major": f["root_clearance_major"],
        "tip_clearance_minor": f["tip_clearance_minor"],
        "min_clearance": f["min_clearance"],
        "max_meshing_out_gap": f["max_meshing_out_gap"],
        "verdict": verdict(result.design.omega_star),
    }


def refused_row(omega, error):
    return {"omega_star": omega, **{key: None for key, *_ in COLUMNS[1:]}, "verdict": f"refused: {error}"}


def sweep(design, omegas=DEFAULT_OMEGAS, progress=None):
    """Run ``design`` at each omega*; returns (results, rows). A refused design gives
    None in results and a row with its reason."""
    results, rows = [], []
    for i, omega in enumerate(omegas):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DesignWarning)  # the verdict says it
            variant = design.replace(omega_star=omega)
        try:
            res = run_design(variant)
            results.append(res)
            rows.append(row(res))
        except DesignError as exc:
            results.append(None)
            rows.append(refused_row(omega, exc))
        if progress:
            progress((i + 1) / len(omegas), f"omega* = {omega:g}")
    return results, rows


def table(rows):
    """The comparison as fixed-width text (one line per omega*)."""
    heads = [f"{h}[{u}]" if u else h for _, h, u, _ in COLUMNS] + ["verdict"]
    lines = ["  ".join(f"{h:>12}" for h in heads[:-1]) + "  verdict"]
    for r in rows:
        cells = []
        for key, _, _, scale in COLUMNS:
            if r[key] is None:
                cells.append(f"{'-':>12}")
                continue
            v = r[key] * scale
            cells.append(f"{int(v):12d}" if key == "contact_positions" else f"{v:12.3f}")
        lines.append("  ".join(cells) + "  " + r["verdict"])
    return "\n".join(lines)
