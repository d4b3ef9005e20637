"""Flexspline stress with FreeCAD FEM: the ring meshed by Gmsh, solved by CalculiX.

The analysis is made of FreeCAD FEM workbench objects the user can open and change:
an Analysis holding the mesh (a Gmsh mesh object of the model solid, second-order
tetrahedra), the material, the CalculiX solver and, after the run, CalculiX's result
object. The model and its load (see :mod:`freecad_harmonic.core.stress` for the
formulas):

- the undeformed flexspline ring (toothed, or plain for the thin-ring check); by the
  symmetry of the two-wave load a quarter ring (0 <= theta <= 90 deg, between the
  major and the minor axis) when the tooth is symmetric and Z_F even, else the whole
  ring; half the face width (z = 0 is the middle plane, z = b / 2 the free end), or
  for a cup's or hat's coned tooth ring the whole of it (z = b the open end);
- symmetry planes x = 0, y = 0 (and z = 0) held normal to themselves;
- the bore moved radially by the wave generator's w(theta) in a cylindrical system
  (CalculiX *TRANSFORM); that load is the "WaveGeneratorLoad" object of the analysis
  and is written into CalculiX's input by :func:`analyse` (FreeCAD's own writer has no
  displacement that varies along a face), so re-run the analysis with the Harmonic
  Drive's stress command, not the solver's own button.

Mesh: the cross-section is meshed in its plane with size h = min(0.5 m, t / 4)
(coarse: min(m, t / 2)), finer where the outline curves (tooth roots and tips, 16
elements per full turn of the boundary); that triangle mesh is swept along the face
width in 4 layers, two of them over the last fifth at the free end (coarse: 3 layers;
a coned tooth ring: 12, coarse 6, over its whole width), and every prism split into
tetrahedra (:data:`.stress.MESHES`). Sweeping is what keeps a 200-tooth ring solvable
in about half a minute: the stresses vary slowly along the face width and fast across
the tooth roots.
"""
import contextlib
import io
import os
import shutil
import time

import numpy as np
import FreeCAD as App

from ..core import calculix, stress
from ..core.errors import Cancelled, DesignError  # noqa: F401  (fem.Cancelled: the GUI catches it)
from . import fem_results, freecad_path, programs
from .fem_model import cross_section, model_solid


#: what is missing, and how to get it (Debian names)
INSTALL = {
    "FEM": "FreeCAD's FEM workbench (apt-get install freecad)",
    "gmsh": "Gmsh (apt-get install gmsh, or set its path in FEM preferences > Gmsh)",
    "ccx": "CalculiX (apt-get install calculix-ccx, or set its path in FEM preferences > CalculiX)",
}


def _binary(name, pref_group, pref_key):
    path = App.ParamGet(f"User parameter:BaseApp/Preferences/Mod/Fem/{pref_group}").GetString(pref_key, "")
    if path and os.path.isfile(path) and os.access(path, os.X_OK):
        return path
    return shutil.which(name)


def requirements():
    """(gmsh, ccx) executables; raises DesignError (one line: what is missing and how
    to install it) when FEM, Gmsh or CalculiX is not on this machine."""
    freecad_path.add_resource_paths("Fem")
    try:
        import Fem  # noqa: F401
        import ObjectsFem  # noqa: F401
        from femtools import ccxtools  # noqa: F401
    except ImportError:
        raise DesignError("stress", f"the FEM analysis needs {INSTALL['FEM']}") from None
    gmsh = _binary("gmsh", "Gmsh", "gmshBinaryPath")
    if not gmsh:
        raise DesignError("stress", f"the FEM analysis needs {INSTALL['gmsh']}")
    ccx = _binary("ccx", "Ccx", "ccxBinaryPath")
    if not ccx:
        raise DesignError("stress", f"the FEM analysis needs {INSTALL['ccx']}")
    return gmsh, ccx


#: the time limit (s) of one Gmsh or CalculiX run: a base and a share per node of the mesh
LIMIT_BASE = 600.0
LIMIT_PER_NODE = 0.005


def _run(command, cwd, what, poll=None, limit=LIMIT_BASE, env=None):
    """Run Gmsh or CalculiX under :func:`.programs.run` (killed with its children on
    Cancel, a signal or past ``limit`` s); returns its output."""
    return programs.run(command, cwd, what, "stress", limit, poll, hint='a coarser mesh: "mesh": "coarse"', env=env)


def mesh(section, geometry, design, settings, workdir, gmsh, poll=None):
    """Second-order tetrahedra of the swept cross-section by Gmsh, as a Fem.FemMesh;
    also returns the element size h (mm)."""
    import Fem

    brep = os.path.join(workdir, "section.brep")
    section.exportBrep(brep)
    spec = stress.MESHES[settings.mesh]
    h = stress.element_size(design, settings, geometry.root - geometry.bore)
    n = spec["layers"]
    first = n // 2
    grading = f"{spec['split']!r}, 1"
    if stress.coned(design, settings):  # the whole face width: as fine at both ends
        n = spec["coned"]
        first, grading = n // 2, "0.5, 1"
    geo = calculix.gmsh_sweep(h, geometry.half_width, first, n, grading, os.cpu_count() or 1)
    with open(os.path.join(workdir, "mesh.geo"), "w") as f:
        f.write(geo)
    _run([gmsh, "mesh.geo", "-0"], workdir, "gmsh", poll)
    femmesh = Fem.read(os.path.join(workdir, "mesh.unv"))
    if femmesh.VolumeCount == 0:
        raise DesignError("stress", "Gmsh made no volume elements of the flexspline cross-section")
    return femmesh, h


def _solver(doc):
    import ObjectsFem

    make = getattr(ObjectsFem, "makeSolverCalculiXCcxTools", None) or ObjectsFem.makeSolverCalculixCcxTools
    return make(doc, "StressSolver")


def material_card(settings):
    return {"Name": "Flexspline steel", "YoungsModulus": f"{settings.youngs_modulus} MPa",
            "PoissonRatio": str(settings.poisson_ratio), "Density": "7850 kg/m^3",
            "UltimateTensileStrength": f"{settings.ultimate_strength} MPa"}


def _load_object(doc, design, quarter, holds, cone):
    obj = doc.addObject("App::FeaturePython", "WaveGeneratorLoad")
    for name, kind, doc_text in (
            ("Law", "App::PropertyString", "radial displacement of the bore, u_r = w(theta)"),
            ("MaxDisplacement", "App::PropertyLength", "w0 = omega* m: w at the major axis"),
            ("Symmetry", "App::PropertyString", "the modelled part of the ring and its symmetry planes"),
            ("Note", "App::PropertyString", "how this load reaches CalculiX")):
        obj.addProperty(kind, name, "Wave generator", doc_text)
        obj.setEditorMode(name, 1)
    coning = " x the coning factor z / L_ref" if cone else ""
    where = "on the bore's middle line only" if holds == "midline" else "on the whole bore"
    obj.Law = (f"u_r = rho(theta) - r_m of the {design.wave_generator} wave generator (r_m = {design.r_m:g} mm)"
               f"{coning}, tangential and axial free; {where}")
    obj.MaxDisplacement = design.w0
    ring = "quarter ring 0..90 deg, planes x = 0, y = 0" if quarter else "whole ring"
    if cone:
        obj.Symmetry = f"{ring}, the whole face width; one bore node held axially"
    else:
        obj.Symmetry = f"{ring}, plane z = 0 (half the face width)"
    if not quarter:
        obj.Symmetry += "; one bore node held tangentially at theta = 0"
    obj.Note = "written into the CalculiX input by the Harmonic Drive's stress command"
    return obj


def _boundary(femmesh, geometry, design, quarter, holds="bore", cone=False):
    """(model lines, step lines) of CalculiX input: the bore's radial displacement in
    a cylindrical system (on the whole bore, or with ``holds`` = "midline" on its
    line in the middle plane z = 0) and the symmetry planes. ``cone``: a cup's or
    hat's tooth ring over its whole face width, w scaled by the coning factor, no
    middle plane (one bore node holds the axial position)."""
    nodes = femmesh.Nodes  # a new dict on every access: read it once
    ids = np.array(sorted(nodes))
    xyz = np.array([tuple(nodes[i]) for i in ids])
    r = np.hypot(xyz[:, 0], xyz[:, 1])
    tol = 1e-6 * max(design.module, geometry.bore)
    bore = r <= geometry.bore + tol
    if not np.any(bore):
        raise DesignError("stress", "no mesh node lies on the bore: the mesh does not follow the section")
    theta = np.arctan2(xyz[:, 0], xyz[:, 1])
    w = stress.bore_displacement(design, theta)
    if cone:
        w = w * stress.coning_factor(design, xyz[:, 2])
    on_x0 = np.abs(xyz[:, 0]) <= tol
    on_y0 = np.abs(xyz[:, 1]) <= tol
    on_z0 = np.abs(xyz[:, 2]) <= tol
    if holds == "midline":
        bore &= on_z0
    model = ["** wave generator: the bore in a cylindrical system (1 radial, 2 tangential, 3 axial)",
             "*NSET, NSET=WGBORE"] + [f"{i}," for i in ids[bore]] + [
             "*TRANSFORM, NSET=WGBORE, TYPE=C", "0., 0., 0., 0., 0., 1."]
    step = ["** wave generator: radial displacement w(theta) of the bore", "*BOUNDARY"]
    step += [f"{i}, 1, 1, {wi:.12e}" for i, wi in zip(ids[bore], w[bore])]
    if quarter:
        # on the bore, x = 0 and y = 0 are tangential planes: hold dof 2 there
        step += [f"{i}, 2, 2, 0." for i in ids[bore & (on_x0 | on_y0)]]
        step += [f"{i}, 1, 1, 0." for i in ids[~bore & on_x0]]
        step += [f"{i}, 2, 2, 0." for i in ids[~bore & on_y0]]
    # the bore node nearest theta = 0, z = 0 holds what no symmetry plane does
    anchor = ids[np.flatnonzero(bore)[np.argmin(np.abs(theta[bore]) + np.abs(xyz[bore, 2]))]]
    if not quarter:
        step.append(f"{anchor}, 2, 2, 0.")
    if cone:
        step.append(f"{anchor}, 3, 3, 0.")
    else:
        step += [f"{i}, 3, 3, 0." for i in ids[on_z0]]
    return model, step, ids, xyz


def analyse(doc, design, result, curve, settings, workdir, progress=None, cancelled=None):
    """Build, mesh and solve the flexspline stress analysis in ``doc``; returns
    (analysis object, figures dict, arrays) where arrays holds the nodal points and
    stress tensors for pictures, the middle plane's triangles and the outside's
    (``surface``, for report.stress_vtu). ``progress(fraction or None, stage)`` and
    ``cancelled()`` serve a GUI. Bad input or a missing program: DesignError, one line;
    nothing of the drive is touched (the analysis objects are removed on failure)."""
    gmsh, ccx = requirements()
    import ObjectsFem
    from femtools import ccxtools

    os.makedirs(workdir, exist_ok=True)
    timings = {}
    made = []

    current = [0.0, ""]

    def poll():
        if progress is not None:
            progress(*current)
        if cancelled is not None and cancelled():
            raise Cancelled(f"the stress analysis was cancelled during {current[1]}")

    def stage(fraction, name):
        current[:] = [fraction, name]
        poll()

    try:
        start = time.perf_counter()
        stage(0.05, "cross-section")
        section, geometry, quarter = cross_section(design, result, curve, settings)
        timings["section"] = time.perf_counter() - start
        stage(0.1, "meshing (Gmsh)")
        t0 = time.perf_counter()
        femmesh, h = mesh(section, geometry, design, settings, workdir, gmsh, poll)
        timings["mesh"] = time.perf_counter() - t0
        analysis = ObjectsFem.makeAnalysis(doc, "FlexsplineStress")
        made.append(analysis)
        model = doc.addObject("Part::Feature", "StressModel")
        made.append(model)
        model.Shape = model_solid(section, geometry.half_width)
        model.Label = "Flexspline stress model"
        if model.ViewObject is not None:
            model.ViewObject.Visibility = False
        mesh_obj = ObjectsFem.makeMeshGmsh(doc, "StressMesh")
        setattr(mesh_obj, "Shape" if hasattr(mesh_obj, "Shape") else "Part", model)  # 1.0 renamed Part
        mesh_obj.ElementOrder = "2nd"
        mesh_obj.CharacteristicLengthMax = h
        mesh_obj.CharacteristicLengthMin = h / 8
        mesh_obj.FemMesh = femmesh
        material = ObjectsFem.makeMaterialSolid(doc, "FlexsplineMaterial")
        material.Material = material_card(settings)
        solver = _solver(doc)
        solver.AnalysisType = "static"
        solver.MatrixSolverType = "spooles"
        solver.WorkingDir = workdir
        cone = stress.coned(design, settings)
        load = _load_object(doc, design, quarter, settings.holds, cone)
        for child in (mesh_obj, material, solver, load):
            analysis.addObject(child)
        stage(0.3, "CalculiX input")
        t0 = time.perf_counter()
        fea = ccxtools.FemToolsCcx(analysis, solver)
        fea.update_objects()
        fea.setup_working_dir(workdir)
        with contextlib.redirect_stdout(io.StringIO()):  # 0.20's writer prints its element sets
            fea.write_inp_file()
        if not fea.inp_file_name:
            raise DesignError("stress", "FreeCAD's CalculiX writer wrote no input")
        model_lines, step_lines, ids, xyz = _boundary(femmesh, geometry, design, quarter, settings.holds, cone)
        calculix.inject(fea.inp_file_name, model_lines, step_lines)
        timings["input"] = time.perf_counter() - t0
        stage(0.4, "solving (CalculiX)")
        t0 = time.perf_counter()
        base = os.path.splitext(os.path.basename(fea.inp_file_name))[0]
        where = os.path.dirname(fea.inp_file_name)
        follow = {"words": None, "since": t0}

        def solving():
            """The bar moves with CalculiX's own log (its C part line-buffered by stdbuf -oL,
            its Fortran part unbuffered)."""
            try:
                with open(os.path.join(where, "ccx.log"), errors="replace") as log:
                    now = calculix.solve_stage(log.read())
            except OSError:
                now = calculix.solve_stage("")
            if now.words != follow["words"]:
                follow.update(words=now.words, since=time.perf_counter())
            share = calculix.solve_share(now, time.perf_counter() - follow["since"], os.cpu_count() or 1)
            current[:] = [0.4 + 0.45 * share,
                          f"solving (CalculiX): {now.words}, {time.perf_counter() - t0:.0f} s"]
            poll()

        line_buffered = [shutil.which("stdbuf"), "-oL"] if shutil.which("stdbuf") else []
        _run(line_buffered + [ccx, "-i", base], where, "ccx", solving, LIMIT_BASE + LIMIT_PER_NODE * len(xyz),
             env={"GFORTRAN_UNBUFFERED_ALL": "1"})  # its Fortran part writes the stages: unbuffered too
        timings["solve"] = time.perf_counter() - t0
        stage(0.85, "reading the results")
        t0 = time.perf_counter()
        frd = os.path.splitext(fea.inp_file_name)[0] + ".frd"
        node_ids, tensor = calculix.read_frd_stress(frd)
        index = np.minimum(np.searchsorted(ids, node_ids), len(ids) - 1)  # ids are sorted
        if not np.array_equal(ids[index], node_ids):
            raise DesignError("stress", "CalculiX's results name nodes the mesh does not have")
        points = xyz[index]
        figures = stress.summarize(design, settings, geometry, points, tensor)
        slice_z = geometry.half_width if cone else 0.0  # a cup's open end, else the middle
        corners = calculix.corner_tetrahedra(fea.inp_file_name, node_ids)  # the input read once for both
        triangles = calculix.mid_plane_triangles(corners, points, slice_z)
        surface = calculix.boundary_triangles(corners, points)
        with fem_results.vectorised():  # FreeCAD's import, its per-node steps in numpy
            fea.load_results()
        timings["results"] = time.perf_counter() - t0
        timings["total"] = time.perf_counter() - start
        figures.update(model=settings.model, mesh=settings.mesh, quarter=quarter, element_size=h, slice_z=slice_z,
                       coned=cone,
                       nodes=femmesh.NodeCount, elements=femmesh.VolumeCount,
                       settings=settings.to_dict(), timings=timings,
                       geometry=dict(bore=geometry.bore, root=geometry.root, tip=geometry.tip,
                                     half_width=geometry.half_width))
        if design.body_type != "ring" and settings.model == "toothed":
            figures["note"] = (f"the {design.body_type}'s tooth ring, its bore moved by the coned w(theta) "
                               "z / L_ref over the whole face width (open end at z = b); the tube and the "
                               "diaphragm are not modelled")
        record(analysis, figures)
        return analysis, figures, dict(points=points, tensor=tensor, geometry=geometry, triangles=triangles,
                                       surface=surface)
    except BaseException:
        for obj in reversed(made):
            _remove_tree(doc, obj)
        raise


#: read-only figures on the Analysis: (property, type, figure path, unit)
RESULTS = (
    ("VonMisesMax", "App::PropertyPressure", ("von_mises", "value"), "MPa",
     "largest von Mises stress"),
    ("PrincipalMax", "App::PropertyPressure", ("principal", "value"), "MPa",
     "largest principal stress"),
    ("HotSpot", "App::PropertyString", ("von_mises", "where"), None,
     "where the largest von Mises stress is (tooth root, tooth, bore, wall)"),
    ("FatigueSafetyFactor", "App::PropertyFloat", ("fatigue", "safety_factor"), None,
     "Goodman: n = 1 / (sigma_a / sigma_f + max(sigma_m, 0) / sigma_u), the worst of tooth roots and bore"),
    ("Report", "App::PropertyString", (), None, "all the figures (JSON, as report.json)"),
)


def record(analysis, figures):
    """Put the figures on the Analysis as read-only properties (saved in the FCStd)."""
    import json

    from ..report.files import strict

    for name, kind, path, unit, text in RESULTS:
        if name not in analysis.PropertiesList:
            analysis.addProperty(kind, name, "Flexspline stress", text)
            analysis.setEditorMode(name, 1)
        value = figures
        for key in path:
            value = value[key]
        if name == "Report":
            value = json.dumps(strict(figures), allow_nan=False)  # as report.json
        elif unit:
            value = App.Units.Quantity(f"{float(value)!r} {unit}")
        elif kind == "App::PropertyFloat":
            value = float(value) if value is not None else 0.0
        setattr(analysis, name, value)


def _remove_tree(doc, obj):
    if obj.Name not in [o.Name for o in doc.Objects]:
        return
    for child in list(getattr(obj, "Group", []) or []):
        _remove_tree(doc, child)
    doc.removeObject(obj.Name)
