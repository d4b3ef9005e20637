"""Studies and the optimiser on this machine: prints the figures for docs/BENCHMARKS.md.

/usr/bin/python3 benchmarks/bench_study.py
- a 100-value omega* study of the default design, on 1 process and on all cores;
- the optimiser on the default gear (goal: most tooth pairs in contact, the tooth's
  shape parameters, default settings), started from Liu's tooth and from the default,
  with the tooth pairs reached against the default and the S-tooth.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from freecad_harmonic.core import Design, optimize, study  # noqa: E402
from freecad_harmonic.core.runner import Runner, cores  # noqa: E402
from freecad_harmonic.core.teeth.double_arc import LIU  # noqa: E402


def main():
    values = study.span(0.6, 1.4, 100)
    for workers in (1, cores()):
        with Runner(workers=workers) as r:
            t = time.perf_counter()
            s = study.run(Design(), "omega_star", values, runner=r)
            dt = time.perf_counter() - t
        print(f"100-value omega* study, {workers} process(es): {dt:.1f} s "
              f"({sum(x['verdict'] == 'good' for x in s.rows)} good)")
    pairs = {}
    for name, tooth in (("default", {"form": "double_arc"}), ("S-tooth", {"form": "s_tooth"})):
        pairs[name] = study.evaluate(({"tooth": tooth}, None, False))["figures"]["teeth_in_contact"]
    for name, tooth in (("Liu's tooth", {"form": "double_arc", **LIU}), ("the default tooth", {"form": "double_arc"})):
        design = Design(tooth=tooth)
        problem = optimize.Problem(design, [(k, None, None) for k in optimize.default_variables(design)])
        with Runner() as r:
            best = optimize.optimize(problem, r)
        print(f"optimiser from {name}: {best.evaluations} designs in {best.seconds:.1f} s on {cores()} cores; "
              f"tooth pairs {best.goal_value(best.start_row):.2f} -> {best.goal_value(best.best_row):.2f} "
              f"(default design {pairs['default']:.2f}, S-tooth {pairs['S-tooth']:.2f}); {best.best_row['summary']}")


if __name__ == "__main__":
    main()
