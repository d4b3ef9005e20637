"""The drive's exports by file type, for the GUI's Export command and for scripts (no
Qt): the bore profile as DXF, SVG or CSV, the circular spline as STEP or STL (the
STL's chord tolerance is the drive's StlTolerance: 0 is m / 50, see
cad.headless.check_stl_tolerance).

A name without an extension takes the one of the type chosen in the file dialog
(:func:`with_extension`); an unknown type is one line (DesignError "export") naming
the types there are.
"""
import os

from ..core.errors import DesignError
from ..report import profile_export
from . import schema

#: extension -> (file-dialog filter, what is written, default file name)
FORMATS = {
    ".step": ("STEP (*.step *.stp)", "the circular spline", "circular_spline.step"),
    ".stl": ("STL (*.stl)", "the circular spline", "circular_spline.stl"),
    ".dxf": ("DXF (*.dxf)", "the bore profile", "bore.dxf"),
    ".svg": ("SVG (*.svg)", "the bore profile", "bore.svg"),
    ".csv": ("CSV (*.csv)", "the bore profile", "bore.csv"),
}
ALIASES = {".stp": ".step"}


def filters():
    """The file dialog's filter string (';;'-separated), in FORMATS order."""
    return ";;".join(f"{label}: {what}" for label, what, _ in FORMATS.values())


def extension_of(selected_filter):
    """The extension of a filter of :func:`filters` (its first pattern), or None."""
    for ext, (label, what, _) in FORMATS.items():
        if selected_filter in (label, f"{label}: {what}"):
            return ext
    return None


def with_extension(path, selected_filter=""):
    """``path`` with the chosen filter's extension when it has none of the known ones."""
    ext = os.path.splitext(path)[1].lower()
    if ext in FORMATS or ext in ALIASES:
        return path
    chosen = extension_of(selected_filter)
    return path + chosen if chosen else path


def default_name(selected_filter):
    """The file name a dialog on ``selected_filter`` proposes."""
    ext = extension_of(selected_filter) or ".step"
    return FORMATS[ext][2]


def export(obj, path):
    """Write the drive ``obj`` to ``path`` by its extension; returns the path."""
    from .headless import check_stl_tolerance, export_stl

    ext = os.path.splitext(path)[1].lower()
    ext = ALIASES.get(ext, ext)
    if ext not in FORMATS:
        raise DesignError("export", f"{os.path.basename(path)!r} has no known file type: use "
                          + ", ".join(FORMATS) + " (" + ", ".join(sorted({w for _, w, _ in FORMATS.values()})) + ")")
    result = obj.Proxy.result(obj)
    d = result.design
    if ext == ".stl":  # the drive's own setting, checked before anything is written
        chord = check_stl_tolerance(schema.value(obj, "StlTolerance") if hasattr(obj, "StlTolerance") else 0.0,
                                    d.module, "StlTolerance")
    if ext == ".dxf":  # the exact tooth-space curves
        profile_export.write_dxf(path, result.pieces, d.z_circular, obj.Shape.BoundBox.XMax)
    elif ext in (".svg", ".csv"):  # the bore as points
        bore = profile_export.bore_points(result.profile, d.z_circular)
        if ext == ".svg":
            profile_export.write_svg(path, bore, obj.Shape.BoundBox.XMax)
        else:
            profile_export.write_csv(path, bore)
    elif ext == ".step":
        obj.Shape.exportStep(path)
    else:
        export_stl(obj.Shape, path, d.module, chord)
    return path
