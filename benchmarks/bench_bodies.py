"""Bodies and checks on the default design: recompute with each body type, the
circular-spline STEP read and check, the interference check at three angles.

    /usr/bin/python3 benchmarks/bench_bodies.py        (FreeCAD 0.20 on the host)
    python3 benchmarks/bench_bodies.py                 (FreeCAD 1.0 in the chroot)
"""
import os
import platform
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from freecad_harmonic.cad import make_harmonic_drive  # noqa: E402
import FreeCAD as App  # noqa: E402
import Part  # noqa: E402


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def main():
    print(f"FreeCAD {'.'.join(App.Version()[:3])}, Python {platform.python_version()}, {os.cpu_count()} cores")
    for body in ("ring", "cup", "hat"):
        doc = App.newDocument("bench")
        drive, t = timed(lambda: make_harmonic_drive(doc, BodyType=body, Sections=1 if body == "ring" else 3,
                                                     ShowFlexspline=True, ShowWaveGenerator=True))
        fs = doc.getObject(drive.FlexsplineBody).Shape
        print(f"{body}: first recompute (engine, solids, bodies) {t:.2f} s; flexspline {len(fs.Faces)} faces, "
              f"valid {fs.isValid()}")
        found, t = timed(lambda: drive.Proxy.interference(drive))
        print(f"  interference at {[round(f.angle_deg, 3) for f in found]} deg: "
              f"{max(f.volume for f in found):.3g} mm^3 in {t:.2f} s")
        with tempfile.TemporaryDirectory() as tmp:
            for name, shape in (("circular spline", drive.Shape), ("flexspline", fs)):
                path = os.path.join(tmp, "x.step")
                shape.exportStep(path)
                back, t_read = timed(lambda: Part.read(path))
                ok, t_valid = timed(back.isValid)
                if body == "ring" or name == "flexspline":
                    print(f"  {name}.step: read {t_read:.2f} s, isValid {ok} {t_valid:.2f} s, "
                          f"{len(back.Faces)} faces")
        App.closeDocument(doc.Name)


if __name__ == "__main__":
    main()
