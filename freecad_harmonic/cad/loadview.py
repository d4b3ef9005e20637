"""The flexspline's teeth by their load: one flat face per flexspline tooth, placed
as the kinematics places it (wave generator at 0, the load analysis' instant), on the
drive's front face, with the force of every pair (the drive's ToothForces at its
LoadTorque) for the GUI to colour (:mod:`freecad_harmonic.gui.loadcolours`).

The object is a Part::Feature named ``<drive>_ToothLoads``, made once and updated on
each call; its ``ToothForces`` (N) follow the face order (tooth 0 at the major axis,
then clockwise, as core.load numbers them).
"""
import FreeCAD as App
import Part

from ..core.flexspline import place_points, tooth_poses
from ..core.kinematics import wave_generator
from . import children, feature

#: the faces stand this far (mm) in front of the circular spline's front face
LIFT = 0.01


def tooth_faces(design, outline, z=0.0):
    """A compound of Z_F planar faces at height z (mm): each tooth's outline, closed by
    its root chord, where the kinematics puts it at wave-generator progress 0."""
    x, y = place_points(outline, tooth_poses(design, wave_generator(design)))
    faces = []
    for xs, ys in zip(x, y):
        pts = [App.Vector(float(a), float(b), z) for a, b in zip(xs, ys)]
        faces.append(Part.Face(Part.makePolygon(pts + [pts[0]])))
    return Part.Compound(faces)  # Part.makeCompound of these faces ends the process on FreeCAD 1.0


def make(drive):
    """The drive's ToothLoads object (made or updated) after a recompute of the drive."""
    doc = drive.Document
    if drive.isDerivedFrom("Part::FeaturePython") and drive.MustExecute:
        doc.recompute()
    result = drive.Proxy.result(drive)
    name = drive.Name + "_ToothLoads"
    obj = doc.getObject(name)
    if obj is None:
        obj = doc.addObject("Part::Feature", name)
        obj.Label = f"{drive.Label} tooth loads"
        obj.addProperty("App::PropertyFloatList", "ToothForces", "Load", "force of each tooth's pair (N)")
        obj.addProperty("App::PropertyFloat", "LoadTorque", "Load", "torque of the forces (N m)")
        children.adopt(drive, obj)
    obj.Shape = tooth_faces(result.design, result.outline, feature.built_width(drive, result.design) + LIFT)
    obj.Placement = drive.Placement
    obj.ToothForces = list(drive.ToothForces)
    obj.LoadTorque = drive.LoadTorque
    return obj
