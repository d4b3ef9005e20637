"""FreeCAD's import of CalculiX's results with its per-node steps vectorised.

FreeCAD's importer (femtools.ccxtools load_results -> feminout.importCcxFrdResults)
adds to the result object, node by node in Python, the displacement lengths
|u|, the von Mises stress

    sigma_v = sqrt(3/2 |s - p|^2 + 3 |tau|^2),   p = (s_xx + s_yy + s_zz) / 3,

(s the normal stresses, tau the shear stresses), and the principal stresses (the
eigenvalues of the stress tensor, largest first) with the largest shear
(sigma_1 - sigma_3) / 2: 5.5 s of the 7.7 s the results took on the default toothed
ring (101,907 nodes). :func:`vectorised` puts numpy versions of those three steps in
place while the import runs (the same formulas; the same values to rounding, a test
holds them against FreeCAD's own on every node) and FreeCAD's back afterwards. With a
nonlinear material (FreeCAD 1.0 then also adds its critical strain ratio) FreeCAD's own
principal-stress step runs.
"""
import contextlib

import numpy as np

#: the stress components of a result object, in the order of FreeCAD's tensors
STRESS = ("NodeStressXX", "NodeStressYY", "NodeStressZZ", "NodeStressXY", "NodeStressXZ", "NodeStressYZ")


def tensors(res):
    """(n, 6) the nodal stresses of a result object (MPa)."""
    return np.column_stack([np.asarray(getattr(res, name), dtype=float) for name in STRESS])


def von_mises(s):
    """sigma_v (n,) of stresses s (n, 6) in FreeCAD's order."""
    normal, shear = s[:, :3], s[:, 3:]
    deviation = normal - normal.mean(axis=1, keepdims=True)
    return np.sqrt(1.5 * np.einsum("ij,ij->i", deviation, deviation) + 3.0 * np.einsum("ij,ij->i", shear, shear))


def principal(s):
    """(sigma_1, sigma_2, sigma_3, (sigma_1 - sigma_3) / 2), each (n,), largest first, of
    stresses s (n, 6) in FreeCAD's order (xx, yy, zz, xy, xz, yz); NaN for a node
    with a NaN component, as FreeCAD gives."""
    xx, yy, zz, xy, xz, yz = s.T
    sigma = np.stack([np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1), np.stack([xz, yz, zz], -1)], -2)
    bad = np.isnan(s).any(axis=1)
    values = np.full((len(s), 3), np.nan)
    if (~bad).any():
        values[~bad] = np.linalg.eigvalsh(sigma[~bad])[:, ::-1]
    return values[:, 0], values[:, 1], values[:, 2], (values[:, 0] - values[:, 2]) / 2.0


def _add_disp_apps(res):
    u = np.array([[v.x, v.y, v.z] for v in res.DisplacementVectors], dtype=float).reshape(-1, 3)
    res.DisplacementLengths = np.sqrt(np.einsum("ij,ij->i", u, u)).tolist()
    return res


def _add_von_mises(res):
    res.vonMises = von_mises(tensors(res)).tolist()
    return res


def _principal_step(original):
    def add_principal_stress_std(res):
        import FreeCAD
        doc = FreeCAD.ActiveDocument
        if doc is not None and doc.getObject("MaterialMechanicalNonlinear"):
            return original(res)
        first, second, third, shear = principal(tensors(res))
        res.PrincipalMax, res.PrincipalMed, res.PrincipalMin = first.tolist(), second.tolist(), third.tolist()
        res.MaxShear = shear.tolist()
        return res
    return add_principal_stress_std


@contextlib.contextmanager
def vectorised():
    """FreeCAD's result steps (femresult.resulttools add_disp_apps, add_von_mises,
    add_principal_stress_std) replaced by the numpy ones of this module inside the
    block, FreeCAD's own restored after it."""
    from femresult import resulttools
    names = ("add_disp_apps", "add_von_mises", "add_principal_stress_std")
    saved = {name: getattr(resulttools, name) for name in names}
    resulttools.add_disp_apps = _add_disp_apps
    resulttools.add_von_mises = _add_von_mises
    resulttools.add_principal_stress_std = _principal_step(saved["add_principal_stress_std"])
    try:
        yield
    finally:
        for name, fn in saved.items():
            setattr(resulttools, name, fn)
