"""This engine against the open generators, side by side in one sitting (prints its figures).

    /usr/bin/python3 benchmarks/bench_peers.py [--source TEMPLATE ...] [--rounds 3] [--runs 3]

The peers are never part of this repository: each is obtained when the benchmark runs,
into a scratch folder that is removed afterwards, from the first source that gives it.
A source is a template with {repo} (owner/name), {owner} and {name}: a git URL (cloned,
depth 1) or a folder holding a git repository, bare or not (its HEAD unpacked by
``git archive``). The default source is https://github.com/{repo}.git.

- **Liu et al.'s equations**, brandonkxo/HarmonicGearTeethGenerator (``equations.py``):
  the conjugate circular-spline profile of Liu's published case (Machines 2025, 13, 535:
  m = 0.5, Z_F = 100, Z_R = 102, cosine wave generator, w0 = 0.5 mm, the double arc
  r1 = 0.685, c1 = 0.332, e1 = 0.155, r2 = 0.785, c2 = 0.330, e2 = 0.134) found by its
  grid of 720 angles x 1000 arc lengths (``compute_conjugate_profile(DEFAULTS)``).
  Ours: the same case (LIU_CASE, the tooth in module units) through ``run_design``,
  which also fits, checks at every angle and makes the figures.
- **Wolf's harmonic drive**, simeonwolf/harmonic-drive (``harmonic_drive.py``): its
  own default drive (Z_F = 40, Z_R = 42, pitch diameter 83 mm, an elliptical wave
  generator on 20 balls), ``HarmonicDrive.initial()`` and ``calc()`` (the kinematics of
  the flexspline and the bearing, the circular and dynamic splines' flanks). Ours: a
  drive of the same tooth counts and module (WOLF_CASE). Its progress bars come from
  tqdm; when tqdm is not installed a stand-in that only iterates is put on its path.

Each round runs, in fresh processes of their own, for every peer and then for us:

1. **in-process**: the call timed after the module is imported and one call made
   (imports and first-call set-up left out alike), best and median of ``--runs``;
2. **as a process**: the whole ``python3`` run, imports included: the peer's call, and
   our ``envelope --config case.json`` with its PNGs (the command a user runs).

Alternating peer and engine round by round is what makes the ratios mean something on
a machine whose speed swings from minute to minute. A peer that cannot be obtained or
run is one line saying why; the others are still measured (none measured: exit 2).
On a machine without a way to GitHub, give a folder that holds the repositories, e.g.
``--source "/srv/mirrors/{owner}+{name}/repo"``.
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

#: Liu's published case in this engine's design keys (tooth dimensions in module units:
#: r1 = 0.685 mm / m, ...; the neutral layer e = 0.725 mm as his paper places it)
LIU_CASE = {"module": 0.5, "z_flex": 100, "z_circular": 102, "wave_generator": "cosine", "neutral_offset": 0.725,
            "tooth": {"form": "double_arc", "r1": 1.37, "c1": 0.664, "e1": 0.31, "r2": 1.57, "c2": 0.66,
                      "e2": 0.268}}
#: the tooth counts and module of Wolf's default drive (pitch diameter 83 mm over 40 teeth)
WOLF_CASE = {"module": 83.0 / 40, "z_flex": 40, "z_circular": 42}

PEERS = {
    "Liu's equations": {
        "repo": "brandonkxo/HarmonicGearTeethGenerator",
        "setup": "import equations",
        "call": "equations.compute_conjugate_profile(equations.DEFAULTS)",
        "ours": LIU_CASE,
    },
    "Wolf's harmonic drive": {
        "repo": "simeonwolf/harmonic-drive",
        "setup": "import matplotlib\nmatplotlib.use('Agg')\nimport harmonic_drive as h",
        "call": "hd = h.HarmonicDrive(h.Flexspline(), h.Wavegenerator(), h.CircularSpline(), h.DynamicSpline(), "
                "h.Bearing())\nhd.initial()\nhd.calc()",
        "ours": WOLF_CASE,
    },
}

#: a call timed in a fresh process: argv = runs; setup and call are substituted
TIMED = r"""
import contextlib, io, json, statistics, sys, time
sys.path.insert(0, ".")
{setup}
def call():
    with contextlib.redirect_stdout(io.StringIO()):
{call}
call()
times = []
for _ in range(int(sys.argv[1])):
    t = time.perf_counter(); call(); times.append(time.perf_counter() - t)
print(json.dumps([min(times), statistics.median(times)]))
"""

OURS = ("from freecad_harmonic.core import Design, pipeline, run_design\nimport json\n"
        "design = Design.from_dict(json.load(open({path!r})))")
#: our calls: the whole engine (the section, the omega* band's two ends, the workshop and
#: pins figures) and the one section alone (envelope, fit and check at every angle:
#: the work the peers do, and more)
OURS_CALLS = {"ours": "run_design(design)", "ours_section": "pipeline._run_once(design)"}

#: a stand-in for tqdm (a peer's progress bars): iterates, draws nothing
TQDM_SHIM = "def tqdm(iterable=None, *args, **kwargs):\n    return iterable\n"


def _script(setup, call):
    body = "\n".join("        " + line for line in call.splitlines())
    return TIMED.replace("{setup}", setup).replace("{call}", body)


def obtain(repo, sources, into):
    """(folder, commit) of ``repo`` unpacked under ``into`` from the first source that
    gives it; raises RuntimeError naming what each source said."""
    owner, name = repo.split("/")
    path = os.path.join(into, name)
    said = []
    for template in sources:
        src = template.format(repo=repo, owner=owner, name=name)
        try:
            if os.path.isdir(src):
                bare = subprocess.run(["git", "--git-dir", src, "rev-parse", "--is-bare-repository"],
                                      capture_output=True, text=True).stdout.strip() == "true"
                git = ["git", "--git-dir", src] if bare else ["git", "-C", src]
                checkouts.unpack(git, path)
                commit = subprocess.run(git + ["rev-parse", "HEAD"], capture_output=True, text=True).stdout
            else:
                subprocess.run(["git", "clone", "-q", "--depth", "1", src, path], check=True, capture_output=True,
                               text=True, timeout=300)
                commit = subprocess.run(["git", "-C", path, "rev-parse", "HEAD"], capture_output=True,
                                        text=True).stdout
            return path, commit.strip()[:12]
        except (OSError, subprocess.SubprocessError) as exc:
            detail = getattr(exc, "stderr", None) or str(exc)
            if isinstance(detail, bytes):
                detail = detail.decode(errors="replace")
            lines = str(detail).strip().splitlines()
            said.append(f"{src}: {lines[-1] if lines else exc}")
            subprocess.run(["rm", "-rf", path])
    raise RuntimeError("; ".join(said) or "no source given")


def timed(cwd, setup, call, runs, env):
    """[best, median] (s) of ``call`` in a fresh process in ``cwd``."""
    done = subprocess.run([sys.executable, "-c", _script(setup, call), str(runs)], cwd=cwd, capture_output=True,
                          text=True, env=env, timeout=3600)
    if done.returncode:
        raise RuntimeError((done.stderr.strip().splitlines() or ["exit %d" % done.returncode])[-1])
    return json.loads(done.stdout.strip().splitlines()[-1])


def process(argv, cwd, env):
    """Wall time (s) of one process."""
    t = time.perf_counter()
    done = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, env=env, timeout=3600)
    elapsed = time.perf_counter() - t
    if done.returncode:
        raise RuntimeError((done.stderr.strip().splitlines() or ["exit %d" % done.returncode])[-1])
    return elapsed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", action="append", help="where a peer is obtained: a git URL or a folder, "
                        "{repo}, {owner} and {name} filled in (repeatable; default https://github.com/{repo}.git)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args(argv)
    sources = args.source or ["https://github.com/{repo}.git"]
    print(checkouts.machine_line())
    rows = {}
    with tempfile.TemporaryDirectory() as scratch:
        shim = os.path.join(scratch, "shim")
        os.makedirs(shim)
        peers = {}
        for label, peer in PEERS.items():
            try:
                folder, commit = obtain(peer["repo"], sources, os.path.join(scratch, "peers"))
            except RuntimeError as exc:
                print(f"{label} ({peer['repo']}): not obtained: {exc}")
                continue
            env = dict(os.environ, MPLBACKEND="Agg")
            try:
                import tqdm  # noqa: F401
            except ImportError:
                with open(os.path.join(shim, "tqdm.py"), "w") as fh:
                    fh.write(TQDM_SHIM)
                env["PYTHONPATH"] = shim
            case = os.path.join(scratch, f"case-{len(peers)}.json")
            with open(case, "w") as fh:
                json.dump(peer["ours"], fh)
            peers[label] = dict(peer, folder=folder, commit=commit, env=env, case=case)
            print(f"{label}: {peer['repo']} at {commit}")
            rows[label] = {"peer": [], "ours": [], "ours_section": [], "peer_process": [], "ours_process": []}
        ours_env = dict(os.environ, PYTHONPATH=ROOT)
        for k in range(args.rounds):
            for label, peer in list(peers.items()):
                try:
                    rows[label]["peer"].append(timed(peer["folder"], peer["setup"], peer["call"], args.runs,
                                                     peer["env"]))
                    for key, call in OURS_CALLS.items():
                        rows[label][key].append(timed(ROOT, OURS.format(path=peer["case"]), call, args.runs,
                                                      ours_env))
                    script = peer["setup"] + "\n" + peer["call"]
                    rows[label]["peer_process"].append(process([sys.executable, "-c", script], peer["folder"],
                                                               peer["env"]))
                    out = os.path.join(scratch, f"out-{k}")
                    rows[label]["ours_process"].append(process(
                        [sys.executable, "-m", "freecad_harmonic", "envelope", "--config", peer["case"], "--out", out],
                        ROOT, ours_env))
                except (RuntimeError, subprocess.SubprocessError) as exc:
                    print(f"{label}: stopped: {exc}")
                    peers.pop(label)
                    rows.pop(label)
            print(f"round {k + 1} of {args.rounds} done; load {os.getloadavg()[0]:.2f}", flush=True)
    if not any(row["peer"] for row in rows.values()):
        print("no peer was measured")
        sys.exit(2)
    for label, row in rows.items():
        if not row["peer"]:
            continue
        peer_best = min(r[0] for r in row["peer"])
        peer_median = statistics.median(r[1] for r in row["peer"])
        print(f"{label}, in-process (best / median of the rounds' medians): peer {peer_best * 1e3:.0f} / "
              f"{peer_median * 1e3:.0f} ms")
        for key, words in (("ours", "run_design"), ("ours_section", "one section (pipeline._run_once)")):
            best = min(r[0] for r in row[key])
            median = statistics.median(r[1] for r in row[key])
            print(f"    ours, {words}: {best * 1e3:.0f} / {median * 1e3:.0f} ms; ratio {peer_best / best:.0f}x / "
                  f"{peer_median / median:.0f}x")
        pp, op = statistics.median(row["peer_process"]), statistics.median(row["ours_process"])
        print(f"{label}, as a process (median of {len(row['peer_process'])}): peer {pp:.2f} s, ours (envelope with "
              f"its PNGs) {op:.2f} s; ratio {pp / op:.1f}x")


if __name__ == "__main__":
    main()
