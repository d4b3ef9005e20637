"""TechDraw pages of the circular spline and the flexspline (FreeCAD 0.20 and 1.0).

On the project's A3 sheet (resources/templates, title block filled), each page holds:
- the axial view of the part's toothed end (one face) with its outer diameter
  dimensioned, its hidden lines removed as each FreeCAD is fastest at
  (:func:`front_coarse`): polygonal on 0.20 and in 1.0's GUI, exact in 1.0 headless;
- a detail of the toothed profile around the tooth on +Y, with exact HLR, at a scale
  that shows three pitches;
- the gear data table, a spreadsheet whose cells are expressions of the drive's
  properties (module, tooth counts, omega*, the tooth form's parameters, the pins
  dimension and gauge pin, the profile tolerance, the fit's deviation and clearance):
  an edit of the drive updates the table and the views on the next recompute. The
  tooth form's and the wave generator's names and the list of the form's parameters
  are written when the page is made (``make_drawings`` again after a form change).

The views show ``DrawingOutline`` children that rebuild from the drive: the part as
made (the flexspline round, the wave generator out), its toothed end as one face
(no sector seams), and the edges of that face near +Y for the detail. Scales are the
preferred drawing scales (ISO 5455: 1, 2, 5 x 10^k and their reductions).
"""
import collections
import datetime
import math
import os

import FreeCAD as App
import Part
import TechDraw

from ..core.version import VERSION
from . import shapes
from .schema import design_properties
from .persistence import Stateless

#: the sheet: the project's own A3 template (the same on FreeCAD 0.20 and 1.0, whose
#: templates differ in names and fields), its size (mm)
TEMPLATE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                        "resources", "templates", "A3_Landscape_harmonic.svg")
SHEET = (420.0, 297.0)
#: boxes (centre x, centre y, width, height; mm on the sheet) of the views and the table
FRONT_BOX = (100.0, 205.0, 130.0, 130.0)
DETAIL_BOX = (300.0, 195.0, 110.0, 110.0)
TABLE_AT = (97.0, 72.0)
#: the table's column widths and row height (spreadsheet pixels: 96 per inch on the
#: sheet) and its text height (mm)
TABLE_COLUMNS = (250, 175)
TABLE_ROW = 17
TABLE_TEXT = 9.0
#: the detail's caption text height (mm)
CAPTION_TEXT = 5.0
#: pitches across the detail view's circle
DETAIL_PITCHES = 3.0


def front_coarse():
    """Whether the front views remove hidden lines polygonally (CoarseView): on FreeCAD
    0.20, and in 1.0's GUI; exact in 1.0 without the GUI. Measured on the default drive
    with its flexspline (docs/BENCHMARKS.md, session 23): make_drawings / reopening the
    saved file took 10.1 / 3.4 s polygonal against 22.0 / 15.9 s exact on 0.20, and 34.2
    / 26.7 s polygonal against 10.3 / 0.7 s exact on 1.0 headless, whose views turn each
    of the 4,309 and 6,800 polygon segments into an edge of their own and draw them again
    on every restore (exact: the outlines' 203 and 400 curves). In 1.0's GUI, exact front
    views beside the exact details made TechDraw's view providers raise "basic_string:
    construction from null" into Qt once in four sessions (FreeCAD issue 10130's
    message), so the GUI keeps the polygonal ones."""
    return int(App.Version()[0]) < 1 or bool(getattr(App, "GuiUp", False))


def nice_scale(size, space):
    """The largest preferred scale (1, 2, 5 x 10^k) at which ``size`` fits ``space``."""
    if size <= 0:
        return 1.0
    k = math.floor(math.log10(space / size))  # 10^k fits (k + 1 too, for log10's rounding)
    scales = (m * 10.0 ** e for e in (k - 1, k, k + 1) for m in (1.0, 2.0, 5.0))
    return max((s for s in scales if size * s <= space * (1 + 1e-12)), default=10.0 ** (k - 1))


def scale_text(scale):
    """'5:1' or '1:2'."""
    return f"{scale:g}:1" if scale >= 1 else f"1:{1 / scale:g}"


#: the parts a page can show
PARTS = ("circular spline", "flexspline")


def part_solid(drive, part):
    """The part as made, in its own frame: the circular spline as built, the
    flexspline round (the wave generator out)."""
    if part == "circular spline":
        shape = drive.Shape.copy()
        shape.Placement = App.Placement()
        return shape
    shape, _ = drive.Proxy.flexspline_shape(drive, drive.Proxy.result(drive), volume=False)
    return shape


def end_outline(solid):
    """The toothed end of a solid as one planar face (its outer and inner wires): of
    the planar end faces at the lower and the upper end, those with more edges (a
    cup's or hat's tooth end), their sector seams (edges two of them share) left out."""
    box = solid.BoundBox
    best = []
    for z in (box.ZMin, box.ZMax):
        all_edges = [edge for face in shapes.faces_at(solid, z) for edge in face.Edges]
        count = collections.Counter(edge.hashCode() for edge in all_edges)
        edges = [edge for edge in all_edges if count[edge.hashCode()] == 1]  # a seam is shared by two
        if len(edges) > len(best):
            best = edges
    # the largest wire outside, counter-clockwise, the others holes, clockwise: a face on
    # the plane made directly from the valid solid's own edges (FreeCAD 1.0's face makers
    # take 30 s on a flexspline's toothed wire, this 2 s; and no isValid: OCC's check of
    # that face alone takes 37 s on 0.20; the tests hold its area to the solid's volume)
    wires = sorted((Part.Wire(group) for group in Part.sortEdges(best)), key=lambda w: -w.BoundBox.DiagonalLength)
    oriented = []
    for k, wire in enumerate(wires):
        wire = wire.copy()
        if shapes.counter_clockwise(wire) != (k == 0):
            wire.reverse()
        oriented.append(wire)
    z = oriented[0].BoundBox.ZMin
    face = Part.Face(Part.Plane(App.Vector(0, 0, z), App.Vector(0, 0, 1)), oriented)
    face.translate(App.Vector(0, 0, -z))
    return face


def detail_anchor(design, part):
    """The detail's centre (mm; the tooth space or tooth on +Y) and radius (half of
    DETAIL_PITCHES pitches)."""
    radius = design.r_g if part == "circular spline" else design.r_f
    return App.Vector(0.0, radius, 0.0), DETAIL_PITCHES * math.pi * design.module / 2


def near(edges, centre, radius):
    """The edges within ``radius`` of ``centre`` (a box round them that misses the
    circle about centre rules an edge out cheaply; the distance decides: a whole outer
    circle's box holds every centre)."""
    point = Part.Vertex(centre)
    reach = App.BoundBox(centre.x - radius, centre.y - radius, centre.z - radius,
                         centre.x + radius, centre.y + radius, centre.z + radius)
    return [e for e in edges if e.BoundBox.intersect(reach) and e.distToShape(point)[0] <= radius]


class DrawingOutline(Stateless):
    """Proxy of the outline a drawing view shows: the toothed end of a part as made
    (one face), or with Base set, the edges of Base near the tooth on +Y (the detail).
    Never rename: files store this class path."""

    def __init__(self, obj, drive, part, base=None):
        obj.addProperty("App::PropertyLink", "Drive", "Drawing", "the Harmonic Drive the part is built from")
        obj.addProperty("App::PropertyEnumeration", "Part", "Drawing", "the part drawn")
        obj.addProperty("App::PropertyLink", "Base", "Drawing", "the whole outline a detail is taken from")
        obj.addProperty("App::PropertyLength", "Length", "Drawing", "the part's length along its axis")
        obj.setEditorMode("Length", 1)
        obj.Part = list(PARTS)
        obj.Part = part
        obj.Drive = drive
        obj.Base = base
        obj.Proxy = self

    def execute(self, obj):
        drive = obj.Drive
        if drive is None or not hasattr(drive, "Proxy") or drive.Shape.isNull():
            return
        self.build(obj)

    @staticmethod
    def build(obj):
        """Give the outline its shape (and Length) from the drive."""
        drive = obj.Drive
        if obj.Base is None:
            solid = part_solid(drive, obj.Part)
            obj.Length = solid.BoundBox.ZLength
            obj.Shape = end_outline(solid)
            return
        centre, radius = detail_anchor(drive.Proxy.result(drive).design, obj.Part)
        obj.Shape = Part.Compound(near(obj.Base.Shape.Edges, centre, radius))


def _num(prop, digits, unit=None, suffix=None):
    """A cell expression: the property rounded to ``digits`` decimals, followed by its
    unit (a quantity's ``unit`` divides it first: 'mm', 'um', 'deg')."""
    ref = f"{prop} / 1{unit}" if unit else prop
    text = f"str(round({ref} * 1e{digits}) / 1e{digits})"
    shown = suffix if suffix is not None else {"um": "µm", "deg": "°"}.get(unit, unit)
    return f"={text} + << {shown}>>" if shown else f"={text}"


#: a tooth parameter's unit (core.params) as the cell shows it: (divisor unit, suffix)
PARAM_UNITS = {"mm": ("mm", "mm"), "deg": ("deg", "°"), "m": (None, "x module"), "1": (None, "")}


def _form_rows(drive):
    """(label, expression) of the tooth form's parameters (the form chosen now)."""
    rows = []
    for name, param, _, path in design_properties():
        if path[0] == "tooth" and path[1] == drive.ToothForm:
            unit, suffix = PARAM_UNITS.get(param.unit, (None, param.unit))
            rows.append((f"  {param.key}", _num(f"{drive.Name}.{name}", 4, unit, suffix)))
    return rows


def gear_rows(drive, part, outline):
    """The gear data table of ``part`` (PARTS; ``outline`` its DrawingOutline): (label, cell)."""
    n = drive.Name
    size = [("Outer diameter" if part == "circular spline" else "Tip diameter (as made)",
             _num(f"{outline.Name}.Shape.BoundBox.XLength", 3, None, "mm")),
            ("Length along the axis", _num(f"{outline.Name}.Length", 3, "mm"))]
    form = drive.ToothForm
    rows = [("Module m", _num(f"{n}.Module", 4, "mm"))]
    if part == "circular spline":
        rows += [("Teeth Z_R", f"={n}.ZCircular"), ("Mating flexspline teeth Z_F", f"={n}.ZFlex")] + size
    else:
        rows += [("Teeth Z_F", f"={n}.ZFlex"), ("Mating circular spline teeth Z_R", f"={n}.ZCircular")] + size
    rows += [("Wave generator", f"'{drive.WaveGenerator}"), ("  omega*", _num(f"{n}.OmegaStar", 4)),
             ("Flexspline tooth form", f"'{form}")]
    rows += _form_rows(drive)
    if part == "circular spline":
        rows += [("Dimension between 2 pins", _num(f"{n}.GaugePinsCircularSpline", 4, "mm")),
                 ("  pin diameter", _num(f"{n}.GaugePinDiameterCircularSpline", 3, "mm"))]
    else:
        rows += [("Dimension over 2 pins (as made)", _num(f"{n}.GaugePinsFlexspline", 4, "mm")),
                 ("  pin diameter", _num(f"{n}.GaugePinDiameterFlexspline", 3, "mm"))]
    rows += [("Profile tolerance", _num(f"{n}.ProfileToleranceApplied", 2, "um")),
             ("  ISO 1328-1 grade (when 0 is given)", f"={n}.AccuracyGrade")]
    if part == "circular spline":
        rows += [("Profile", "'conjugate envelope of the flexspline tooth"),
                 ("  fitted B-spline, largest deviation", _num(f"{n}.FitDeviation", 3, "um")),
                 ("  smallest clearance, any wave-generator angle", _num(f"{n}.MinClearance", 3, "um"))]
    else:
        rows += [("Profile", f"'{form} tooth as designed")]
    rows += [("Source", f"'freecad-harmonic {VERSION}")]
    return rows


def _sheet(doc, name, rows):
    sheet = doc.addObject("Spreadsheet::Sheet", name)
    for i, (label, cell) in enumerate(rows, start=1):
        sheet.set(f"A{i}", f"'{label}" if not label.startswith("'") else label)
        sheet.set(f"B{i}", cell)
    sheet.setColumnWidth("A", TABLE_COLUMNS[0])
    sheet.setColumnWidth("B", TABLE_COLUMNS[1])
    for i in range(1, len(rows) + 1):
        sheet.setRowHeight(str(i), TABLE_ROW)
    return sheet


def _template(doc, name, title, part_number, scale, note):
    template = doc.addObject("TechDraw::DrawSVGTemplate", name)
    template.Template = TEMPLATE
    values = {"TITLE": title, "NOTE": note, "PART_NUMBER": part_number, "SCALE": scale_text(scale), "SIZE": "A3",
              "SHEET": "1 / 1", "AUTHOR": f"freecad-harmonic {VERSION}",
              "DATE": datetime.date.today().strftime("%d/%m/%Y")}
    template.EditableTexts = {key: values.get(key, text) for key, text in dict(template.EditableTexts).items()}
    return template


def _view(doc, page, name, source, direction, scale, at, coarse=True):
    view = doc.addObject("TechDraw::DrawViewPart", name)
    page.addView(view)
    view.Source = [source]
    view.Direction = direction
    view.CoarseView = coarse
    view.ScaleType = "Custom"
    view.Scale = scale
    view.X, view.Y = at
    return view


def _outline(doc, name, drive, part, base=None):
    obj = doc.addObject("Part::FeaturePython", name)
    DrawingOutline(obj, drive, part, base)
    obj.Label = f"{drive.Label}_{name}"
    obj.Visibility = False
    DrawingOutline.build(obj)  # now (the page's scale needs it), and not again in this recompute
    obj.purgeTouched()
    return obj


def make_page(drive, part):
    """One page (see the module) for ``part`` (PARTS); returns the page."""
    doc = drive.Document
    d = drive.Proxy.result(drive).design
    key = "CircularSpline" if part == "circular spline" else "Flexspline"
    teeth = d.z_circular if part == "circular spline" else d.z_flex
    outline = _outline(doc, f"{key}Outline", drive, part)
    detail = _outline(doc, f"{key}ProfileOutline", drive, part, outline)
    box = outline.Shape.BoundBox
    scale = nice_scale(max(box.XLength, box.YLength), min(FRONT_BOX[2], FRONT_BOX[3]))
    page = doc.addObject("TechDraw::DrawPage", f"{key}Drawing")
    page.Label = f"{drive.Label} {part} drawing"
    page.addProperty("App::PropertyString", "HarmonicDrive", "Drawing", "the Harmonic Drive this page draws")
    page.HarmonicDrive = drive.Name
    page.setEditorMode("HarmonicDrive", 1)
    note = (f"{d.tooth['form']} tooth, {d.wave_generator} wave generator, ratio {d.ratio:g}; "
            f"gear data in the table")
    page.Template = _template(doc, f"{key}Template", f"{part.capitalize()}, Z = {teeth}, m = {d.module:g} mm",
                              f"{drive.Label}-{'CS' if part == 'circular spline' else 'FS'}-{teeth}", scale, note)
    front = _view(doc, page, f"{key}Front", outline, App.Vector(0, 0, 1), scale, FRONT_BOX[:2], coarse=front_coarse())
    front.recompute()
    TechDraw.makeExtentDim(front, [], 0)  # the outer (or tip) diameter, across the whole view
    _, radius = detail_anchor(d, part)
    profile = _view(doc, page, f"{key}Profile", detail, App.Vector(0, 0, 1), nice_scale(2 * radius, DETAIL_BOX[2]),
                    DETAIL_BOX[:2], coarse=False)
    caption = doc.addObject("TechDraw::DrawViewAnnotation", f"{key}ProfileCaption")
    page.addView(caption)
    caption.Text = [f"Tooth profile at +Y, {scale_text(profile.Scale)}"]
    caption.TextSize = CAPTION_TEXT
    box = detail.Shape.BoundBox  # above the teeth drawn, whatever their height
    caption.X, caption.Y = DETAIL_BOX[0], DETAIL_BOX[1] + (box.YMax - box.Center.y) * profile.Scale + 10
    table = doc.addObject("TechDraw::DrawViewSpreadsheet", f"{key}Data")
    page.addView(table)
    rows = gear_rows(drive, part, outline)
    table.Source = _sheet(doc, f"{key}GearData", rows)
    table.CellEnd = f"B{len(rows)}"
    table.TextSize = TABLE_TEXT
    table.X, table.Y = TABLE_AT
    return page


def _remove_pages(drive):
    """Remove the drive's pages made before, with their views, template, table and
    outlines, in this order: dimensions, views, the page, its template, then what the
    views showed, details before the outlines they hang off (FreeCAD 1.0 crashes when
    a page goes before its views)."""
    doc = drive.Document
    for page in doc.findObjects("TechDraw::DrawPage"):
        if getattr(page, "HarmonicDrive", None) != drive.Name:
            continue
        views = sorted(page.Views, key=lambda v: not v.isDerivedFrom("TechDraw::DrawViewDimension"))
        shown = []
        for view in views:
            source = getattr(view, "Source", None)
            for obj in source if isinstance(source, list) else [source]:
                obj = obj[0] if isinstance(obj, tuple) else obj  # a dimension's (object, subelements)
                if obj is not None and obj.TypeId in ("Spreadsheet::Sheet", "Part::FeaturePython") \
                        and getattr(obj, "Drive", drive) == drive and obj not in shown:
                    shown.append(obj)
        shown += [o for o in doc.Objects if hasattr(o, "Drive") and getattr(o, "Base", None) in shown
                  and o not in shown]
        shown.sort(key=lambda o: getattr(o, "Base", None) is None)  # details first
        names = [v.Name for v in views] + [page.Name] + ([page.Template.Name] if page.Template else []) \
            + [o.Name for o in shown]
        for name in names:
            if doc.getObject(name) is not None:
                doc.removeObject(name)


def make_drawings(drive):
    """The drive's drawing pages: the circular spline, and the flexspline (those made
    before are replaced: in the GUI, close their windows first, as the Drawings command
    does, since FreeCAD 1.0 crashes when an open page is deleted); recomputed and their
    views drawn. Returns the pages."""
    _remove_pages(drive)
    pages = [make_page(drive, "circular spline"), make_page(drive, "flexspline")]
    drive.Document.recompute()
    wait_for_views(pages)
    return pages


#: how long (s) wait_for_views waits for TechDraw's hidden-line threads
HLR_WAIT = 300.0


def wait_for_views(pages, timeout=HLR_WAIT):
    """Let TechDraw finish its views. FreeCAD 1.0 runs exact hidden-line removal in a
    thread whose result is attached by a Qt signal, so without an event loop (headless)
    a view stays empty: a Qt core application is made when there is none, and events
    are processed until every part view has edges or ``timeout`` s have passed."""
    import locale
    import time

    try:
        from PySide import QtCore
    except ImportError:
        from PySide2 import QtCore
    app = QtCore.QCoreApplication.instance()
    if app is None:  # Qt's start sets the C locale: the process's own is given back (text files stay UTF-8)
        saved = locale.setlocale(locale.LC_ALL)
        app = QtCore.QCoreApplication([])
        locale.setlocale(locale.LC_ALL, saved)
    views = [v for page in pages for v in page.Views if v.isDerivedFrom("TechDraw::DrawViewPart")]
    end = time.monotonic() + timeout
    while any(not v.getVisibleEdges() for v in views) and time.monotonic() < end:
        app.processEvents()
        time.sleep(0.01)


def page_problem(page):
    """What is wrong with a page after its recompute (a view without visible edges, a
    table without its text), or None."""
    wait_for_views([page])
    for view in page.Views:
        if view.isDerivedFrom("TechDraw::DrawViewPart") and not view.getVisibleEdges():
            return f"{view.Label}: no visible edges"
        if view.isDerivedFrom("TechDraw::DrawViewSpreadsheet") and "<text" not in view.Symbol:
            return f"{view.Label}: an empty table"
    return None
