"""The design-key table of docs/design-file.md, from the parameter tables (one source):
``/usr/bin/python3 tools/design_table.py`` prints it, ``--write`` puts it into
docs/design-file.md between its two markers (tests/core/test_docs.py fails when the
file and the tables differ)."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from freecad_harmonic.core.design import PARAMS  # noqa: E402
from freecad_harmonic.core.teeth import FORMS  # noqa: E402

UNITS = {"m": "x m", "h": "x h", "Z_F": "x Z_F"}
DOC = os.path.join(ROOT, "docs", "design-file.md")
BEGIN = "<!-- the design-key table: written by tools/design_table.py --write -->"
END = "<!-- end of the design-key table -->"
CUSTOM = [
    "| `tooth.points` (custom) | | mm | ordered points of the flexspline tooth in the pitch frame (origin on "
    "the flexspline pitch circle r_F = m Z_F / 2, +y along the tooth axis; the engine lifts them by e onto "
    "the neutral layer), from one side to the other; at least 3, finite, a simple curve (no crossing, "
    "touching or overlap); repeated points are merged; root lands past half a pitch are trimmed at "
    "+-180/Z_F with a warning |",
    "| `tooth.file` (custom) | | | the same points from a `.json`, `.csv` or `.dxf` file (DXF: LINE, ARC, "
    "CIRCLE arcs, LWPOLYLINE, POLYLINE and SPLINE entities chained end to end through a k-d tree, in any "
    "order and sense, zero-length LINEs dropped; $INSUNITS inches are converted to mm). An outline of more "
    "than 2000 points runs simplified within 2.5e-5 m (Douglas-Peucker; 5 nm at m 0.2, a tenth of the "
    "penetration limit) and the outline as given is then held exactly against the final curves: report.json "
    "`given_outline` (a 10,000-LINE DXF: 4.7 s for the whole `envelope`, was 60 s) |",
]


def row(label, p):
    """One table row; ``label`` is the key cell's markdown."""
    default = f"{p.default:g}" if isinstance(p.default, (int, float)) else p.default
    return f"| {label} | {default} | {UNITS.get(p.unit, p.unit)} | {p.doc}; {p.range_text()} |"


def table():
    """The table's markdown lines."""
    lines = ["| key | default | unit | meaning and allowed range |", "|---|---|---|---|"]
    lines += [row(f"`{p.key}`", p) for p in PARAMS]
    lines += [row(f"`tooth.{p.key}` ({form})", p) for form, module in FORMS.items() for p in module.PARAMS]
    return lines + CUSTOM


def written(path=DOC):
    """The table as the document holds it (the lines between the markers)."""
    text = open(path, encoding="utf-8").read().split("\n")
    return text[text.index(BEGIN) + 1:text.index(END)]


def write(path=DOC):
    text = open(path, encoding="utf-8").read().split("\n")
    new = text[:text.index(BEGIN) + 1] + table() + text[text.index(END):]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(new))


if __name__ == "__main__":
    if "--write" in sys.argv[1:]:
        write()
    else:
        print("\n".join(table()))
