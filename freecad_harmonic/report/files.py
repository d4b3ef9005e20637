"""Write the engine's results: envelope.csv, profile.csv, flexspline_tooth.csv (the
outline that was swept, tooth frame, mm), report.json, sweep tables."""
import csv
import json
import math
import os

import numpy as np


def envelope_draws(result, folder):
    """[(function name, result, path)]: envelope.png and fit_deviation.png of one
    result in ``folder``, and sections.png when the result has sections (a cup or
    hat), each drawn by its function of :mod:`.plots` (named here, so that a
    process that only hands them on never imports matplotlib)."""
    draws = [("envelope_figure", result, os.path.join(folder, "envelope.png")),
             ("deviation_figure", result, os.path.join(folder, "fit_deviation.png"))]
    if result.section_curves:
        draws.append(("sections_figure", result, os.path.join(folder, "sections.png")))
    return draws


def write_points(path, points):
    """CSV with header ``x,y`` (mm, circular-spline frame)."""
    np.savetxt(path, points, delimiter=",", header="x,y", comments="", fmt="%.9f")


def strict(value):
    """``value`` made strict JSON: numpy scalars and arrays to Python, and every NaN or
    infinity to null with ``<key>_null`` beside it saying why (JSON has no NaN)."""
    if isinstance(value, dict):
        out = {}
        for key, v in value.items():
            v = strict(v)
            out[key] = v
            if v is None and _non_finite(value[key]):
                out[f"{key}_null"] = f"not a finite number ({value[key]!r})"
        return out
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    if isinstance(value, np.ndarray):
        return strict(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _non_finite(value):
    try:
        return not math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def write_json(path, data):
    text = json.dumps(strict(data), indent=2, allow_nan=False)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text + "\n")


def write_envelope_outputs(result, out_dir, limits=None):
    """envelope.csv, profile.csv, flexspline_tooth.csv and report.json of one result;
    returns their paths."""
    os.makedirs(out_dir, exist_ok=True)
    names = ("envelope.csv", "profile.csv", "flexspline_tooth.csv", "report.json")
    paths = {name: os.path.join(out_dir, name) for name in names}
    write_points(paths["envelope.csv"], result.envelope_points())
    write_points(paths["profile.csv"], result.profile)
    write_points(paths["flexspline_tooth.csv"], result.outline)  # the swept outline, tooth frame
    write_json(paths["report.json"], result.report(limits))
    if result.dynamic is not None:  # a pancake drive: the dynamic spline's tooth space beside the fixed one's
        for name, points in (("dynamic_profile.csv", result.dynamic.profile),
                             ("dynamic_envelope.csv", result.dynamic.envelope_points())):
            paths[name] = os.path.join(out_dir, name)
            write_points(paths[name], points)
    rows = result.figures.get("sections")
    if rows:
        paths["flexspline_sections.csv"] = write_sections(os.path.join(out_dir, "flexspline_sections.csv"),
                                                          result, rows)
    return paths


def write_sections(path, result, rows):
    """flexspline_sections.csv: the tooth outline of every section of a cup or hat as
    it is swept and built (profile shift and thickness change applied): section index,
    z (mm from the diaphragm), x, y (mm, tooth frame on the neutral layer)."""
    from ..core.coning import section_outline

    with open(path, "w", newline="", encoding="utf-8") as fh:
        fh.write("section,z,x,y\n")
        for row in rows:
            for x, y in section_outline(result.outline, row):
                fh.write(f"{row['index']},{row['z']:.9f},{x:.9f},{y:.9f}\n")
    return path


def write_table(path, rows):
    """CSV of a list of flat dicts (the first row's keys as the header)."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path


def write_study_outputs(study, out_dir):
    """sweep.csv (one row per design: values, figures, verdict, findings) and
    sweep.json (the base design, thresholds and every row with its findings)."""
    os.makedirs(out_dir, exist_ok=True)
    write_json(os.path.join(out_dir, "sweep.json"), study.to_json())
    return write_table(os.path.join(out_dir, "sweep.csv"), study.table_rows())


def write_optimize_outputs(optimum, out_dir):
    """best_design.json (ready for ``envelope`` / ``build``), candidates.csv (the best
    distinct designs) and optimize.json (problem, history, start and best rows)."""
    os.makedirs(out_dir, exist_ok=True)
    p = optimum.problem
    write_json(os.path.join(out_dir, "best_design.json"), optimum.best)
    rows = []
    for rank, (x, objective, row) in enumerate(optimum.candidates, 1):
        f = row["figures"] or {}
        rows.append({"rank": rank, **dict(zip(p.keys, x)), "objective": objective,
                     **{k: f.get(k) for k in ("teeth_in_contact", "contact_width_deg", "meshing_depth",
                                              "max_meshing_out_gap", "min_clearance", "tip_clearance_minor")},
                     "verdict": row["verdict"], "findings": "; ".join(x["text"] for x in row["findings"])})
    write_table(os.path.join(out_dir, "candidates.csv"), rows)
    write_json(os.path.join(out_dir, "optimize.json"), {
        "goal": p.goal, "variables": [{"key": k, "low": lo, "high": hi} for k, lo, hi in p.variables],
        "constraints": {"min_clearance_mm": p.min_clearance, "tip_clearance_m": p.tip_clearance,
                        "depth_m": p.depth if p.depth is not None else "thresholds.depth_min x tooth height"},
        "thresholds": p.limits, "status": optimum.status, "evaluations": optimum.evaluations,
        "seconds": optimum.seconds, "start": optimum.start_row, "best": optimum.best_row,
        "history": [{"evaluations": e, "objective": j, "goal": g} for e, j, g in optimum.history]})
    return out_dir
