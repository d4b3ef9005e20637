"""The flexspline's stressed surface as a VTK file (XML UnstructuredGrid, ASCII): the
outside triangles of the FEM mesh with the von Mises and the largest principal stress
at every node, in MPa. FreeCAD's result pipeline converts CalculiX's MPa into Pa for
its colour bar; a pipeline read from this file shows MPa (gui.stress), and ParaView
reads it as it is."""
import numpy as np

from ..core import stress

#: the point fields written, by name: what the colour bar and the Field list show
FIELDS = ("von Mises stress (MPa)", "largest principal stress (MPa)")
#: VTK's cell type of a linear triangle
VTK_TRIANGLE = 5


def _array(name, values, components=1, kind="Float64"):
    text = " ".join(f"{v:.9g}" for v in np.ravel(values))
    return (f'<DataArray type="{kind}" Name="{name}" NumberOfComponents="{components}" format="ascii">'
            f"{text}</DataArray>")


def write(path, points, tensor, triangles):
    """Write the surface ``triangles`` (k, 3: indices into points) over ``points`` (n, 3
    mm) with the stresses of ``tensor`` (n, 6 MPa, CalculiX's order) at the nodes they
    use; returns the path."""
    used = np.unique(triangles)
    renumber = np.full(len(points), -1)
    renumber[used] = np.arange(len(used))
    cells = renumber[triangles]
    values = (stress.von_mises(tensor[used]), stress.principal_max(tensor[used]))
    k = len(cells)
    body = [
        '<?xml version="1.0"?>',
        '<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">',
        "<UnstructuredGrid>",
        f'<Piece NumberOfPoints="{len(used)}" NumberOfCells="{k}">',
        "<PointData>" + "".join(_array(n, v) for n, v in zip(FIELDS, values)) + "</PointData>",
        "<Points>" + _array("Points", points[used], 3) + "</Points>",
        "<Cells>" + _array("connectivity", cells, 1, "Int64") + _array("offsets", 3 * np.arange(1, k + 1), 1, "Int64")
        + _array("types", np.full(k, VTK_TRIANGLE), 1, "UInt8") + "</Cells>",
        "</Piece>", "</UnstructuredGrid>", "</VTKFile>",
    ]
    with open(path, "w") as f:
        f.write("\n".join(body) + "\n")
    return path
