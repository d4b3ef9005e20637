"""Flexspline stress benchmark: the default design's analysis (toothed ring, one face
width) with the default and the coarse mesh, and the plain-ring check; prints the
stages' times (Gmsh, CalculiX input, CalculiX, results) and the mesh sizes.

    /usr/bin/python3 benchmarks/bench_stress.py        (FreeCAD 0.20 on the host)
    python3 benchmarks/bench_stress.py                 (FreeCAD 1.0 in the chroot)
"""
import os
import platform
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from freecad_harmonic.cad import freecad_path  # noqa: E402

App = freecad_path.ensure()
from freecad_harmonic.cad import bodies, fem  # noqa: E402
from freecad_harmonic.core import Design, run_design, stress  # noqa: E402


def main():
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, FreeCAD {'.'.join(App.Version()[:3])}, "
          f"{time.strftime('%Y-%m-%d')}")
    d = Design()
    result = run_design(d)
    curve = bodies.tooth_curve(result.outline, 0.02 * d.module, d.r_m, d.module)
    for model, mesh in (("toothed", "default"), ("toothed", "coarse"), ("plain", "default"), ("plain", "coarse")):
        doc = App.newDocument("bench")
        with tempfile.TemporaryDirectory() as work:
            t = time.perf_counter()
            _, fig, _ = fem.analyse(doc, d, result if model == "toothed" else None,
                                    curve if model == "toothed" else None,
                                    stress.StressSettings(model=model, mesh=mesh), work)
            wall = time.perf_counter() - t
        App.closeDocument(doc.Name)
        tm = fig["timings"]
        extra = ""
        if model == "plain":
            extra = f", thin-ring check ratio {fig['ring_theory']['check']['ratio']:.4f}"
        print(f"{model} ring, {mesh} mesh: {fig['nodes']} nodes, {fig['elements']} C3D10 | section "
              f"{tm['section']:.1f} s, Gmsh {tm['mesh']:.1f} s, input {tm['input']:.1f} s, CalculiX "
              f"{tm['solve']:.1f} s, results {tm['results']:.1f} s | total {wall:.1f} s; von Mises "
              f"{fig['von_mises']['value']:.1f} MPa at the {fig['von_mises']['where']}{extra}")


if __name__ == "__main__":
    main()
