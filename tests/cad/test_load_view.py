"""The drive's load figures as read-only properties (Load group) and the tooth-load
view: the forces balance the LoadTorque through the pairs' lever arms, the properties
follow LoadTorque, a nonsense LoadTorque keeps the shape and says so in Status, and
the view has one face per flexspline tooth where the kinematics places it."""
import math

import numpy as np
import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.core import coning, load, ratings
from freecad_harmonic.cad import loadview, schema


def test_load_properties_balance_the_torque_and_are_outputs(drive, doc):
    doc.recompute()
    result = drive.Proxy.result(drive)
    d = result.design
    pairs = load.pairs_at(d, result.outline, coning.working_curves(result))
    forces = np.array(drive.ToothForces)
    assert len(forces) == d.z_flex and np.all(forces >= 0)
    assert np.sum(forces * pairs.arm) == pytest.approx(drive.LoadTorque * 1e3, rel=1e-9)
    assert drive.MaxToothForce == pytest.approx(forces.max()) and drive.LoadedPairs == int((forces > 0).sum())
    assert 0 < drive.RatedTorque <= drive.RatchetingTorque / 2 + 1e-9
    assert drive.RatedTorqueLimit in ("ratcheting", "buckling", "fatigue", "contact")
    # the fatigue limit is the rating's (a bisection to 1e-4: Goodman's factor 1 there)
    mesh = ratings.mesh_of(result)
    assert drive.FatigueLimit * 1e3 == pytest.approx(mesh.rating()["limits"]["fatigue"], rel=1e-9)
    assert mesh.fatigue(drive.FatigueLimit * 1e3) == pytest.approx(ratings.SAFETY["fatigue"], rel=1e-3)
    assert drive.LoadUnchecked == []
    for name, *_ in schema.LOAD_OUTPUTS:
        assert drive.getEditorMode(name) == ["ReadOnly"]
    before = drive.MaxToothForce
    drive.LoadTorque = 2 * drive.LoadTorque
    doc.recompute()
    assert drive.MaxToothForce > before
    volume = drive.Shape.Volume
    drive.LoadTorque = float("nan")
    doc.recompute()
    assert "LoadTorque" in drive.Status and drive.Shape.Volume == pytest.approx(volume)
    assert drive.ToothForces == []


def test_tooth_load_view_has_a_face_per_tooth_where_the_teeth_are(drive, doc):
    doc.recompute()
    view = loadview.make(drive)
    d = drive.Proxy.result(drive).design
    assert len(view.Shape.Faces) == d.z_flex and view.Shape.isValid()
    assert list(view.ToothForces) == list(drive.ToothForces)
    # tooth 0 stands on the major axis (+Y), at the neutral radius plus its own height
    centre = view.Shape.Faces[0].CenterOfMass
    assert abs(math.degrees(math.atan2(centre.x, centre.y))) < 360 / d.z_flex / 2
    assert d.r_m < math.hypot(centre.x, centre.y) < d.r_m + d.w0 + 2.5 * d.module
    assert centre.z == pytest.approx(drive.Shape.BoundBox.ZLength + loadview.LIFT)
    again = loadview.make(drive)
    assert again.Name == view.Name and len(doc.Objects) == len([o for o in doc.Objects])


def test_load_properties_follow_a_face_width_edit_of_a_ring(drive, doc):
    """A ring's engine result is cached across FaceWidth edits (its mesh does not change);
    the load figures must still take the new width: they match a fresh, uncached run."""
    from freecad_harmonic.core import ratings, run_design

    doc.recompute()
    assert drive.Proxy.result(drive).design.body_type == "ring"
    before = drive.TorsionalStiffness
    width = 2 * drive.Proxy.result(drive).design.face_width
    drive.FaceWidth = width
    doc.recompute()
    assert drive.Status.startswith("ok")
    fresh = run_design(drive.Proxy.result(drive).design.replace(face_width=width))
    mesh = ratings.mesh_of(fresh, outer_diameter=drive.OuterDiameter.Value)
    _, forces = mesh.solve(drive.LoadTorque * 1e3)
    # the same solution to 1e-9 of the largest force (two solves of one system agree to that)
    assert np.allclose(drive.ToothForces, forces, rtol=0.0, atol=1e-9 * forces.max())
    assert drive.TorsionalStiffness == pytest.approx(mesh.stiffness() / 1e3, rel=1e-9)
    assert drive.TorsionalStiffness > 1.3 * before  # twice the width: every compliance halves


def test_the_bearings_balls_move_the_ratcheting_not_the_engine(drive, doc):
    """BearingBalls and BallDiameter move no tooth: an edit keeps the engine result and
    gives the ratcheting torque of a fresh run with those balls; balls that do not fit
    are one line in Status naming the key, the figures kept."""
    from freecad_harmonic.core import ratings, run_design

    doc.recompute()
    result = drive.Proxy.result(drive)
    before = drive.RatchetingTorque
    drive.BearingBalls = 16
    drive.BallDiameter = 1.5
    doc.recompute()
    assert drive.Status.startswith("ok") and drive.Proxy.result(drive) is result
    fresh = ratings.mesh_of(run_design(result.design.replace(bearing_balls=16, ball_diameter=1.5)),
                            outer_diameter=drive.OuterDiameter.Value)
    expected = fresh.rating()["ratcheting_torque"] / 1e3
    assert drive.RatchetingTorque == pytest.approx(expected, rel=1e-9)
    assert drive.RatchetingTorque < before  # fewer balls give more
    drive.BearingBalls = 500
    doc.recompute()
    assert drive.Status.startswith("error") and "bearing_balls" in drive.Status and "\n" not in drive.Status
    assert drive.RatchetingTorque == pytest.approx(expected, rel=1e-9)
