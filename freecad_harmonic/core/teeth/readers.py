"""Tooth outlines as users have them: CSV as spreadsheets write it, JSON, DXF.

Every reader returns an (n, 2) list of points in mm (the pitch frame) or raises one
DesignError naming ``tooth.file``, with the line number where there is one.

- CSV / text (``.csv``, ``.txt``, ``.dat`` and anything not JSON or DXF): UTF-8 with
  or without a byte-order mark (Excel's "CSV UTF-8"), or Latin-1; CRLF or LF; an
  optional header line; comma, semicolon, tab or spaces between the two columns;
  decimal commas in semicolon files (the continental-European spreadsheet format);
  ``#`` comment lines and blank lines are skipped. Exactly two values a line.
- JSON: a list of [x, y] or an object ``{"points": [...]}``; a BOM is allowed.
- DXF (read with ezdxf): LINE, ARC, CIRCLE arcs, LWPOLYLINE (bulges too), POLYLINE and
  SPLINE entities of the model space, flattened within ``tol`` mm and chained end to
  end into one open outline.
"""
import os

import numpy as np

from .. import inputs
from ..errors import DesignError

KEY = "tooth.file"


def _text(path):
    data = inputs.read_bytes(path, KEY, "outline")
    if b"\0" in data:
        raise DesignError(KEY, f"{path} is a binary file, not a text outline")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def read_json(path):
    data = inputs.parse_json(_text(path), KEY, path)
    if isinstance(data, dict):
        if "points" not in data:
            raise DesignError(KEY, f"{path}: a JSON object needs a 'points' list")
        data = data["points"]
    return data


def _number(text, decimal_comma):
    text = text.strip()
    if decimal_comma:
        text = text.replace(",", ".")
    value = float(text)
    if not np.isfinite(value):
        raise ValueError(text)
    return value


def read_csv(path):
    lines = _text(path).splitlines()
    body = [(i + 1, line.strip()) for i, line in enumerate(lines) if line.strip() and not line.strip().startswith("#")]
    if not body:
        raise DesignError(KEY, f"{path} holds no points")
    sample = " ".join(line for _, line in body[1:6] or body[:1])
    if ";" in sample:
        sep, decimal_comma = ";", True
    elif "," in sample:
        sep, decimal_comma = ",", False
    elif "\t" in sample:
        sep, decimal_comma = "\t", False
    else:
        sep, decimal_comma = None, False
    rows = []
    for k, (number, line) in enumerate(body):
        cells = [c for c in (line.split(sep) if sep else line.split()) if c.strip() != ""]
        try:
            values = [_number(c, decimal_comma) for c in cells]
        except ValueError:
            if k == 0:  # a header line
                continue
            raise DesignError(KEY, f"{path}, line {number}: {line[:60]!r} is not two numbers x{sep or ' '}y") \
                from None
        if len(values) != 2:
            raise DesignError(KEY, f"{path}, line {number}: {len(values)} values, expected 2 (x and y in mm)")
        rows.append(values)
    if not rows:
        raise DesignError(KEY, f"{path} holds no points")
    return rows


def read_dxf(path, tol):
    try:
        import ezdxf
        from ezdxf import path as dxf_path
    except ImportError:
        raise DesignError(KEY, "reading DXF needs ezdxf (Debian: apt-get install python3-ezdxf)") from None
    inputs.check_file(path, KEY, "dxf")
    with open(path, "rb") as fh:
        if fh.read(22).startswith(b"AutoCAD Binary DXF"):
            raise DesignError(KEY, f"{path} is a binary DXF: save it as an ASCII DXF (R12 or later)")
    try:
        doc = ezdxf.readfile(path)
    except (IOError, ezdxf.DXFError) as exc:
        raise DesignError(KEY, f"{path} is not a readable DXF file: {exc}") from None
    except Exception as exc:  # ezdxf's parser on a file that is not DXF at all
        raise DesignError(KEY, f"{path} is not a readable DXF file ({type(exc).__name__}: {exc})") from None
    pieces = []
    for entity in doc.modelspace():
        kind = entity.dxftype()
        if kind not in ("LINE", "ARC", "LWPOLYLINE", "POLYLINE", "SPLINE", "CIRCLE"):
            continue
        try:
            pts = np.array([(v.x, v.y) for v in dxf_path.make_path(entity).flattening(tol)], float)
        except Exception as exc:  # an entity ezdxf cannot convert
            raise DesignError(KEY, f"{path}: cannot read its {kind} entity ({exc})") from None
        if len(pts) >= 2:
            pieces.append(pts)
    if not pieces:
        raise DesignError(KEY, f"{path} has no LINE, ARC, LWPOLYLINE, POLYLINE or SPLINE in its model space")
    return chain(pieces, path).tolist()


def chain(pieces, path, gap=None):
    """One open polyline from pieces that meet end to end (in any order and sense).

    The piece ends are matched through a k-d tree (scipy's cKDTree): O(n log n) in the
    number of pieces, so a DXF of 10,000 LINEs chains in well under a second."""
    from scipy.spatial import cKDTree

    size = max(np.ptp(np.vstack(pieces), axis=0).max(), 1e-12)
    gap = gap or 1e-6 * size
    pieces = [p for p in pieces if np.ptp(p, axis=0).max() > gap] or pieces[:1]  # zero-length LINEs add nothing
    for p in pieces:
        if len(pieces) > 1 and np.hypot(*(p[-1] - p[0])) <= gap:
            raise DesignError(KEY, f"{path}: a closed curve (a CIRCLE or a closed polyline around "
                              f"({p[:, 0].mean():.6g}, {p[:, 1].mean():.6g})) is not part of an open tooth outline: "
                              "delete it")
    n = len(pieces)
    ends = np.array([end for p in pieces for end in (p[0], p[-1])])  # end 2i: start of i, 2i + 1: its end
    tree = cKDTree(ends)
    touching = [[j for j in tree.query_ball_point(e, gap) if j // 2 != k // 2] for k, e in enumerate(ends)]
    loose = [k for k in range(2 * n) if not touching[k]]
    if n > 1 and len(loose) != 2:
        raise DesignError(KEY, f"{path}: its {n} curves do not join into one open outline "
                          f"({len(loose)} loose ends; they must meet end to end within {gap:.2g} mm)")
    first = loose[0] if loose else 0
    out, used, end = [], set(), first
    while True:
        i = end // 2
        used.add(i)
        seq = pieces[i] if end % 2 == 0 else pieces[i][::-1]
        out.append(seq if not out else seq[1:])
        tail = end ^ 1  # the other end of this piece
        nxt = [j for j in touching[tail] if j // 2 not in used]
        if not nxt:
            break
        end = nxt[0]
    if len(used) < n:
        tail = out[-1][-1]
        raise DesignError(KEY, f"{path}: its curves do not join into one open outline "
                          f"(a gap after ({tail[0]:.6g}, {tail[1]:.6g}); {n - len(used)} curves are not on the chain: "
                          "a stray entity, a closed CIRCLE, or a branch)")
    return np.vstack(out)


def load_points(path, tol):
    """The points of an outline file (see the module docstring)."""
    if not isinstance(path, str) or not path:
        raise DesignError(KEY, "must be the path of a .csv, .json or .dxf file")
    ext = os.path.splitext(path)[1].lower()  # each reader checks the file first (core.inputs)
    try:
        if ext == ".json":
            return read_json(path)
        if ext == ".dxf":
            return read_dxf(path, tol)
        return read_csv(path)
    except OSError as exc:
        raise DesignError(KEY, f"cannot read {path}: {exc.strerror}") from None
