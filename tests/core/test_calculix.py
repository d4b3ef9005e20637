"""The FEM's text without FreeCAD (core.calculix): the Gmsh script carries its sizes
and layers, the wave generator's lines land before the first step and at the end of
the last, the .frd reader reads fixed columns (negative numbers touching), and the
mid-plane triangles of two tetrahedra are the faces that lie in the plane."""
import numpy as np
import pytest

from freecad_harmonic.core import calculix
from freecad_harmonic.core.errors import Cancelled, DesignError
from freecad_harmonic.core.runner import Cancelled as RunnerCancelled


def test_one_cancelled_class():
    assert RunnerCancelled is Cancelled


def test_the_gmsh_script_holds_its_sizes_and_layers():
    text = calculix.gmsh_sweep(0.05, 2.5, 3, 6, "0.6, 1", threads=2)
    assert "Mesh.MeshSizeMax = 0.05;" in text and "Mesh.MeshSizeMin = 0.00625;" in text
    assert "Extrude {0, 0, 2.5} { Surface{:}; Layers{ {3, 3}, {0.6, 1} }; }" in text
    assert "General.NumThreads = 2;" in text and text.rstrip().endswith('Save "mesh.unv";')


def test_inject_puts_the_model_before_the_first_step_and_the_boundary_at_the_last_end(tmp_path):
    path = tmp_path / "job.inp"
    path.write_text("*NODE\n1, 0, 0, 0\n*STEP\n*STATIC\n*END STEP\n*STEP\n*STATIC\n*End Step\n")
    calculix.inject(str(path), ["*NSET,NSET=BORE", "1"], ["*BOUNDARY", "1, 1, 1, 0.01"])
    lines = path.read_text().splitlines()
    assert lines.index("*NSET,NSET=BORE") < lines.index("*STEP")
    assert lines[-3:] == ["*BOUNDARY", "1, 1, 1, 0.01", "*End Step"]


def _frd_line(node, values):
    return " -1" + f"{node:10d}" + "".join(f"{v:12.5E}" for v in values)


def test_the_frd_reader_reads_fixed_columns(tmp_path):
    rows = {7: [-1.5e2, 2.0, -3.25e-3, 4.0, -5.0, 6.0e1], 12: [1.0, -2.0, 3.0, -4.0, 5.0, -6.0]}
    text = [" -4  DISP        4    1", _frd_line(7, [0, 0, 0, 0, 0, 0]), " -3",
            " -4  STRESS      6    1"] + [_frd_line(n, v) for n, v in rows.items()] + [" -3"]
    path = tmp_path / "job.frd"
    path.write_text("\n".join(text) + "\n")
    ids, tensor = calculix.read_frd_stress(str(path))
    assert list(ids) == [7, 12]
    assert tensor == pytest.approx(np.array(list(rows.values())), rel=1e-5)
    path.write_text(" -4  DISP        4    1\n -3\n")
    with pytest.raises(DesignError, match="no stresses"):
        calculix.read_frd_stress(str(path))


def test_mid_plane_triangles_are_the_faces_in_the_plane(tmp_path):
    # one tetrahedron has its face 1-2-3 in z = 0; the other touches the plane along
    # its edge 1-2 only (one corner above, one below): no face of it is in the plane
    xyz = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, 1, -1]], float)
    ids = np.array([1, 2, 3, 4, 5, 6])
    mids = ", ".join(["9"] * 6)
    path = tmp_path / "job.inp"
    path.write_text(f"*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=C3D10, ELSET=E\n1, 1, 2, 3, 4, {mids}\n"
                    f"2, 1, 2, 5, 6, {mids}\n*STEP\n")
    tri = calculix.mid_plane_triangles(calculix.corner_tetrahedra(str(path), ids), xyz, z=0.0)
    assert sorted(map(sorted, tri.tolist())) == [[0, 1, 2]]


LOG = """ STEP            1
 Static analysis was selected
 Decascading the MPC's
 Determining the structure of the matrix:
 number of equations
 67223
 number of nonzero lower triangular matrix elements
 2247248
 Using up to 2 cpu(s) for the stress calculation.
 Using up to 2 cpu(s) for the symmetric stiffness/mass contributions.
 Factoring the system of equations using the symmetric spooles solver
 Using up to 2 cpu(s) for spooles.
 Using up to 2 cpu(s) for the stress calculation.
 Job finished
"""


def test_the_solve_stage_follows_the_log_line_by_line():
    """Cut after each line, the log gives stages in order, their shares never going
    back; the first 'stress calculation' line (before the factoring) is not the
    stresses; the counts are read."""
    lines = LOG.splitlines(keepends=True)
    stages = [calculix.solve_stage("".join(lines[:k])) for k in range(len(lines) + 1)]
    starts = [s.start for s in stages]
    assert starts == sorted(starts) and starts[0] == 0.0 and starts[-1] == 1.0
    assert stages[0].words == "starting"
    before_factoring = calculix.solve_stage("".join(lines[:9]))
    assert before_factoring.words == "the structure of the matrix"
    factoring = calculix.solve_stage("".join(lines[:12]))
    assert factoring.words == "factoring the equations" and (factoring.equations, factoring.nonzeros) == (67223, 2247248)
    assert calculix.solve_stage("".join(lines[:13])).words == "the stresses"


def test_the_share_moves_within_its_stage_and_never_reaches_the_next():
    stage = calculix.solve_stage(LOG.split(" Using up to 2 cpu(s) for spooles")[0])
    shares = [calculix.solve_share(stage, t, threads=2) for t in (0, 1, 5, 30, 1e4)]
    assert shares[0] == stage.start and all(a < b for a, b in zip(shares, shares[1:]))
    assert shares[-1] < stage.end


def _kuhn_box(nx, ny, nz, sizes):
    """A box of nx x ny x nz cells of sizes (a, b, c), each cell cut into the six
    tetrahedra of Kuhn's triangulation (shared faces match across cells), corners
    shuffled in each tetrahedron so that orientation is not given away."""
    a, b, c = sizes
    grid = np.stack(np.meshgrid(np.arange(nx + 1) * a / nx, np.arange(ny + 1) * b / ny,
                                np.arange(nz + 1) * c / nz, indexing="ij"), -1).reshape(-1, 3)

    def node(i, j, k):
        return (i * (ny + 1) + j) * (nz + 1) + k

    rng = np.random.default_rng(7)
    tets = []
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                for order in ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)):
                    p = [0, 0, 0]
                    path = [node(i, j, k)]
                    for axis in order:  # one step along each axis: a monotone path of the cube
                        p[axis] += 1
                        path.append(node(i + p[0], j + p[1], k + p[2]))
                    tets.append(rng.permutation(path))
    return grid, np.array(tets)


@pytest.mark.parametrize("cells, sizes", [((1, 1, 1), (1.0, 1.0, 1.0)), ((3, 2, 4), (2.0, 0.5, 1.5))])
def test_the_outside_of_a_meshed_box_is_its_surface_turned_out(cells, sizes):
    """Against the box itself: the outside triangles cover its six faces (area
    2 (ab + bc + ca), two triangles per face of a boundary cell), each lies on a face
    of the box with its normal pointing out, and the divergence theorem over them gives
    the box's volume abc."""
    xyz, tets = _kuhn_box(*cells, sizes)
    tri = calculix.boundary_triangles(tets, xyz)
    nx, ny, nz = cells
    a, b, c = sizes
    assert len(tri) == 4 * (nx * ny + ny * nz + nz * nx)
    p0, p1, p2 = xyz[tri[:, 0]], xyz[tri[:, 1]], xyz[tri[:, 2]]
    n = np.cross(p1 - p0, p2 - p0) / 2  # area-weighted normals
    assert np.linalg.norm(n, axis=1).sum() == pytest.approx(2 * (a * b + b * c + c * a))
    centroid = (p0 + p1 + p2) / 3
    assert np.all(np.einsum("ij,ij->i", n, centroid - np.array(sizes) / 2) > 0)  # outward
    assert np.einsum("ij,ij->", n, centroid) / 3 == pytest.approx(a * b * c)


def test_the_vtu_holds_the_surface_and_its_stresses_in_mpa(tmp_path):
    """The file read back with an XML parser: the nodes the triangles use, renumbered,
    and at each the von Mises and largest principal stress of its tensor (a uniaxial
    100 MPa: both 100; pure shear 50 MPa: sqrt(3) x 50 and 50)."""
    import xml.etree.ElementTree as ET
    from freecad_harmonic.report import stress_vtu

    xyz, tets = _kuhn_box(1, 1, 1, (1.0, 1.0, 1.0))
    tri = calculix.boundary_triangles(tets, xyz)
    tensor = np.zeros((len(xyz), 6))
    tensor[::2, 0] = 100.0  # uniaxial
    tensor[1::2, 3] = 50.0  # shear
    path = stress_vtu.write(str(tmp_path / "s.vtu"), xyz, tensor, tri)
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    arrays = {a.get("Name"): np.array(a.text.split(), dtype=float) for a in piece.iter("DataArray")}
    used = np.unique(tri)
    assert int(piece.get("NumberOfPoints")) == len(used) and int(piece.get("NumberOfCells")) == len(tri)
    assert np.allclose(arrays["Points"].reshape(-1, 3), xyz[used])
    vm = arrays["von Mises stress (MPa)"]
    shear = used % 2 == 1
    assert np.allclose(vm[~shear], 100.0) and np.allclose(vm[shear], 50.0 * np.sqrt(3))
    assert np.allclose(arrays["largest principal stress (MPa)"][shear], 50.0)
    assert np.array_equal(np.sort(np.unique(arrays["connectivity"])), np.arange(len(used)))
