"""``python3 -m freecad_harmonic build``: the drive as a FreeCAD document and STEP/STL.

Writes DIR/drive.FCStd, DIR/circular_spline.step, DIR/flexspline.step and
DIR/wave_generator.step when asked (and .stl of each with --stl, a closed mesh per
file: the wave generator's parts as wave_generator_cam.stl and _bearing.stl, or
_roller_1.stl ..., _disc_1.stl ...; a pancake drive also DIR/dynamic_spline.step), the bore as
bore.dxf (SPLINE and ARC entities), bore_edm.dxf (ARC and LINE entities within
--edm-tolerance), bore.svg, bore.csv (and bore_polyline.dxf with --dxf-polyline), plus the engine's outputs and pictures (envelope.csv, profile.csv,
report.json, envelope.png, fit_deviation.png, and sections.png for a cup or hat with
sections). The design JSON is the
one ``envelope`` reads, plus the CAD-only keys ``face_width`` and
``outer_diameter`` (mm; 0 = automatic).
"""
import os

from ..core import bodydims, interrupts, rims
from ..core.errors import DesignError
from ..core.flexspline import output_turn
from ..core.params import module_share
from . import freecad_path

#: CAD-only keys of the design file: the circular spline's outer diameter and the
#: cup and hat dimensions (flexbody.PROPORTIONS), mm (bolts: a count); 0 = automatic
CAD_KEYS = ("outer_diameter",) + tuple(bodydims.PROPORTIONS)


def build(data, cad=None, out="out", inputs=(), stl=False, flexspline=False, wave_generator_body=False,
          dxf_polyline=False, check_interference=False, make_assembly=False, drawings=False, edm_tolerance=0.0,
          stl_tolerance=0.0):
    """Build the drive of a design dict (the JSON contract) and write its files into
    ``out`` (atomically: a failed build leaves an existing folder as it was).
    ``cad`` holds the CAD-only keys (CAD_KEYS); ``inputs``: the files read (never
    replaced, see report.outputs). ``drawings``: the TechDraw pages of the circular
    spline and the flexspline in drive.FCStd (cad.drawings); ``edm_tolerance``: of
    bore_edm.dxf's arcs (mm, 0: m / 200); ``stl_tolerance``: the STL files' chord
    tolerance (mm, 0: m / 50). Returns the paths written."""
    from ..core import Design, arcs
    from ..report import files, outputs, profile_export

    cad = cad or {}
    design = Design.from_dict(data)  # bad input fails here, before FreeCAD starts
    bodydims.check(design, **{k: v for k, v in cad.items() if k in bodydims.PROPORTIONS})
    bodydims.check_given({k: v for k, v in cad.items() if k not in bodydims.PROPORTIONS})
    arcs.check_tolerance(edm_tolerance, design.module)
    chord = check_stl_tolerance(stl_tolerance, design.module)
    outer = cad.get("outer_diameter") or 0.0
    if outer and outer <= 2 * design.r_g:
        raise DesignError("outer_diameter", f"{outer:g} mm: allowed above the circular spline's pitch diameter "
                          f"{2 * design.r_g:g} mm and clear of its tooth space (0: the default "
                          f"{rims.outer_diameter(design):.4g} mm)")
    staging = outputs.Staging(out, list(inputs) + [data.get("tooth", {}).get("file")])
    App = freecad_path.ensure()
    from . import bodies
    from .feature import make_harmonic_drive
    from .schema import properties_from_design

    doc = App.newDocument("HarmonicDrive")
    try:
        props = properties_from_design(data, cad)
        props["ShowFlexspline"] = bool(flexspline)
        props["ShowWaveGenerator"] = bool(wave_generator_body)
        props["CheckInterference"] = bool(check_interference)
        obj = make_harmonic_drive(doc, **props)
        interrupts.check()  # a signal FreeCAD's recompute swallowed
        if not obj.Status.startswith("ok") or obj.Shape.isNull():
            raise _status_error(obj.Status)
        result = obj.Proxy.result(obj)
        asm = None
        if make_assembly:
            from . import assembly
            asm = assembly.make_assembly(obj)
            flexspline = wave_generator_body = True
        parts = [("circular_spline", obj)]
        if result.design.drive == "pancake":  # the dynamic spline beside it
            parts.append(("dynamic_spline", doc.getObject(obj.DynamicSplineBody)))
        for flag, prop, name in ((flexspline, "FlexsplineBody", "flexspline"),
                                 (wave_generator_body, "WaveGeneratorBody", "wave_generator")):
            if flag:
                parts.append((name, doc.getObject(getattr(obj, prop)) if getattr(obj, prop) else None))
        for name, body in parts:  # the wave generator is a cam and its bearing, or rollers
            check_solid(name, body, None if name == "wave_generator" else 1)
        if drawings:
            from . import drawings as pages
            for page in pages.make_drawings(obj):
                problem = pages.page_problem(page)
                if problem:
                    raise DesignError("drawings", f"{page.Label}: {problem}; nothing was written")
        interrupts.check()
        with staging as tmp:
            fcstd = os.path.join(tmp, "drive.FCStd")
            doc.saveAs(fcstd)
            written = [fcstd]
            for name, body in parts:
                step = os.path.join(tmp, f"{name}.step")
                body.Shape.exportStep(step)
                written.append(step)
                if stl:  # one closed mesh per file: a wave generator's parts each in their own
                    solids = body.Shape.Solids
                    names = [name] if len(solids) == 1 else \
                        [f"{name}_{part}" for part in bodies.wave_generator_parts(result.design, len(solids))]
                    for part, solid in zip(names, solids):
                        path = os.path.join(tmp, f"{part}.stl")
                        export_stl(solid if len(solids) > 1 else body.Shape, path, result.design.module, chord)
                        written.append(path)
            written += list(files.write_envelope_outputs(result, tmp).values())
            from ..report import plots
            plots.envelope_figures(result, tmp)
            written += [os.path.join(tmp, n) for n in ("envelope.png", "fit_deviation.png", "sections.png")
                        if os.path.exists(os.path.join(tmp, n))]
            written += list(profile_export.export(result, tmp, obj.Shape.BoundBox.XMax, dxf_polyline,
                                                        edm_tolerance).values())
            if asm is not None:
                written.append(assembly.export_step(asm, os.path.join(tmp, "assembly.step")))
        print(f"circular spline: {len(obj.Shape.Faces)} faces, volume {obj.CircularSplineVolume.Value:.3f} mm^3, "
              f"valid {obj.Shape.isValid()}")
        if flexspline:
            fs = doc.getObject(obj.FlexsplineBody).Shape
            print(f"flexspline ({result.design.body_type}): {len(fs.Faces)} faces, volume "
                  f"{obj.FlexsplineVolume.Value:.3f} mm^3, valid {fs.isValid()}")
        if check_interference:
            print(f"interference of the solids: {obj.InterferenceAt}")
        if asm is not None:
            kind = "Assembly with joints" if asm.TypeId.startswith("Assembly") else "App::Part (no joints: FreeCAD 0.20)"
            print(f"assembly: {kind}; the flexspline turns -(Z_R - Z_F)/Z_F = "
                  f"{-output_turn(result.design, 1.0):.6g} x the "
                  f"wave generator's turn")
        print("wrote " + ", ".join(os.path.basename(p) for p in written) + f" in {staging.out}")
    finally:
        App.closeDocument(doc.Name)
    return [os.path.join(staging.out, os.path.basename(p)) for p in written]


def _status_error(status):
    """The DesignError of a drive's Status ("error: parameter: message")."""
    text = status[len("error: "):] if status.startswith("error: ") else status
    parameter, _, message = text.partition(": ")
    if not message:
        return DesignError("design", text or "the drive did not recompute (no reason given)")
    return DesignError(parameter, message)


def check_solid(name, body, count=1):
    """Refuse (one line, before anything is written) a body that is missing or whose
    shape is not ``count`` valid solids of positive volume (None: any number)."""
    from .shapes import solid_problem

    problem = solid_problem(body.Shape if body is not None else None, count)
    if problem:
        raise DesignError(name, f"{problem}; nothing was written")


#: STL chord tolerance, in multiples of the module (0.02 mm at m = 1, 4 µm at m = 0.2):
#: far below a printer's resolution
STL_TOLERANCE = 0.02
#: the chord tolerance a user may ask for, in multiples of the module (4 to 20 µm at
#: m = 0.2): the meshes are checked closed and free of self-intersections there; finer,
#: the prism mesher's caps cross themselves (measured at m / 100 on the default
#: flexspline and at m / 200 on the circular spline), coarser the teeth lose their shape
STL_RANGE = (STL_TOLERANCE, 0.1)


def check_stl_tolerance(tol, module, name="stl_tolerance"):
    """The STL chord tolerance (mm): ``tol``, or STL_TOLERANCE m when it is 0; one
    line naming the range otherwise (``name``: the setting it names, the command
    line's key or the drive's StlTolerance)."""
    return module_share(name, tol, module, 1 / STL_TOLERANCE, *STL_RANGE)


def export_stl(shape, path, module, tolerance=0.0):
    """STL of ``shape`` within a chord tolerance of ``tolerance`` mm (0: STL_TOLERANCE m,
    see :func:`check_stl_tolerance`). A prism along Z (the
    circular spline, a ring flexspline, a wave generator's parts) is meshed from its
    section: each bottom face's wires discretised to the tolerance and joined into
    polygons with their holes (shapely); the two caps are OCC's triangulation of those
    polygons and the walls two triangles per polygon edge (OCC's mesher of the
    extruded polygon takes 14 s on the default flexspline's 23,000 wall faces, this
    7 s, most of it the caps; its circular spline 0.5 s), so that the mesh has a
    vertex where the tolerance needs one and not at every knot of the fitted B-splines
    (the circular spline at m = 1: 81 MB by OCC's mesher of the solid, 0.27 MB this way).
    Other solids (a cup or hat) go to OCC's mesher."""
    import MeshPart

    tol = check_stl_tolerance(tolerance, module)
    mesh = _prism_mesh(shape, tol)
    if mesh is None:
        mesh = MeshPart.meshFromShape(Shape=shape, LinearDeflection=tol, AngularDeflection=0.35, Relative=False)
    mesh.write(path)
    return mesh


def _prism_mesh(shape, tol):
    """The closed mesh of ``shape`` as prisms over its polygonal section (within ``tol``
    mm), or None when it is not a prism along Z (a face neither flat across Z nor upright)."""
    import FreeCAD as App
    import Mesh
    import MeshPart
    import Part
    from shapely.geometry import Polygon
    from shapely.geometry.polygon import orient
    from shapely.ops import unary_union

    triangles = []
    for solid in shape.Solids:
        box = solid.BoundBox
        z0, z1 = box.ZMin, box.ZMax
        polygons = []
        for face in solid.Faces:
            normal = face.normalAt(*face.ParameterRange[::2])
            flat = isinstance(face.Surface, Part.Plane) and abs(abs(normal.z) - 1) < 1e-9
            if flat and abs(face.BoundBox.ZMax - z0) < 1e-9:
                rings = [[(p.x, p.y) for p in w.discretize(Deflection=tol)] for w in face.Wires]
                polygons.append(Polygon(rings[0], rings[1:]))
            elif not flat and (abs(normal.z) > 1e-9 or abs(face.BoundBox.ZLength - box.ZLength) > 1e-9):
                return None
        # the sectors share their radial edges: grown and shrunk back by a hair (mitred,
        # 1e-3 of the tolerance) they join into one polygon without slivers between them
        eps = 1e-3 * tol
        union = unary_union([q.buffer(eps, join_style=2) for q in polygons]).buffer(-eps, join_style=2)
        for poly in getattr(union, "geoms", [union]):
            poly = orient(poly.simplify(10 * eps), 1.0)  # no hair-length segments; outer ring counter-clockwise
            rings = [list(ring.coords[:-1]) for ring in [poly.exterior] + list(poly.interiors)]
            wires = [Part.makePolygon([App.Vector(x, y, z0) for x, y in ring + ring[:1]]) for ring in rings]
            cap = MeshPart.meshFromShape(Shape=Part.makeFace(wires, "Part::FaceMakerBullseye"), LinearDeflection=tol)
            points, facets = cap.Topology
            xy = [(p.x, p.y) for p in points]
            for i, j, k in facets:  # the bottom faces down, the top up
                a, b, c = xy[i], xy[j], xy[k]
                ccw = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0
                lo = (a, c, b) if ccw else (a, b, c)
                triangles.append([(x, y, z0) for x, y in lo])
                triangles.append([(x, y, z1) for x, y in lo[::-1]])
            for ring in rings:  # the walls, outward: the outer ring runs counter-clockwise, the holes clockwise
                for (ax, ay), (bx, by) in zip(ring, ring[1:] + ring[:1]):
                    triangles.append([(ax, ay, z0), (bx, by, z0), (bx, by, z1)])
                    triangles.append([(ax, ay, z0), (bx, by, z1), (ax, ay, z1)])
    mesh = Mesh.Mesh(triangles)
    mesh.removeDuplicatedPoints()
    return mesh


def stress(data, cad=None, settings=None, out="out", progress=None, inputs=()):
    """``python3 -m freecad_harmonic stress``: the flexspline stress analysis of a
    design dict (see :mod:`.fem`). Writes DIR/stress.FCStd (the drive and its FEM
    analysis with CalculiX's results), DIR/report.json (the figures), DIR/stress.png,
    and DIR/calculix/ (the Gmsh and CalculiX input and output); atomically, like build.
    ``settings``: the "stress" dict (core.stress.PARAMS). Returns the figures."""
    from ..core import Design, stress as core_stress
    from ..report import files, outputs, stress_plots, stress_vtu

    cad = cad or {}
    design = Design.from_dict(data)  # bad input fails here, before FreeCAD starts
    settings = core_stress.StressSettings.from_dict(settings)
    staging = outputs.Staging(out, list(inputs) + [data.get("tooth", {}).get("file")])
    App = freecad_path.ensure()
    from . import fem
    from .feature import make_harmonic_drive
    from .schema import properties_from_design

    fem.requirements()  # a missing program is one line before anything is built
    doc = App.newDocument("HarmonicDriveStress")
    try:
        obj = make_harmonic_drive(doc, **properties_from_design(data, cad))
        interrupts.check()  # a signal FreeCAD's recompute swallowed
        if not obj.Status.startswith("ok") or obj.Shape.isNull():
            raise _status_error(obj.Status)
        result = obj.Proxy.result(obj)
        with staging as tmp:
            work = os.path.join(tmp, "calculix")
            analysis, figures, arrays = fem.analyse(doc, result.design, result, obj.Proxy.tooth_curve(result),
                                                   settings, work, progress)
            figures["design"] = design.to_dict()
            files.write_json(os.path.join(tmp, "report.json"), figures)
            stress_plots.stress_figure(result.design, settings, figures, arrays["points"], arrays["tensor"],
                                       arrays["triangles"], os.path.join(tmp, "stress.png"))
            stress_vtu.write(os.path.join(tmp, "stress_surface.vtu"), arrays["points"], arrays["tensor"],
                             arrays["surface"])
            for name in os.listdir(work):  # the big result files stay in the FCStd, not twice
                if name.endswith((".unv", ".frd", ".12d", ".cvg", ".sta")):
                    os.remove(os.path.join(work, name))
            doc.saveAs(os.path.join(tmp, "stress.FCStd"))
        vm, fat = figures["von_mises"], figures["fatigue"]
        print(f"flexspline stress ({figures['model']} ring, {figures['mesh']} mesh, {figures['nodes']} nodes, "
              f"{figures['timings']['total']:.1f} s): largest von Mises {vm['value']:.1f} MPa at the "
              f"{vm['where']} ({vm['theta_deg']:.1f} deg from the major axis); fatigue safety factor "
              f"{fat['safety_factor']:.2f} ({fat['formula']})")
        ring = figures["ring_theory"]
        if figures["model"] == "plain":
            check, shell = ring["check"], ring["shell_check"]
            print(f"thin-ring check: bending stress {check['fem']:.2f} MPa (FEM, {check['where']}) against "
                  f"{check['theory']:.2f} MPa ({check['formula']}): ratio {check['ratio']:.4f}; in the middle "
                  f"{shell['fem']:.2f} MPa against {shell['theory']:.2f} MPa with E / (1 - nu^2)")
        print(f"wrote report.json, stress.png, stress_surface.vtu (the outside's stresses in MPa, for "
              f"FreeCAD's FEM or ParaView), stress.FCStd, calculix/ in {staging.out}")
    finally:
        App.closeDocument(doc.Name)
    return figures
