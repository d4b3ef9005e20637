"""The FEM's text, without FreeCAD: the Gmsh script of the swept flexspline section,
the wave generator's lines put into CalculiX's input, and the readers of CalculiX's
files (cad.fem builds the FreeCAD FEM objects around them).

Gmsh (:func:`gmsh_sweep`): the cross-section (section.brep) is meshed in its plane
with sizes between h / 8 and h, finer where the outline curves (16 elements per full
turn of the boundary), then swept along the face width in layers (Extrude ... Layers,
graded towards the free end), second-order (Mesh.ElementOrder 2, straight-sided) and
saved as UNV.

CalculiX (:func:`inject`): the node set and *TRANSFORM of the bore go before the first
*STEP, the bore's boundary lines at the end of the last step. Its log, written line by
line, says where it is (:func:`solve_stage`, :func:`solve_share`: the progress bar).
Its ASCII result file (.frd, :func:`read_frd_stress`): block " -4  STRESS", one " -1"
record per node, the node id in columns 4-13 and six 12-column values xx, yy, zz, xy,
yz, zx.
"""
import math
from collections import namedtuple

import numpy as np

from .errors import DesignError


def gmsh_sweep(h, half_width, first, layers, grading, threads=1):
    """The Gmsh script (text) that meshes section.brep and sweeps it over z = 0 ..
    ``half_width`` (mm) in ``first`` then ``layers - first`` layers at the relative
    heights ``grading`` ("0.6, 1": the first block up to 0.6 of the width), element
    size h (mm) in the plane; it writes mesh.unv."""
    return f"""// Flexspline cross-section swept along half the face width (freecad-harmonic)
SetFactory("OpenCASCADE");
Merge "section.brep";
General.NumThreads = {int(threads)};
Mesh.MeshSizeMax = {float(h)!r};
Mesh.MeshSizeMin = {float(h) / 8!r};
Mesh.MeshSizeFromCurvature = 16;
Mesh.ElementOrder = 2;
Mesh.SecondOrderLinear = 1;
Extrude {{0, 0, {float(half_width)!r}}} {{ Surface{{:}}; Layers{{ {{{first}, {layers - first}}}, {{{grading}}} }}; }}
Physical Volume("Flexspline") = Volume{{:}};
Mesh 3;
Mesh.Format = 2;
Save "mesh.unv";
"""


def inject(path, model, step):
    """Put the wave generator's lines into FreeCAD's CalculiX input: the node set and
    transform before the step, the boundary lines at the step's end."""
    with open(path) as f:
        lines = f.read().splitlines()
    first_step = next(i for i, line in enumerate(lines) if line.upper().startswith("*STEP"))
    end_step = max(i for i, line in enumerate(lines) if line.upper().startswith("*END STEP"))
    lines = lines[:first_step] + model + lines[first_step:end_step] + step + lines[end_step:]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def read_frd_stress(path):
    """Nodal stresses of CalculiX's .frd (ASCII): node ids (n,) and tensors (n, 6) in
    the order xx, yy, zz, xy, yz, zx (MPa). Read here with numpy, column by column,
    because only the figures need them (FreeCAD's importer builds its result object
    beside)."""
    ids, rows = [], []
    with open(path) as f:
        inside = False
        for line in f:
            if line.startswith(" -4  STRESS"):
                inside = True
                continue
            if inside:
                if line.startswith(" -3"):
                    break
                if line.startswith(" -1"):
                    ids.append(int(line[3:13]))
                    rows.append([float(line[13 + 12 * k:25 + 12 * k]) for k in range(6)])
    if not ids:
        raise DesignError("stress", "CalculiX wrote no stresses")
    return np.array(ids), np.array(rows)


def corner_tetrahedra(inp_path, ids):
    """The C3D10 elements of a CalculiX input as corner-node tetrahedra (m, 4), indices
    into ``ids`` (the node ids in the order of the arrays they index)."""
    rows = []
    with open(inp_path) as f:
        inside = False
        for line in f:
            if line.startswith("*"):
                inside = line.upper().startswith("*ELEMENT") and "C3D10" in line.upper()
                continue
            if inside and line.strip():
                rows.append([int(v) for v in line.split(",")[1:5]])
    index = np.full(int(ids.max()) + 1, -1)
    index[ids] = np.arange(len(ids))
    return index[np.array(rows)]


def boundary_triangles(tetrahedra, xyz):
    """The outside of a tetrahedral mesh: the corner faces (k, 3) that belong to one
    tetrahedron only (an inner face is shared by two), each ordered so that its normal
    (p1 - p0) x (p2 - p0) points away from the fourth corner of its tetrahedron."""
    opposite = [(0, [1, 2, 3]), (1, [0, 3, 2]), (2, [0, 1, 3]), (3, [0, 2, 1])]
    faces = np.concatenate([tetrahedra[:, keep] for _, keep in opposite])
    apex = np.concatenate([tetrahedra[:, k] for k, _ in opposite])
    _, first, count = np.unique(np.sort(faces, axis=1), axis=0, return_index=True, return_counts=True)
    outer = first[count == 1]
    faces, apex = faces[outer], apex[outer]
    p0, p1, p2 = xyz[faces[:, 0]], xyz[faces[:, 1]], xyz[faces[:, 2]]
    inward = np.einsum("ij,ij->i", np.cross(p1 - p0, p2 - p0), xyz[apex] - p0) > 0
    faces[inward] = faces[inward][:, [0, 2, 1]]
    return faces


def mid_plane_triangles(corners, xyz, z=0.0):
    """Corner-node triangles (indices into xyz) of the faces of the tetrahedra
    ``corners`` (:func:`corner_tetrahedra`) that lie in the plane at height z."""
    on = np.abs(xyz[corners, 2] - z) <= 1e-9 * max(1.0, float(np.abs(xyz[:, 2]).max()))
    tri = []
    for drop in range(4):  # the face opposite corner `drop`
        keep = [k for k in range(4) if k != drop]
        sel = on[:, keep].all(axis=1)
        tri.append(corners[sel][:, keep])
    return np.vstack(tri)


#: CalculiX's log lines, in the order it writes them, and the share of the solve each
#: starts (the second "for the stress calculation" follows the factoring: the stresses)
MILESTONES = [("STEP", 0.02, "reading the model"),
              ("Decascading the MPC", 0.05, "the wave generator's constraints"),
              ("Determining the structure of the matrix", 0.08, "the structure of the matrix"),
              ("stiffness/mass contributions", 0.2, "the stiffness matrix"),
              ("Factoring the system of equations", 0.3, "factoring the equations"),
              ("for the stress calculation", 0.92, "the stresses"),
              ("Job finished", 1.0, "done")]
#: factoring time (s) of spooles on one core, per (nonzero matrix entries)^1.5: measured
#: on this project's meshes (2.2e6 entries: 2.7 s; 12.1e6: 43 s on 2 cores, 2026-12-21)
FACTOR_SECONDS = 8e-10

Stage = namedtuple("Stage", "start end words equations nonzeros")


def solve_stage(text):
    """Where CalculiX is, from its log so far (run line-buffered): Stage(start, end
    share of the solve, what it does in words, equations, nonzero entries; None until
    printed)."""
    at, pos = -1, 0  # the milestone reached, searched in order (the stress line comes twice)
    for k, (marker, _, _) in enumerate(MILESTONES):
        found = text.find(marker, pos)
        if found < 0:
            break
        at, pos = k, found + len(marker)
    if at < 0:
        return Stage(0.0, MILESTONES[0][1], "starting", None, None)
    numbers = {}
    for name, label in (("equations", "number of equations"),
                        ("nonzeros", "number of nonzero lower triangular matrix elements")):
        found = text.find(label)
        if found >= 0:
            rest = text[found + len(label):].split()
            numbers[name] = int(rest[0]) if rest and rest[0].isdigit() else None
    end = MILESTONES[at + 1][1] if at + 1 < len(MILESTONES) else 1.0
    return Stage(MILESTONES[at][1], end, MILESTONES[at][2], numbers.get("equations"), numbers.get("nonzeros"))


def solve_share(stage, seconds, threads=1):
    """The share (0..1) of the solve done, ``seconds`` into ``stage``: its start, then
    towards its end as 1 - exp(-t / tau), tau the factoring's expected time
    FACTOR_SECONDS nonzeros^1.5 / threads (5 s for the other stages): it never stops
    moving and never reaches the next stage before CalculiX does."""
    tau = 5.0
    if stage.words == "factoring the equations" and stage.nonzeros:
        tau = max(FACTOR_SECONDS * stage.nonzeros ** 1.5 / max(threads, 1), 1.0)
    return stage.start + (stage.end - stage.start) * (1.0 - math.exp(-max(seconds, 0.0) / tau)) * 0.95
