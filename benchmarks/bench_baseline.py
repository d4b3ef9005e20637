"""This checkout against a baseline commit, alternated in one sitting (prints its figures).

    /usr/bin/python3 benchmarks/bench_baseline.py [--baseline a539753] [--rounds 3] [--runs 7]

The baseline (default a539753, issue 20's) is unpacked by ``git archive`` into a scratch
folder outside the repository. Each round runs, for the baseline and then for this
checkout, each in a fresh process of its own:

1. the engine in-process on the default design, the S-tooth and a sharp custom tooth:
   one section (``pipeline._run_once``; ``run_design`` where a checkout has none) and
   the whole ``run_design`` (the omega* band's ends, the workshop and pins figures),
   best and median of ``--runs``;
2. the ``envelope`` command as a process with its PNGs, ``--runs`` times.

Alternating the two checkouts round by round is what makes their ratio mean something
on a machine whose speed swings from minute to minute (a VM's neighbours): the rows of
docs/BENCHMARKS.md come from runs like these.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import checkouts

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: the engine's timing, run in a fresh process inside a checkout (argv: runs)
ENGINE = r"""
import json, statistics, sys, time
sys.path.insert(0, ".")
from freecad_harmonic.core import Design, run_design
from freecad_harmonic.core import pipeline
once = getattr(pipeline, "_run_once", None) or run_design
SHARP = [[-0.30, -0.18], [-0.20, -0.18], [-0.09, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]
designs = {"default": Design(), "S-tooth": Design.from_dict({"tooth": {"form": "s_tooth"}}),
           "sharp custom": Design.from_dict({"tooth": {"form": "custom", "points": SHARP}})}
out = {}
for name, d in designs.items():
    run_design(d)
    a, b = [], []
    for _ in range(int(sys.argv[1])):
        t = time.perf_counter(); once(d); a.append(time.perf_counter() - t)
        t = time.perf_counter(); run_design(d); b.append(time.perf_counter() - t)
    out[name] = {"section": [min(a), statistics.median(a)], "run_design": [min(b), statistics.median(b)]}
print(json.dumps(out))
"""


def unpack(revision, into):
    """The tree of ``revision`` under ``into`` (git archive: no worktree left behind)."""
    return checkouts.unpack(["git", "-C", ROOT], os.path.join(into, revision), revision)


def engine(checkout, runs):
    done = subprocess.run([sys.executable, "-c", ENGINE, str(runs)], cwd=checkout, check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def command(checkout, runs, out):
    """``runs`` wall times (s) of the envelope command in ``checkout``, writing to ``out``."""
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "freecad_harmonic", "envelope", "--out", out],
                              cwd=checkout, capture_output=True, text=True)
        times.append(time.perf_counter() - t)
        if done.returncode:
            raise SystemExit(f"{checkout}: envelope exited {done.returncode}: {done.stderr.strip()}")
    return times


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="a539753")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args(argv)
    print(checkouts.machine_line())
    with tempfile.TemporaryDirectory() as scratch:
        trees = {args.baseline: unpack(args.baseline, scratch), "this checkout": ROOT}
        rows = {name: {"engine": [], "command": []} for name in trees}
        for k in range(args.rounds):
            for name, path in trees.items():
                rows[name]["engine"].append(engine(path, args.runs))
                out = os.path.join(scratch, "out-" + name.replace(" ", "-"))  # each its own
                rows[name]["command"] += command(path, args.runs, out)
            print(f"round {k + 1} of {args.rounds} done; load {os.getloadavg()[0]:.2f}", flush=True)
    print(f"engine in-process, best / median of {args.runs} (ms), one range per checkout over "
          f"{args.rounds} rounds:")
    designs = rows[args.baseline]["engine"][0].keys()
    for design in designs:
        for part in ("section", "run_design"):
            cells = []
            for name in trees:
                best = [1e3 * r[design][part][0] for r in rows[name]["engine"]]
                median = [1e3 * r[design][part][1] for r in rows[name]["engine"]]
                cells.append(f"{name} {min(best):.0f}-{max(best):.0f} / {min(median):.0f}-{max(median):.0f}")
            print(f"   {design:13s} {part:10s}  " + "   ".join(cells))
    medians = {name: statistics.median(rows[name]["command"]) for name in trees}
    print(f"envelope as a process, median of {args.rounds * args.runs}: "
          + ", ".join(f"{name} {m:.2f} s" for name, m in medians.items())
          + f"; ratio {medians['this checkout'] / medians[args.baseline]:.2f}")


if __name__ == "__main__":
    main()
