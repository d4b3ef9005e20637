"""Verdicts, studies of any parameter, maps, the optimiser, and where they run.

Thresholds and figures are compared with numbers derived here independently: the
tooth height from the form's addendum and dedendum, clearances from the brute force
of tests/core/brute.py, the ratio of contact from the tooth counts."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freecad_harmonic.core import Design, DesignError, run_design
from freecad_harmonic.core.design import DesignWarning
from freecad_harmonic.core import optimize as opt
from freecad_harmonic.core import study, verdict
from freecad_harmonic.core import runner as runner_module
from freecad_harmonic.core.runner import Cancelled, Runner
from freecad_harmonic.core.verify import PENETRATION

from . import brute

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def default():
    return run_design(Design())


def _names(row):
    return [f["name"] for f in row["findings"]]


# ---- verdicts ---------------------------------------------------------------------
def test_the_default_design_meshes_well_and_the_brute_force_agrees(default):
    d = default.design
    v = default.verdict()
    assert v.overall == verdict.GOOD and not v.findings
    # many pairs: at least a tenth of the teeth; no interference by an independent check
    assert default.figures["teeth_in_contact"] >= 0.1 * d.z_flex
    assert brute.penetration(default) <= PENETRATION * d.module


def test_designs_that_do_not_mesh_fail():
    for data in ({"omega_star": 1e-3}, {"omega_star": 0.05, "tip_clearance": 1.0}):
        row = study.evaluate((data, None, False))
        assert row["verdict"] == verdict.FAILS and row["figures"] is None
        assert _names(row) == ["no_mesh"], row["reason"]


def test_a_penetrated_fit_fails_as_interference():
    # a degree-3 polynomial cannot follow the flank: the check finds the tooth inside it
    row = study.evaluate(({"fit_method": "polynomial", "poly_degree": 3}, None, False))
    assert row["verdict"] == verdict.FAILS and _names(row) == ["interference"], row["reason"]


def test_an_invalid_study_value_fails_with_its_reason():
    row = study.evaluate(({"tooth": {"form": "double_arc", "r1": 9.0}}, None, False))
    assert row["verdict"] == verdict.FAILS and _names(row) == ["invalid"] and "tooth." in row["reason"]


def test_jumping_risk_against_the_tooth_height():
    # h of the double-arc tooth is (addendum + dedendum) m = 1.8 m; omega* 0.5 meshes shallower than h / 2
    with pytest.warns(DesignWarning):
        res = run_design(Design(omega_star=0.5))
    h = 1.8 * res.design.module
    assert abs(res.figures["flexspline_tooth_height"] - h) < 1e-3 * h
    findings = res.verdict().findings
    depth = [f for f in findings if f.figure == "meshing_depth"]
    assert depth and depth[0].name == "jumping_risk" and depth[0].threshold == pytest.approx(0.5 * h * 1e3, rel=1e-3)


@settings(max_examples=30, deadline=None, derandomize=True, database=None)
@given(st.floats(-0.01, 0.01), st.floats(0, 2), st.floats(0, 0.3), st.floats(0, 1), st.floats(0, 0.5))
def test_each_finding_fires_exactly_when_its_rule_holds(c, depth, gap, tip, share):
    res = _DEFAULT_RESULT[0] if _DEFAULT_RESULT else _DEFAULT_RESULT.append(run_design(Design())) or \
        _DEFAULT_RESULT[0]
    f, m, z = res.figures, res.design.module, res.design.z_flex
    h = f["flexspline_tooth_height"]
    limits = {"min_clearance": c, "depth_min": depth, "gap_max": gap, "tip_clearance_min": tip,
              "contact_share_min": share}
    got = {(x.name, x.figure) for x in res.verdict(limits).findings}
    want = set()
    band = f["band"]["worst"]  # the omega* band's ends: the stated rule takes the worst

    def worst(key):
        return min(f[key], band[key])

    if f["min_clearance"] < c * m:
        want.add(("interference", "min_clearance"))
    if worst("meshing_depth") < depth * h:
        want.add(("jumping_risk", "meshing_depth"))
    if f["max_meshing_out_gap"] > gap * h:
        want.add(("jumping_risk", "max_meshing_out_gap"))
    if worst("tip_clearance_minor") < tip * m:
        want.add(("tip_interference_risk", "tip_clearance_minor"))
    if worst("teeth_in_contact") < share * z:
        want.add(("small_contact_zone", "teeth_in_contact"))
    assert got == want
    overall = verdict.FAILS if ("interference", "min_clearance") in want else \
        (verdict.WARNINGS if want else verdict.GOOD)
    assert res.verdict(limits).overall == overall


_DEFAULT_RESULT = []


def test_bad_thresholds_are_refused_in_one_line():
    with pytest.raises(DesignError, match=r"thresholds.depth_min: .*out of range"):
        verdict.thresholds({"depth_min": -1})
    with pytest.raises(DesignError, match=r"thresholds.nope: unknown key"):
        verdict.thresholds({"nope": 1})


def test_teeth_in_contact_counts_runs_of_forming_positions_only():
    from freecad_harmonic.core.figures import contact_width

    step = np.radians(1.0)
    run = np.radians(np.arange(0.0, 10.0, 0.25))          # 10 deg formed continuously
    stray = np.radians([60.0])                              # one graze far away
    assert contact_width(np.concatenate([run, stray]), step) == pytest.approx(np.radians(9.75))
    assert contact_width(np.radians([0.0, 30.0, 60.0]), step) == 0.0


# ---- studies ----------------------------------------------------------------------
def test_any_key_can_be_studied_and_z_flex_keeps_the_difference():
    d = Design()
    assert "tooth.r1" in study.keys(d) and "neutral_offset" in study.keys(d)
    with pytest.raises(DesignError, match="param: 'tooth.kappa' cannot be varied"):
        study.run(d, "tooth.kappa", [1.0])
    data = study.vary(d.to_dict(), "z_flex", 160)
    assert (data["z_flex"], data["z_circular"]) == (160, 162)
    assert study.vary(d.to_dict(), "tooth.r1", 1.5)["tooth"]["r1"] == 1.5


def test_a_map_has_one_row_per_pair_in_order():
    with Runner(workers=1) as r:
        s = study.run(Design(), "omega_star", [0.9, 1.0], "neutral_offset", [0.0, 0.1, 0.2], runner=r)
    assert s.grid("teeth_in_contact").shape == (3, 2) and len(s.table_rows()) == 6
    rows = s.table_rows()
    assert [(r["omega_star"], r["neutral_offset"]) for r in rows] == \
        [(w, e) for e in (0.0, 0.1, 0.2) for w in (0.9, 1.0)]
    single = study.evaluate((study.vary(study.vary(Design().to_dict(), "omega_star", 1.0), "neutral_offset", 0.2),
                             None, False))
    assert s.rows[5]["figures"] == single["figures"]


def test_pool_and_one_process_give_identical_rows():
    values = [0.8, 0.95, 1.0, 1.1]
    with Runner(workers=1) as r:
        one = study.run(Design(), "omega_star", values, runner=r)
    with Runner(workers=2) as r:
        pool = study.run(Design(), "omega_star", values, runner=r)
    assert one.rows == pool.rows


def test_a_dask_local_cluster_gives_identical_rows():
    distributed = pytest.importorskip("distributed", reason="python3-distributed is not installed")
    values = [0.85, 1.0, 1.15]
    with Runner(workers=1) as r:
        one = study.run(Design(), "tooth.c1", values, runner=r)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        with Runner(scheduler=c.scheduler_address) as r:
            remote = study.run(Design(), "tooth.c1", values, runner=r)
            assert r.describe().startswith("Dask cluster")
    assert remote.rows == one.rows


def test_cancel_stops_a_study():
    with Runner(workers=1) as r, pytest.raises(Cancelled):
        study.run(Design(), "omega_star", [0.9, 1.0, 1.1], runner=r, cancel=lambda: True)


def test_sweep_cli_map_and_tooth_key(tmp_path):
    out = tmp_path / "map"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "sweep", "--param", "tooth.c1", "--range",
                           "0.8", "0.9", "3", "--param2", "omega_star", "--values2", "0.9", "1.0",
                           "--workers", "2", "--out", str(out)], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    data = json.loads((out / "sweep.json").read_text())
    assert data["param"] == "tooth.c1" and data["param2"] == "omega_star" and len(data["rows"]) == 6
    assert all(r["verdict"] in ("good", "warnings", "fails") for r in data["rows"])
    assert (out / "study.png").stat().st_size > 30000 and "verdict" in (out / "sweep.csv").read_text()


def test_the_wave_generator_can_be_studied_by_name(tmp_path):
    """Each name is one design, in the order given; a name not in the list is refused in
    one line; the rows equal the designs run one by one; the picture is drawn."""
    d = Design(module=0.5, z_flex=100, z_circular=102, rays=1000)
    assert "wave_generator" in study.keys(d) and "body_type" not in study.keys(d)
    with pytest.raises(DesignError, match="^wave_generator: 'roller' is not allowed: one of 'ellipse'"):
        study.check_values(d, "wave_generator", ["cam", "roller"])
    with Runner(workers=1) as r:
        s = study.run(d, "wave_generator", ["disc", "cam", "disc"], runner=r)
    assert s.values == ["disc", "cam"]
    for name, row in zip(s.values, s.rows):
        alone = run_design(d.replace(wave_generator=name)).figures
        assert row["figures"]["teeth_in_contact"] == pytest.approx(alone["teeth_in_contact"], rel=1e-3)
    lines = study.table(s).splitlines()
    assert lines[1].split()[0] == "disc" and lines[2].split()[0] == "cam"
    from freecad_harmonic.report import study_plots
    study_plots.study_figure(s, str(tmp_path / "study.png"))
    assert (tmp_path / "study.png").stat().st_size > 30000


def test_sweep_cli_refuses_an_unknown_key_in_one_line(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "sweep", "--param", "tooth.nope", "--values",
                           "1", "--out", str(tmp_path / "x")], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1 and "tooth.r1" in proc.stderr


def test_a_study_over_its_budget_is_refused_before_it_starts(tmp_path):
    """The estimate is designs x one design's time / processes: a study timed here
    design by design for a few designs lands within a factor 3 of it, and a budget below
    the estimate refuses in one line, exit 2, with nothing written."""
    import time

    data = Design().to_dict()
    start = time.perf_counter()
    for omega in (0.9, 1.0, 1.1):
        study.evaluate((study.vary(data, "omega_star", omega), None, False))
    measured = (time.perf_counter() - start) / 3
    seconds, per, row = study.check_budget(data, None, 300, 2, 1e9)
    assert seconds == pytest.approx(300 * per / 2) and row["verdict"] == study.evaluate((data, None, False))["verdict"]
    assert measured / 3 < per < measured * 3
    with pytest.raises(DesignError, match="budget"):
        study.check_budget(data, None, 300, 2, seconds / 10)
    assert study.check_budget(data, None, 2, 2, 1e-9) is None  # one batch: not timed
    out = tmp_path / "sw"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "sweep", "--range", "0.8", "1.2", "400",
                           "--budget", "1", "--workers", "1", "--out", str(out)], cwd=ROOT, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert proc.stderr.startswith("error: budget: 400 designs") and not out.exists()
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "optimize", "--budget", "1", "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "over the budget of 1 s" in proc.stderr and not out.exists()


def test_the_design_timed_for_the_budget_is_not_run_again(monkeypatch):
    """A budgeted study evaluates each of its designs once (the timed first one is
    kept), gives the rows of an unbudgeted study, and reports progress up to its total."""
    from freecad_harmonic.core.runner import Runner

    real = study.evaluate
    calls = []
    monkeypatch.setattr(study, "evaluate", lambda task: calls.append(task[0]["omega_star"]) or real(task))
    values = [0.95, 1.0, 1.05]
    seen = []
    with Runner(workers=1) as runner:
        budgeted = study.run(Design(), "omega_star", values, runner=runner, budget=1e9, shapes=False,
                             progress=lambda done, total: seen.append((done, total)))
    assert sorted(calls) == values
    assert seen[-1] == (3, 3)
    calls.clear()
    with Runner(workers=1) as runner:
        plain = study.run(Design(), "omega_star", values, runner=runner, shapes=False)
    assert [r["figures"]["teeth_in_contact"] for r in budgeted.rows] == [r["figures"]["teeth_in_contact"] for r in plain.rows]


# ---- the optimiser ----------------------------------------------------------------
def _small(design=None, **kw):
    design = design or Design(tooth={"form": "double_arc", **__import__(
        "freecad_harmonic.core.teeth.double_arc", fromlist=["LIU"]).LIU})
    return opt.Problem(design, [("omega_star", 0.75, 1.1), ("neutral_offset", 0.0, 0.4)], goal="pairs", **kw)


def test_the_optimiser_improves_liu_tooth_and_its_best_passes_the_brute_force():
    with Runner(workers=2) as r:
        best = opt.optimize(_small(), r, popsize=5, maxiter=2)  # 1.45 -> 60 pairs in 59 designs
    start, end = best.start_row["figures"]["teeth_in_contact"], best.best_row["figures"]["teeth_in_contact"]
    assert end > 2 * start and opt.feasible(best)
    res = run_design(Design.from_dict(best.best))  # rerun independently of the optimiser's workers
    assert res.figures["teeth_in_contact"] == pytest.approx(end, rel=1e-8)
    assert brute.penetration(res) <= PENETRATION * res.design.module
    assert best.history and best.history[-1][1] <= best.history[0][1]  # never worse


def test_the_optimiser_gives_the_same_design_on_one_process_and_on_a_pool():
    with Runner(workers=1) as r:  # the first population and one generation bred from it
        one = opt.optimize(_small(), r, popsize=4, maxiter=1, polish=False)
    with Runner(workers=2) as r:
        pool = opt.optimize(_small(), r, popsize=4, maxiter=1, polish=False)
    assert one.best == pool.best and one.history == pool.history


def test_the_optimiser_respects_a_constraint():
    with Runner(workers=2) as r:
        problem = _small(depth=1.45)
        best = opt.optimize(problem, r, popsize=4, maxiter=2, polish=False)
    kept = [row for _, j, row in best.candidates if j < opt.PENALTY]
    assert kept and opt.feasible(best)  # some candidates keep it: the check below is not empty
    for _, j, row in best.candidates:
        depth = row["figures"]["meshing_depth"] if row["figures"] is not None else None
        if j < opt.PENALTY:  # penalised exactly when refused or below the constraint
            assert depth >= 1.45 * 0.2
        elif depth is not None:  # below the depth, or another constraint broken
            others = problem.violations(row)["min_clearance"] + problem.violations(row)["tip_clearance"]
            assert j > opt.PENALTY and (depth < 1.45 * 0.2 or others > 0)
        else:
            assert j == 2 * opt.PENALTY
    # every design run is recorded once, in order, with its own objective: the least of
    # them is the best's, and its goal value the best row's (what convergence.png draws)
    assert len(best.evaluated) == best.evaluations
    objectives = [j for _, j in best.evaluated]
    least = min(range(len(objectives)), key=objectives.__getitem__)
    assert objectives[least] == best.candidates[0][1]
    assert best.evaluated[least][0] == pytest.approx(problem.goal_value(best.best_row))
    assert sum(j < opt.PENALTY for j in objectives) >= len(kept)


def test_the_optimiser_can_be_cancelled():
    calls = []
    with Runner(workers=1) as r:
        best = opt.optimize(_small(), r, popsize=4, maxiter=50, cancel=lambda: calls.append(1) or len(calls) > 12)
    assert best.status == "cancelled" and 8 <= best.evaluations < 4 * 2 * 4 and best.best_row["figures"]


def test_bad_optimiser_input_is_one_line():
    d = Design()
    with pytest.raises(DesignError, match="goal"):
        opt.Problem(d, [("omega_star", None, None)], goal="fastest")
    with pytest.raises(DesignError, match="omega_star: bounds 2..1"):
        opt.Problem(d, [("omega_star", 2.0, 1.0)])
    with pytest.raises(DesignError, match="z_flex: integer"):
        opt.Problem(d, [("z_flex", 100, 300)])
    with pytest.raises(DesignError, match="^wave_generator: a choice cannot be optimised"):
        opt.Problem(d, [("wave_generator", None, None)])
    # a real wave generator's own number is a variable like any other
    rollers = opt.Problem(d.replace(wave_generator="four_rollers"), [("contact_angle", None, None)])
    assert rollers.variables == [("contact_angle", 15.0, 40.0)]  # 30 -+ 15, inside 5..40


def test_optimize_cli_writes_a_design_that_envelope_accepts(tmp_path):
    out = tmp_path / "opt"
    cfg = tmp_path / "liu.json"
    cfg.write_text((open(os.path.join(ROOT, "docs", "examples", "liu.json")).read()))
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "optimize", "--config", str(cfg),
                           "--var", "omega_star=0.8:1.1", "--var", "tooth.c1", "--popsize", "4",
                           "--generations", "3", "--out", str(out)], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    for name in ("best_design.json", "candidates.csv", "optimize.json", "convergence.png"):
        assert (out / name).stat().st_size > 100, name
    again = subprocess.run([sys.executable, "-m", "freecad_harmonic", "envelope", "--config",
                            str(out / "best_design.json"), "--out", str(tmp_path / "env")], cwd=ROOT,
                           capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    report = json.loads((tmp_path / "env" / "report.json").read_text())
    assert report["verdict"]["overall"] in ("good", "warnings")
    assert report["figures"]["min_clearance"] >= 0


def test_dask_workers_that_lack_the_package_get_it_shipped(tmp_path):
    """A scheduler and a worker started from another folder, without this checkout on
    their path: the worker cannot import the package until the runner uploads it; the
    rows are then those of a local run."""
    pytest.importorskip("distributed", reason="python3-distributed is not installed")
    import socket
    import time

    from distributed import Client

    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    quiet = dict(cwd=str(tmp_path), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    address = f"tcp://127.0.0.1:{port}"
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", str(port), "--dashboard-address", ":0"], **quiet)
    worker = None
    try:
        time.sleep(2)
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                                   "--nworkers", "1", "--no-dashboard"], **quiet)
        with Client(address, timeout=30) as raw:
            raw.wait_for_workers(1, timeout=60)
            assert all(raw.run(eval, runner_module.LACKS_PACKAGE).values())  # it cannot import the package
        values = [0.95, 1.05]
        with Runner(scheduler=address) as r:
            remote = study.run(Design(), "omega_star", values, runner=r, shapes=False)
        with Runner(workers=1) as r:
            local = study.run(Design(), "omega_star", values, runner=r, shapes=False)
        assert remote.rows == local.rows
    finally:
        for proc in (worker, scheduler):
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=30)


def test_pool_workers_end_when_the_study_is_killed(tmp_path, child_pids):
    """SIGKILL of `sweep` (no handler can run): its pool workers get SIGTERM from the
    kernel (PR_SET_PDEATHSIG) and end at once instead of finishing their designs."""
    import signal
    import time

    proc = subprocess.Popen([sys.executable, "-m", "freecad_harmonic", "sweep", "--param", "omega_star", "--range",
                             "0.8", "1.2", "60", "--workers", "2", "--out", str(tmp_path / "out")],
                            cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    kids = []
    deadline = time.monotonic() + 120
    while len(kids) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
        kids = child_pids(proc.pid)
    assert kids, "no pool workers seen"
    time.sleep(1.0)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    time.sleep(1.0)

    def alive(pid):
        try:
            with open(f"/proc/{pid}/status") as fh:
                return "zombie" not in fh.read()
        except FileNotFoundError:
            return False

    assert not any(alive(k) for k in kids)

