"""The FEM's text, without FreeCAD: the Gmsh script of the swept flexspline section,
the wave generator's lines put into CalculiX's input, and the readers of CalculiX's
files (cad.fem builds the FreeCAD FEM objects around them).

Gmsh (:func:`gmsh_sweep`): the cross-section (section.brep) is meshed in its plane
with sizes between h / 8 and h, finer where the outline curves (16 elements per full
turn of the boundary), then swept along the face width in layers (Extrude ... Layers,
graded towards the free end), second-order (Mesh.ElementOrder 2, straight-sided) and
saved as UNV.

CalculiX (:func:`inject`): the node set and *TRANSFORM of the bore go before the first
*STEP, the bore's boundary lines at the end of the last step. Its ASCII result file
(.frd, :func:`read_frd_stress`): block " -4  STRESS", one " -1" record per node, the
node id in columns 4-13 and six 12-column values xx, yy, zz, xy, yz, zx.
"""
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


def mid_plane_triangles(inp_path, ids, xyz, z=0.0):
    """Corner-node triangles (indices into ``ids``) of the tetrahedra's faces that lie
    in the plane at height z, read from the C3D10 elements of the CalculiX input."""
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
    corners = index[np.array(rows)]
    on = np.abs(xyz[corners, 2] - z) <= 1e-9 * max(1.0, float(np.abs(xyz[:, 2]).max()))
    tri = []
    for drop in range(4):  # the face opposite corner `drop`
        keep = [k for k in range(4) if k != drop]
        sel = on[:, keep].all(axis=1)
        tri.append(corners[sel][:, keep])
    return np.vstack(tri)


