"""Engine benchmark: prints its figures (run with /usr/bin/python3 benchmarks/bench_engine.py).

1. The default design and a sharp-cornered custom tooth: median time of each stage.
2. The envelope's cost against positions x outline points (it should be linear).
3. A plain per-point loop of the same polar method (every ray, every position,
   every segment in Python loops) as the baseline, timed on a subset of rays and
   scaled to the full ray count (its cost is linear in the rays).
4. The default command line as a fresh process.
5. Each wave generator: its curve, its poses, the engine.
"""
import os
import platform
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from freecad_harmonic.core import Design, run_design  # noqa: E402
from freecad_harmonic.core.envelope import polar_boundary  # noqa: E402
from freecad_harmonic.core.kinematics import wave_generator  # noqa: E402


def median_ms(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


SHARP = [[-0.30, -0.18], [-0.20, -0.18], [-0.09, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]


def stages(title, d, repeat=15):
    run_design(d)  # warm-up
    runs = [run_design(d).timings for _ in range(repeat)]
    print(f"{title} ({d.steps} sampled positions, {d.rays + 1} rays), median of {repeat} runs:")
    for stage in runs[0]:
        print(f"   {stage:12s} {statistics.median(r[stage] for r in runs) * 1e3:8.1f} ms")
    print(f"   run_design, all of it (the omega* band's ends, the workshop figures): "
          f"{median_ms(lambda: run_design(d), repeat):.1f} ms")


def default_design():
    stages("1. default design (m = 0.2, Z_F = 200, Z_R = 202, omega* = 1, double arc)", Design())
    stages("1b. sharp-cornered custom tooth (5 straight segments, default gear)",
           Design.from_dict({"tooth": {"form": "custom", "points": SHARP}}))


def wave_generators(repeat=7):
    """5. Each wave generator: building its curve (perimeter solve, cold: the lru cache
    cleared), 100,001 poses, and the whole engine on the default design."""
    from freecad_harmonic.core import kinematics

    print("5. wave generators on the default design: curve build (cold), 100,001 poses, engine (median):")
    phi = np.linspace(-np.pi, np.pi, 100001)
    for kind in ("ellipse", "cosine", "cam", "cam_polynomial", "two_rollers", "four_rollers", "disc"):
        d = Design(wave_generator=kind)

        def build():
            kinematics._curve_quarter.cache_clear()
            kinematics._curve.cache_clear()
            return wave_generator(d)
        wg = build()
        totals = [run_design(d).timings["total"] for _ in range(3)]
        print(f"   {kind:15s} build {median_ms(build, repeat):7.1f} ms   poses {median_ms(lambda: wg.pose(phi), repeat):7.1f} ms"
              f"   engine (nominal omega*) {1e3 * statistics.median(totals):6.0f} ms"
              f"   run_design with the omega* band {median_ms(lambda: run_design(d), 3):6.0f} ms")


def cli_process(repeat=7):
    """The README's first command as a fresh process, PNGs included."""
    import subprocess
    import tempfile
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    def run(env):
        times = []
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(repeat):
                t = time.perf_counter()
                subprocess.run(["/usr/bin/python3", "-m", "freecad_harmonic", "envelope", "--out", tmp + "/o"],
                               cwd=root, check=True, capture_output=True, env={**os.environ, **env})
                times.append(time.perf_counter() - t)
        return statistics.median(times)

    forked, inline = run({}), run({"FH_FIGURES_INLINE": "1"})
    print(f"4. default CLI process (envelope, all outputs and PNGs), median of {repeat}: {forked:.2f} s "
          f"(figures drawn by a process forked before the engine); {inline:.2f} s drawn after it, in turn")


def resample(outline, n):
    s = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(outline, axis=0).T))])
    t = np.linspace(0, s[-1], n)
    return np.column_stack([np.interp(t, s, outline[:, 0]), np.interp(t, s, outline[:, 1])])


def scaling():
    d = Design()
    wg = wave_generator(d)
    base = d.outline()
    print("2. envelope time against positions P x outline points V (polar extraction):")
    print("       P      V      P*V     ms   ns/(P*V)")
    for steps in (181, 361, 721, 1441):
        for v in (100, 200, 400, 800):
            outline = resample(base, v)
            phi = np.linspace(-np.pi / 2, np.pi / 2, steps)
            X, Y = wg.transform(outline, phi)
            ms = median_ms(lambda: polar_boundary(X, Y, d.pitch_angle, d.rays + 1), 5)
            print(f"   {steps:5d} {v:6d} {steps * v:8d} {ms:6.1f} {ms * 1e6 / (steps * v):9.1f}")


def baseline(rays_subset=16):
    d = Design()
    wg = wave_generator(d)
    outline = d.outline()
    phi = np.linspace(-np.pi / 2, np.pi / 2, d.steps)
    X, Y = wg.transform(outline, phi)
    n = d.rays + 1
    theta = -d.pitch_angle / 2 + d.pitch_angle * np.arange(n) / (n - 1)
    pick = np.linspace(0, n - 1, rays_subset).astype(int)
    xs, ys = X.tolist(), Y.tolist()

    def loop():
        out = []
        for i in pick:
            best = -1e300
            for shift in (-d.pitch_angle, 0.0, d.pitch_angle):
                ux, uy = np.sin(theta[i] - shift), np.cos(theta[i] - shift)
                for k in range(len(xs)):
                    px, py = xs[k], ys[k]
                    for j in range(len(px) - 1):
                        ax, ay = px[j], py[j]
                        dx, dy = px[j + 1] - ax, py[j + 1] - ay
                        den = ux * dy - uy * dx
                        if den == 0.0:
                            continue
                        r = (ax * dy - ay * dx) / den
                        s = ((r * ux - ax) * dx + (r * uy - ay) * dy) / (dx * dx + dy * dy)
                        if 0.0 <= s <= 1.0 and r > best:
                            best = r
            out.append(best)
        return np.array(out)

    t = time.perf_counter()
    slow = loop()
    loop_s = (time.perf_counter() - t) * n / rays_subset
    fast = polar_boundary(X, Y, d.pitch_angle, n)
    agree = np.max(np.abs(slow - fast.r[pick]))
    vec_ms = median_ms(lambda: polar_boundary(X, Y, d.pitch_angle, n), 9)
    print(f"3. baseline per-point loop: {loop_s:.1f} s for all {n} rays (timed on {rays_subset}, scaled), "
          f"vectorised {vec_ms:.1f} ms: {loop_s * 1e3 / vec_ms:.0f}x; results agree to {agree:.1e} mm")


if __name__ == "__main__":
    print(f"machine: {platform.node()} {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, numpy {np.__version__}; {time.strftime('%Y-%m-%d')}")
    default_design()
    scaling()
    baseline()
    wave_generators()
    cli_process()
