"""Write the engine's results: envelope.csv, profile.csv, flexspline_tooth.csv (the
outline that was swept, tooth frame, mm), report.json, sweep tables."""
import csv
import json
import math
import os

import numpy as np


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
    with open(path, "w") as fh:
        fh.write(text + "\n")


def write_envelope_outputs(result, out_dir):
    """envelope.csv, profile.csv, flexspline_tooth.csv and report.json of one result;
    returns their paths."""
    os.makedirs(out_dir, exist_ok=True)
    names = ("envelope.csv", "profile.csv", "flexspline_tooth.csv", "report.json")
    paths = {name: os.path.join(out_dir, name) for name in names}
    write_points(paths["envelope.csv"], result.envelope_points())
    write_points(paths["profile.csv"], result.profile)
    write_points(paths["flexspline_tooth.csv"], result.outline)  # the swept outline, tooth frame
    write_json(paths["report.json"], result.report())
    return paths


def write_sweep_outputs(rows, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "sweep.csv")
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    write_json(os.path.join(out_dir, "sweep.json"), rows)
    return path
