"""CalculiX checks of the load analysis' closed-form compliances (core.load,
core.rims): each model meshed by Gmsh and solved by CalculiX from decks written here
(no FreeCAD document), its figure set beside the closed formula's.

- ``rim``: the circular spline's rim, a plane-stress ring of width b between the
  tooth-space root and the outer diameter (a quarter, held on its two symmetry lines),
  two opposite outward loads W at the major axis; the outward displacement of the
  rim's outer surface on the load line per newton, against
  :func:`..core.rims.radial_compliance` (Michell's annulus).
- ``tube``: a length l of a cup's or hat's tube (mean radius r_m, wall t), second-order
  tetrahedra, one end held, the other end a rigid body turned by a moment T about the
  axis; its twist per unit torque scaled to the body length L (the twist of a tube is
  linear in its length), against :func:`..core.load.tube_compliance`
  (L / (G 2 pi r_m^3 t)).
- ``tooth``: the flexspline tooth in a straight row of its neighbours on its rim (the
  tooth outline as it is, in its own frame; TOOTH_SIDES or more teeth each side, enough
  to reach TOOTH_RIM_REACH rims beyond it), plane stress of width b, the rim's lower
  edge held; a unit force along the contact normal at a node placed on the flank at the
  contact height; the deflection along the normal of the tooth's middle at that height
  per newton, against :func:`..core.load.tooth_compliance` (bending, shear and the
  root's turn and slide on the rim as an elastic layer held below, ``depth`` = the rim
  s). The force presses on the right flank (along minus its outward normal), as the
  circular spline's tooth does. The mesh is graded: m / MESH_PER_MODULE near the loaded
  tooth, GRADE_FAR times coarser from GRADE_REACH m; several heights share one mesh, a
  CalculiX step each. The same steps give the tooth-root stress: the largest principal
  stress per newton over the loaded tooth's root (below half its height, more than
  ROOT_CLEAR m from the load's node) and where it lies, against
  :func:`..core.tooth_root.root_stress` (the fatigue check's closed form).
- ``buckling``: a cup's or hat's whole tube of the body length L as a shell of its
  wall t on the mean radius r_m (8-node quadrilaterals, S8R, a structured grid of
  BUCKLING_AROUND elements round and square ones along), the diaphragm's end clamped,
  the toothed end a rigid body turned by a moment about the axis; CalculiX's linear
  buckling step (*BUCKLE) gives the torque of the first mode, against
  :func:`..core.load.buckling_torque` without its knock-down (gamma = 1: the classical
  figure a linear analysis stands for; the rating keeps gamma = 0.67).

Gmsh and CalculiX each run under a time limit (TIMEOUT s) through
:func:`.programs.run`, killed with their children on timeout or a signal. Their
outputs are cached per model (:func:`cache_folder`): a mesh by the SHA-256 of its
geometry script, a result by that of its deck and mesh, each with the program's
identity, so a design checked again costs no FEM run and any change of model misses.
"""
import hashlib
import math
import os
import shutil
import tempfile

import numpy as np

from ..core import load, rims, tooth_root
from ..core.errors import DesignError
from . import programs

#: seconds each external program may run
TIMEOUT = 300
#: elements per module along the tooth model's edges
MESH_PER_MODULE = 10
#: steel (MPa, 1) of the checks, as core.load.STEEL
STEEL = load.STEEL


def _num(value):
    """A number as Gmsh and CalculiX read it (repr of a numpy 2 float is np.float64(...))."""
    return f"{float(value):.17g}"


def _which(name):
    path = shutil.which(name)
    if not path:
        raise DesignError("fem", f"the compliance check needs {name} (apt-get install gmsh calculix-ccx)")
    return path


def read_msh(path):
    """(nodes {id: (x, y, z)}, elements [(gmsh type, physical tag, node ids)]) of an
    ASCII Gmsh 2.2 mesh."""
    nodes, elements = {}, []
    with open(path) as f:
        lines = iter(f.read().split("\n"))
    for line in lines:
        if line == "$Nodes":
            for _ in range(int(next(lines))):
                parts = next(lines).split()
                nodes[int(parts[0])] = tuple(float(v) for v in parts[1:4])
        elif line == "$Elements":
            for _ in range(int(next(lines))):
                parts = [int(v) for v in next(lines).split()]
                ntags = parts[2]
                elements.append((parts[1], parts[3] if ntags else 0, parts[3 + ntags:]))
    return nodes, elements


#: Gmsh element type -> (CalculiX type, node order from Gmsh's)
CCX_TYPES = {9: ("CPS6", [0, 1, 2, 3, 4, 5]), 11: ("C3D10", [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]),
             16: ("S8R", [0, 1, 2, 3, 4, 5, 6, 7])}


def write_mesh(path, nodes, elements, solid_tag, sets, element_sets=None):
    """The nodes and the solid elements (physical tag ``solid_tag``, numbered 1, 2, ...
    in their order) as a CalculiX include, with the node sets ``sets`` {name: [node
    ids]} and the element sets ``element_sets`` {name: [element numbers]}."""
    with open(path, "w") as f:
        f.write("*NODE, NSET=NALL\n")
        for k, (x, y, z) in nodes.items():
            f.write(f"{k}, {x:.12g}, {y:.12g}, {z:.12g}\n")
        kinds = {}
        for kind, tag, ids in elements:
            if tag == solid_tag and kind in CCX_TYPES:
                kinds.setdefault(kind, []).append(ids)
        number = 0
        for kind, rows in kinds.items():
            name, order = CCX_TYPES[kind]
            f.write(f"*ELEMENT, TYPE={name}, ELSET=SOLID\n")
            for ids in rows:
                number += 1
                if kind == 9 and _signed_area(nodes, ids) < 0:  # a clockwise triangle: turn it
                    ids = [ids[i] for i in (0, 2, 1, 5, 4, 3)]
                f.write(f"{number}, " + ", ".join(str(ids[i]) for i in order) + "\n")
        for keyword, groups in (("NSET", sets), ("ELSET", element_sets or {})):
            for name, ids in groups.items():
                f.write(f"*{keyword}, {keyword}={name}\n")
                for i in range(0, len(ids), 12):
                    f.write(", ".join(str(v) for v in ids[i:i + 12]) + "\n")
    return number


def _signed_area(nodes, ids):
    (x1, y1, _), (x2, y2, _), (x3, y3, _) = (nodes[i] for i in ids[:3])
    return (x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1)


def nodes_on(elements, tag):
    """Sorted node ids of the elements with physical tag ``tag``."""
    return sorted({n for _, t, ids in elements if t == tag for n in ids})


def read_displacements(path):
    """{node: (ux, uy, uz)} of the last NODE PRINT block of a CalculiX .dat file."""
    return read_steps(path)[-1]


def read_steps(path):
    """[{node: (ux, uy, uz)}, ...]: each NODE PRINT block of a CalculiX .dat file, in order."""
    out = []
    with open(path) as f:
        for line in f:
            if "displacements" in line:
                out.append({})
                continue
            parts = line.split()
            if out and len(parts) == 4:
                try:
                    out[-1][int(parts[0])] = tuple(float(v) for v in parts[1:])
                except ValueError:
                    continue
    return out


def _run_ccx(workdir, deck):
    with open(os.path.join(workdir, "model.inp"), "w") as f:
        f.write(deck)
    with open(os.path.join(workdir, "mesh.inp")) as f:
        key = deck + f.read()
    _cached(workdir, "ccx", key, "model.dat",
            lambda: programs.run([_which("ccx"), "-i", "model"], workdir, "ccx", "fem", TIMEOUT, threads=1))
    return os.path.join(workdir, "model.dat")


def _solve(workdir, deck):
    return read_displacements(_run_ccx(workdir, deck))


def _mesh(workdir, geo):
    text = geo + "\nMesh.ElementOrder = 2;\nMesh.MshFileVersion = 2.2;\n"
    with open(os.path.join(workdir, "model.geo"), "w") as f:
        f.write(text)
    _cached(workdir, "gmsh", text, "model.msh",
            lambda: programs.run([_which("gmsh"), "model.geo", "-3" if "Volume" in geo else "-2", "-o", "model.msh"],
                                 workdir, "gmsh", "fem", TIMEOUT, threads=1))
    return read_msh(os.path.join(workdir, "model.msh"))


#: environment variable naming the folder of cached Gmsh meshes and CalculiX results
#: (default: $XDG_CACHE_HOME or ~/.cache, then freecad-harmonic/fem; empty: no cache)
CACHE_ENV = "FH_FEM_CACHE"


def cache_folder():
    """The cache folder of the FEM checks, or None when caching is off (CACHE_ENV = "")."""
    given = os.environ.get(CACHE_ENV)
    if given is not None:
        return given or None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "freecad-harmonic", "fem")


def _cached(workdir, program, inputs, output, run):
    """Run ``run`` (which writes ``output`` in workdir) unless the cache holds the output
    of the same program (its path, size and date) on the same input text; the key is
    the SHA-256 of both, so any change of model, mesh, load or program misses."""
    folder = cache_folder()
    exe = _which(program)
    stat = os.stat(exe)
    key = hashlib.sha256(f"{exe}|{stat.st_size}|{stat.st_mtime_ns}|".encode() + inputs.encode()).hexdigest()
    stored = os.path.join(folder, f"{program}-{key}-{output}") if folder else None
    if stored and os.path.isfile(stored):
        shutil.copyfile(stored, os.path.join(workdir, output))
        return
    run()
    if stored:
        try:
            os.makedirs(folder, exist_ok=True)
            partial = f"{stored}.{os.getpid()}.part"
            shutil.copyfile(os.path.join(workdir, output), partial)
            os.replace(partial, stored)  # never a half-written entry
        except OSError:
            pass  # a cache that cannot be written only costs time


def _material(e, nu):
    return f"*MATERIAL, NAME=STEEL\n*ELASTIC\n{e}, {nu}\n"


def rim_check(design, r_root, outer_diameter=0.0, workdir=None, material=STEEL):
    """{"fem", "formula"} (mm/N): the rim's outward give per newton (module docstring)."""
    e, nu = material
    ri, ro = r_root, rims.outer_diameter(design, outer_diameter) / 2
    if ro <= ri:
        raise DesignError("outer_diameter", f"{2 * ro:g} mm: allowed above the tooth-space root 2 x {ri:.4g} mm")
    h = min((ro - ri) / 6, 2 * math.pi * ro / 720)
    geo = (f"ri = {_num(ri)}; ro = {_num(ro)}; h = {_num(h)};\n"
           "Point(1) = {0,0,0,h}; Point(2) = {ri,0,0,h}; Point(3) = {ro,0,0,h}; Point(4) = {0,ro,0,h};\n"
           "Point(5) = {0,ri,0,h};\n"
           "Line(1) = {2,3}; Circle(2) = {3,1,4}; Line(3) = {4,5}; Circle(4) = {5,1,2};\n"
           "Curve Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};\n"
           "Physical Curve(1) = {3}; Physical Curve(2) = {1}; Physical Surface(3) = {1};")
    with _folder(workdir) as wd:
        nodes, elements = _mesh(wd, geo)
        xyz = np.array(list(nodes.values()))
        ids = np.array(list(nodes))
        load_node = int(ids[np.argmin(np.hypot(xyz[:, 0], xyz[:, 1] - ri))])
        probe = int(ids[np.argmin(np.hypot(xyz[:, 0], xyz[:, 1] - ro))])
        write_mesh(os.path.join(wd, "mesh.inp"), nodes, elements, 3,
                   {"XSYM": nodes_on(elements, 1), "YSYM": nodes_on(elements, 2), "PROBE": [probe]})
        force = 1000.0  # N on the whole ring's load point: half of it on the quarter
        deck = ("*INCLUDE, INPUT=mesh.inp\n" + _material(e, nu)
                + f"*SOLID SECTION, ELSET=SOLID, MATERIAL=STEEL\n{_num(design.face_width)}\n"
                "*BOUNDARY\nXSYM, 1\nYSYM, 2\n*STEP\n*STATIC\n*CLOAD\n"
                f"{load_node}, 2, {_num(force / 2)}\n*NODE PRINT, NSET=PROBE\nU\n*END STEP\n")
        u = _solve(wd, deck)
    return {"fem": u[probe][1] / force, "formula": rims.radial_compliance(design, r_root, outer_diameter, e),
            "elements": len(elements)}


def _with_turning_end(nodes, z):
    """(nodes, ref, rot): the mesh's nodes with the reference and rotation nodes of a
    rigid body (CalculiX *RIGID BODY) on the axis at height z (mm), numbered after them."""
    ref, rot = max(nodes) + 1, max(nodes) + 2
    nodes = dict(nodes)
    nodes[ref] = nodes[rot] = (0.0, 0.0, float(z))
    return nodes, ref, rot


def tube_check(design, workdir=None, material=STEEL, length=None):
    """{"fem", "formula"} (rad / (N mm)) of the tube's torsion, for the body length."""
    e, nu = material
    if design.body_type == "ring":
        raise DesignError("body_type", "ring: no tube to twist (a cup or hat has one)")
    t, r = design.wall, design.r_m
    ri, ro = r - t / 2, r + t / 2
    piece = length or min(design.length, 4 * t)
    h = t
    geo = (f'SetFactory("OpenCASCADE");\nro = {_num(ro)}; ri = {_num(ri)}; L = {_num(piece)}; h = {_num(h)};\n'
           "Cylinder(1) = {0,0,0, 0,0,L, ro}; Cylinder(2) = {0,0,0, 0,0,L, ri};\n"
           "BooleanDifference(3) = {Volume{1}; Delete;}{Volume{2}; Delete;};\n"
           "Mesh.MeshSizeMin = h; Mesh.MeshSizeMax = h;\n"
           "bottom() = Surface In BoundingBox{-ro-1,-ro-1,-1e-6, ro+1,ro+1,1e-6};\n"
           "top() = Surface In BoundingBox{-ro-1,-ro-1,L-1e-6, ro+1,ro+1,L+1e-6};\n"
           "Physical Surface(1) = {bottom()}; Physical Surface(2) = {top()}; Physical Volume(3) = {3};")
    with _folder(workdir) as wd:
        nodes, elements = _mesh(wd, geo)
        nodes, ref, rot = _with_turning_end(nodes, piece)
        write_mesh(os.path.join(wd, "mesh.inp"), nodes, elements, 3,
                   {"BOTTOM": nodes_on(elements, 1), "TOP": nodes_on(elements, 2), "ROT": [rot]})
        torque = 1000.0  # N mm
        deck = ("*INCLUDE, INPUT=mesh.inp\n" + _material(e, nu)
                + "*SOLID SECTION, ELSET=SOLID, MATERIAL=STEEL\n"
                f"*RIGID BODY, NSET=TOP, REF NODE={ref}, ROT NODE={rot}\n"
                f"*BOUNDARY\nBOTTOM, 1, 3\n{ref}, 1, 3\n{rot}, 1, 2\n*STEP\n*STATIC\n*CLOAD\n{rot}, 3, {_num(torque)}\n"
                "*NODE PRINT, NSET=ROT\nU\n*END STEP\n")
        u = _solve(wd, deck)
    per_length = u[rot][2] / torque / piece
    return {"fem": per_length * design.length, "formula": load.tube_compliance(design, material),
            "elements": len(elements), "piece_mm": piece}


#: the buckling model's shell elements round the tube (a quarter's multiple): 96 give the
#: first mode within 0.2 % of 192 on the default cup (588.6 / 587.8 N m) and within 0.5 %
#: on a short, thin one (L 12 mm, t 0.2 mm: 384.3 / 382.7 N m); 64 were 2.3 % off there
BUCKLING_AROUND = 96


def read_buckling(path):
    """The buckling factors of a CalculiX .dat file, in the order of their modes."""
    out, inside = [], False
    with open(path) as f:
        for line in f:
            if "B U C K L I N G" in line:
                inside = True
                continue
            parts = line.split()
            if inside and len(parts) == 2 and parts[0].isdigit():
                out.append(float(parts[1]))
    return out


def buckling_check(design, workdir=None, material=STEEL):
    """{"fem", "formula", "rated"} (N mm): the tube's torsional buckling torque by
    CalculiX (module docstring), the classical formula (gamma = 1) and the rating's
    (gamma = 0.67)."""
    e, nu = material
    if design.body_type == "ring":
        raise DesignError("body_type", "ring: no tube to buckle (a cup or hat has one)")
    r, t, length = design.r_m, design.wall, design.length
    quarter = BUCKLING_AROUND // 4
    layers = max(4, int(math.ceil(length / (2 * math.pi * r / BUCKLING_AROUND))))
    geo = (f"r = {_num(r)}; L = {_num(length)};\n"
           "Point(1) = {0,0,0}; Point(2) = {r,0,0}; Point(3) = {0,r,0}; Point(4) = {-r,0,0}; Point(5) = {0,-r,0};\n"
           "Circle(1) = {2,1,3}; Circle(2) = {3,1,4}; Circle(3) = {4,1,5}; Circle(4) = {5,1,2};\n"
           f"Transfinite Curve{{1,2,3,4}} = {quarter + 1};\n"
           f"out[] = Extrude {{0,0,L}} {{ Curve{{1,2,3,4}}; Layers{{{layers}}}; Recombine; }};\n"
           "Physical Curve(1) = {1,2,3,4}; Physical Curve(2) = {out[0], out[4], out[8], out[12]};\n"
           "Physical Surface(3) = {out[1], out[5], out[9], out[13]};\nMesh.SecondOrderIncomplete = 1;")
    with _folder(workdir) as wd:
        nodes, elements = _mesh(wd, geo)
        nodes, ref, rot = _with_turning_end(nodes, length)
        count = write_mesh(os.path.join(wd, "mesh.inp"), nodes, elements, 3,
                           {"HELD": nodes_on(elements, 1), "TEETH": nodes_on(elements, 2)})
        torque = 1000.0  # N mm: the factors scale it
        deck = ("*INCLUDE, INPUT=mesh.inp\n" + _material(e, nu)
                + f"*SHELL SECTION, ELSET=SOLID, MATERIAL=STEEL\n{_num(t)}\n"
                f"*RIGID BODY, NSET=TEETH, REF NODE={ref}, ROT NODE={rot}\n"
                f"*BOUNDARY\nHELD, 1, 6\n{ref}, 1, 3\n{rot}, 1, 2\n*STEP\n*BUCKLE\n2, 1e-6\n*CLOAD\n"
                f"{rot}, 3, {_num(torque)}\n*END STEP\n")
        factors = read_buckling(_run_ccx(wd, deck))
    if not factors:
        raise DesignError("fem", "CalculiX's buckling step gave no buckling factor")
    return {"fem": factors[0] * torque, "formula": load.buckling_torque(design, material, knock_down=1.0),
            "rated": load.buckling_torque(design, material), "elements": count}


#: the tooth model's teeth each side of the loaded one: at least TOOTH_SIDES, and enough
#: that the row reaches TOOTH_RIM_REACH rims beyond the loaded tooth (a thick rim in a
#: short row bends as a block: rim 5 m, 3 teeth against 13: +45 % at 0.2 of the height)
TOOTH_SIDES = 3
TOOTH_RIM_REACH = 3.0
#: the tooth model's mesh grading: element size m / MESH_PER_MODULE within
#: GRADE_NEAR m of the loaded tooth's outline, growing to GRADE_FAR times that at
#: GRADE_REACH m (against a uniform mesh: within 1.6 % at 1/9 of the elements)
GRADE_NEAR = 0.3
GRADE_REACH = 3.0
GRADE_FAR = 4.0


def _contact_point(o, height):
    """The point of the right flank at ``height`` above the root (interpolated on the
    outline segment that crosses that level, the one nearest the tip if several do), the
    outward normal of that segment (unit: the outline runs left root, tip, right root, so
    the material lies to the right of each segment and the normal is the tangent turned
    a quarter to the left), and where the point is: the segment's first vertex k and
    the share t along it."""
    level = o[:, 1].min() + height
    tip = int(np.argmax(o[:, 1]))
    for k in range(tip, len(o) - 1):  # the right flank, from the tip down
        (x0, y0), (x1, y1) = o[k], o[k + 1]
        if min(y0, y1) <= level <= max(y0, y1) and y0 != y1:
            t = (level - y0) / (y1 - y0)
            tangent = o[k + 1] - o[k]
            return o[k] + t * tangent, np.array([-tangent[1], tangent[0]]) / np.hypot(*tangent), k, t
    raise DesignError("height", f"{height:g} mm: allowed within the tooth, 0 to {np.ptp(o[:, 1]):.4g} mm above its root")


def tooth_check(design, outline, height=None, workdir=None, material=STEEL):
    """{"fem", "formula"} (mm/N): the flexspline tooth's deflection along the contact
    normal per newton at ``height`` mm above its root (default: the middle of the
    working flank), module docstring; :func:`tooth_checks` for one height."""
    o = np.asarray(outline, dtype=float)
    height = (o[:, 1].max() - o[:, 1].min()) / 2 if height is None else height
    return tooth_checks(design, o, [height], workdir, material)[0]


#: the root stress is read this far (x m) and more from the load's node (a point load's
#: stress is singular at it)
ROOT_CLEAR = 0.3


def read_stresses(path):
    """[{element: [(sxx, syy, sxy), ...]}, ...]: each EL PRINT block of stresses of a
    CalculiX .dat file, in order (one per step), every integration point."""
    out, inside = [], False
    with open(path) as f:
        for line in f:
            if "stresses (elem" in line:
                out.append({})
                inside = True
                continue
            if "displacements" in line:
                inside = False
                continue
            parts = line.split()
            if inside and len(parts) == 8:
                try:
                    v = [float(x) for x in parts[2:]]
                except ValueError:
                    continue
                out[-1].setdefault(int(parts[0]), []).append((v[0], v[1], v[3]))
    return out


def tooth_checks(design, outline, heights, workdir=None, material=STEEL):
    """:func:`tooth_check` at each of ``heights`` (mm above the root): one mesh, one
    CalculiX step a height. The row holds the loaded tooth and :data:`TOOTH_SIDES` or
    more teeth each side on its rim, the rim's lower edge held; the mesh is graded away
    from the loaded tooth (:data:`GRADE_FAR`)."""
    e, nu = material
    o = np.asarray(outline, dtype=float)
    root = o[:, 1].min()
    bottom = root - design.rim
    h = design.module / MESH_PER_MODULE
    width = o[-1, 0] - o[0, 0]
    sides = max(TOOTH_SIDES, math.ceil(TOOTH_RIM_REACH * design.rim / width))
    contacts = [_contact_point(o, height) for height in heights]
    # the loaded tooth with a vertex at each contact point (a node of the mesh: the load's own),
    # each put after its segment's first vertex, in order along the segment
    order = sorted(contacts, key=lambda c: (c[2], c[3]))
    loaded_outline = np.insert(o, [c[2] + 1 for c in order], [c[0] for c in order], axis=0) if order else o
    loaded_outline = loaded_outline[np.r_[True, np.hypot(*np.diff(loaded_outline, axis=0).T) > 1e-9 * design.module]]
    teeth = [o[:-1] + [k * width, 0.0] for k in range(-sides, 0)] + [loaded_outline[:-1]]
    teeth += [o[:-1] + [k * width, 0.0] for k in range(1, sides)] + [o + [sides * width, 0.0]]
    row = np.vstack(teeth)
    first = sides * (len(o) - 1)  # the loaded tooth's first vertex in the row
    count = len(loaded_outline) - 1  # its segments
    pts = [tuple(p) for p in row] + [(row[-1, 0], bottom), (row[0, 0], bottom)]
    geo = [f"h = {_num(h)};"] + [f"Point({i + 1}) = {{{_num(x)}, {_num(y)}, 0, h}};" for i, (x, y) in enumerate(pts)]
    n = len(pts)
    loaded = ", ".join(str(first + i + 1) for i in range(count))
    geo += [f"Line({i + 1}) = {{{i + 1}, {(i + 1) % n + 1}}};" for i in range(n)]
    geo += ["Curve Loop(1) = {" + ", ".join(str(i + 1) for i in range(n)) + "};", "Plane Surface(1) = {1};",
            f"Physical Curve(1) = {{{n - 1}}};", "Physical Surface(3) = {1};",
            f"Field[1] = Distance; Field[1].CurvesList = {{{loaded}}};",
            f"Field[2] = Threshold; Field[2].InField = 1; Field[2].SizeMin = {_num(h)};",
            f"Field[2].SizeMax = {_num(GRADE_FAR * h)}; Field[2].DistMin = {_num(GRADE_NEAR * design.module)};",
            f"Field[2].DistMax = {_num(GRADE_REACH * design.module)};", "Background Field = 2;",
            "Mesh.MeshSizeExtendFromBoundary = 0;", "Mesh.MeshSizeFromPoints = 0;", "Mesh.MeshSizeFromCurvature = 0;"]
    axis = 0.5 * (o[:, 0].min() + o[:, 0].max())
    force = 1.0
    with _folder(workdir) as wd:
        nodes, elements = _mesh(wd, "\n".join(geo))
        ids = np.array(list(nodes))
        xyz = np.array(list(nodes.values()))[:, :2]
        # the loaded tooth's root: element centres within its span, below half its height
        solid = [ids_ for kind, tag, ids_ in elements if tag == 3 and kind in CCX_TYPES]
        centres = np.array([np.mean([nodes[i][:2] for i in ids_[:3]], axis=0) for ids_ in solid])
        half_span = (o[:, 0].max() - o[:, 0].min()) / 2
        zone = ((np.abs(centres[:, 0] - axis) < half_span) & (centres[:, 1] < root + 0.5 * (o[:, 1].max() - root))
                & (centres[:, 1] > root - design.rim / 2))
        cases, steps = [], []
        for height, (point, normal, _, _) in zip(heights, contacts):
            off = np.hypot(*(xyz - point).T)
            node = int(ids[np.argmin(off)])  # the contact point's own node
            probe = int(ids[np.argmin(np.hypot(xyz[:, 0] - axis, xyz[:, 1] - point[1]))])
            load_ = -force * normal  # pressed into the tooth
            steps.append(f"*STEP\n*STATIC\n*CLOAD, OP=NEW\n{node}, 1, {_num(load_[0])}\n{node}, 2, {_num(load_[1])}\n"
                         "*NODE PRINT, NSET=PROBE\nU\n*EL PRINT, ELSET=ROOT\nS\n*END STEP\n")
            clear = zone & (np.hypot(*(centres - point).T) > ROOT_CLEAR * design.module)
            cases.append((height, normal, probe, float(off.min()), set((np.flatnonzero(clear) + 1).tolist())))
        sets = {"HELD": nodes_on(elements, 1), "PROBE": sorted({c[2] for c in cases})}
        write_mesh(os.path.join(wd, "mesh.inp"), nodes, elements, 3, sets,
                   {"ROOT": (np.flatnonzero(zone) + 1).tolist()})
        deck = ("*INCLUDE, INPUT=mesh.inp\n" + _material(e, nu)
                + f"*SOLID SECTION, ELSET=SOLID, MATERIAL=STEEL\n{_num(design.face_width)}\n"
                "*BOUNDARY\nHELD, 1, 2\n" + "".join(steps))
        dat = _run_ccx(wd, deck)
        blocks, stresses = read_steps(dat), read_stresses(dat)
    alphas = np.arccos(np.minimum(1.0, [abs(c[1][0]) for c in cases]))
    heights = np.array(heights, dtype=float)
    formulas = load.tooth_compliance(design, heights, alphas, o, material=material, depth=design.rim)
    bending = tooth_root.root_stress(design, alphas, heights, o)
    out = []
    for (height, normal, probe, miss, clear), u, sigma, alpha, formula, bend \
            in zip(cases, blocks, stresses, alphas, formulas, bending):
        peak, element = _largest_principal(sigma, clear)
        at = centres[element - 1] - [axis, root]
        out.append({"fem": -float(np.dot(u[probe][:2], normal)) / force, "formula": float(formula),
                    "height_mm": float(height), "alpha_deg": math.degrees(alpha), "elements": len(elements),
                    "load_node_off_mm": miss, "teeth": 2 * sides + 1,
                    "root_stress": {"fem": peak / force, "formula": float(bend),
                                    "at_mm": [float(at[0]), float(at[1])]}})
    return out


def _largest_principal(stresses, elements):
    """(the largest principal stress (MPa) over the integration points of ``elements``
    (plane stress: (sxx + syy) / 2 + sqrt(((sxx - syy) / 2)^2 + sxy^2)), the element
    that holds it)."""
    keys = [k for k in stresses if k in elements]
    rows = np.array([v for k in keys for v in stresses[k]])
    owner = np.repeat(keys, [len(stresses[k]) for k in keys])
    sxx, syy, sxy = rows.T
    principal = (sxx + syy) / 2 + np.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2)
    i = int(np.argmax(principal))
    return float(principal[i]), int(owner[i])


def _folder(workdir):
    if workdir:
        os.makedirs(workdir, exist_ok=True)
        return _Keep(workdir)
    return tempfile.TemporaryDirectory(prefix="freecad-harmonic-fem-")


class _Keep:
    def __init__(self, path):
        self.path = path

    def __enter__(self):
        return self.path

    def __exit__(self, *exc):
        return False
