"""Odd inputs, each one line and exit 2 (or a DesignError in-process), never a traceback:
outlines that are not teeth, files that are not files, duplicate keys, deep nesting,
binary DXF, NaN and infinity in options, seeds and counts out of range; and generated
garbage through the design reader and the outline readers (hypothesis)."""
import json
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from freecad_harmonic.core import Design, DesignError
from freecad_harmonic.core.design import read_config
from freecad_harmonic.core.teeth.readers import load_points

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "freecad_harmonic", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def one_line(proc, starts):
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0].startswith("error: " + starts), lines[0]
    return lines[0]


@pytest.fixture
def files(tmp_path):
    (tmp_path / "collinear.csv").write_text("x,y\n0,0\n0.1,0.1\n0.2,0.2\n")
    (tmp_path / "dup.json").write_text('{"z_flex": 200, "z_flex": 202}')
    (tmp_path / "deep.json").write_text("[" * 100000 + "]" * 100000)
    (tmp_path / "binary.dxf").write_bytes(b"AutoCAD Binary DXF\r\n\x1a\x00rest")
    (tmp_path / "folder").mkdir()
    os.symlink(tmp_path / "loop_b", tmp_path / "loop_a")
    os.symlink(tmp_path / "loop_a", tmp_path / "loop_b")
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "tall.json").write_text(json.dumps({"tooth": {"form": "custom",
                                                             "points": [[-0.3, 0.0], [0.0, 30.0], [0.3, 0.0]]}}))
    (tmp_path / "below.json").write_text(json.dumps({"tooth": {"form": "custom", "points": [
        [-0.3, -3.2], [-0.1, -3.0], [0.1, -3.0], [0.3, -3.2]]}}))
    return tmp_path


@pytest.mark.parametrize("args, starts, says", [
    (["--tooth-points", "{d}/collinear.csv"], "tooth", "not a tooth"),
    (["--config", "{d}/tall.json"], "tooth", "30 mm tall"),
    (["--config", "{d}/below.json"], "tooth", "below the pitch circle"),
    (["--config", "{d}/dup.json"], "config", "given twice"),
    (["--config", "{d}/deep.json"], "config", "nested too deeply"),
    (["--tooth-points", "{d}/deep.json"], "tooth.file", "nested too deeply"),
    (["--tooth-points", "{d}/binary.dxf"], "tooth.file", "binary DXF"),
    (["--tooth-points", "{d}/folder"], "tooth.file", "is a folder"),
    (["--tooth-points", "{d}/loop_a"], "tooth.file", "loop of symbolic links"),
    (["--tooth-points", "{d}/fifo"], "tooth.file", "not a regular file"),
    (["--tooth-points", "/dev/zero"], "tooth.file", "not a regular file"),
    (["--config", "/dev/zero"], "config", "not a regular file"),
    (["--omega-star", "nan"], "omega_star", "finite"),
])
def test_envelope_refuses_in_one_line(files, tmp_path, args, starts, says):
    args = [a.format(d=files) for a in args]
    line = one_line(cli("envelope", *args, "--out", str(tmp_path / "out")), starts)
    assert says in line
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, starts", [
    (["sweep", "--param", "omega_star", "--range", "0.8", "1.2", "inf"], "argument --range"),
    (["sweep", "--param", "omega_star", "--range", "0.8", "nan", "3"], "argument --range"),
    (["sweep", "--param", "omega_star", "--range", "0.8", "1.2", "1000000"], "range"),
    (["sweep", "--param", "omega_star", "--range", "0.8", "1.2", "3", "--workers", "100000"], "workers"),
    (["optimize", "--seed", "-1"], "argument --seed"),
    (["optimize", "--seed", "99999999999999999999999"], "argument --seed"),
    (["optimize", "--min-clearance", "nan"], "argument --min-clearance"),
    (["optimize", "--min-ratcheting", "inf"], "argument --min-ratcheting"),
    (["optimize", "--popsize", "2.7"], "argument --popsize"),
    (["load", "--psi", "nan"], "argument --psi"),
    (["load", "--te-torque", "-inf"], "argument --te-torque"),
])
def test_commands_refuse_odd_options_in_one_line(tmp_path, args, starts):
    one_line(cli(*args, "--out", str(tmp_path / "out")), starts)
    assert not (tmp_path / "out").exists()


def test_a_file_over_its_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    from freecad_harmonic.core import inputs

    big = tmp_path / "big.json"
    big.write_text("{}" + " " * 2000)
    monkeypatch.setitem(inputs.LIMITS, "config", 1000)
    with pytest.raises(DesignError, match="allowed at most"):
        read_config(str(big))


# ---- generated garbage ------------------------------------------------------------
_scalars = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 30, 10 ** 30), st.floats(allow_nan=True),
                     st.text(max_size=8))
_values = st.recursive(_scalars, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
    st.sampled_from(["tooth", "form", "points", "module", "z_flex", "omega_star", "file", "x"]) | st.text(max_size=5),
    inner, max_size=4), max_leaves=20)
_keys = st.sampled_from(["module", "z_flex", "z_circular", "omega_star", "tooth", "body_type", "sections", "steps",
                         "rays", "backlash", "neutral_layer", "neutral_offset", "fit_tolerance", "relief", "junk"])


@settings(max_examples=150, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(_keys, _values, max_size=4))
def test_the_design_reader_takes_garbage_as_one_error(data):
    try:
        Design.from_dict(data)
    except DesignError as exc:
        assert "\n" not in str(exc)


@settings(max_examples=80, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=400) | st.text(max_size=200).map(lambda t: t.encode("utf-8", "surrogatepass")),
       st.sampled_from([".csv", ".json", ".dxf", ".txt"]))
def test_the_outline_readers_take_garbage_as_one_error(tmp_path, data, ext):
    path = tmp_path / ("garbage" + ext)
    path.write_bytes(data)
    try:
        load_points(str(path), 1e-4)
    except DesignError as exc:
        assert "\n" not in str(exc)


def _bump(n):
    import numpy as np

    x = np.linspace(-0.3, 0.3, n)
    return np.column_stack([x, 0.16 * np.cos(np.pi * x / 0.6) ** 2 * 2 - 0.18])


def test_a_10000_line_dxf_chains_in_any_order_and_sense(tmp_path):
    import ezdxf
    import numpy as np

    from freecad_harmonic.core.teeth.readers import read_dxf

    pts = _bump(10001)
    doc = ezdxf.new()
    msp = doc.modelspace()
    rng = np.random.default_rng(7)
    for i in rng.permutation(10000):
        a, b = (pts[i], pts[i + 1]) if rng.random() < 0.5 else (pts[i + 1], pts[i])
        msp.add_line(tuple(a), tuple(b))
    msp.add_line((0.3, -0.18), (0.3, -0.18))  # a zero-length LINE adds nothing
    path = tmp_path / "lines.dxf"
    doc.saveas(path)
    out = np.array(read_dxf(str(path), 1e-4))
    assert np.allclose(out, pts) or np.allclose(out, pts[::-1])
    msp.add_circle((0.0, 0.5), 0.05)  # a stray closed curve is named, not "a gap"
    doc.saveas(path)
    with pytest.raises(DesignError, match="closed curve"):
        read_dxf(str(path), 1e-4)


def test_a_dense_outline_is_simplified_and_the_given_one_checked_exactly():
    """2500 points (over SIMPLIFY_ABOVE): the engine runs a simplification within
    SIMPLIFY m; the outline as given is held against the final curves, and that
    figure equals the exact sweep of every given point (clearance.sweep, a second
    method) to 1e-9 mm."""
    from freecad_harmonic.core import clearance, coning, run_design
    from freecad_harmonic.core.design import SIMPLIFY, SIMPLIFY_ABOVE

    given = _bump(2500)
    d = Design.from_dict({"tooth": {"form": "custom", "points": given.tolist()}})
    assert len(d.outline()) < SIMPLIFY_ABOVE < len(d.given_outline())
    r = run_design(d)
    g = r.figures["given_outline"]
    assert g["points_given"] == 2500 and g["tolerance"] == pytest.approx(SIMPLIFY * d.module)
    brute = clearance.sweep(d, d.given_outline(), coning.working_curves(r)).min_clearance
    assert g["min_clearance"] == pytest.approx(brute, abs=1e-9)
    assert r.figures["min_clearance"] <= g["min_clearance"] + 1e-15


def test_a_tooth_file_in_a_design_file_is_found_beside_it(tmp_path):
    folder = tmp_path / "designs"
    folder.mkdir()
    (folder / "tooth.csv").write_text("x,y\n-0.3,-0.18\n-0.2,-0.18\n-0.09,0.16\n0.09,0.16\n0.2,-0.18\n0.3,-0.18\n")
    (folder / "design.json").write_text(json.dumps({"tooth": {"form": "custom", "file": "tooth.csv"}}))
    proc = cli("envelope", "--config", str(folder / "design.json"), "--out", str(tmp_path / "out"))
    assert proc.returncode == 0, proc.stderr  # run from the repository, not from the design's folder


# ---- the command line, fed garbage ------------------------------------------------
_options = st.sampled_from(["--module", "--z-flex", "--z-circular", "--omega-star", "--steps", "--rays", "--backlash",
                            "--fit-tolerance", "--sections", "--body-type", "--relief", "--tooth", "--tooth-form",
                            "--tooth-points", "--threshold", "--config", "--values", "--range", "--param", "--workers",
                            "--popsize", "--generations", "--seed", "--torque", "--required", "--min-clearance",
                            "--budget", "--wave-generator", "--neutral-offset", "--face-width", "--omega"])
_garbage = st.one_of(st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e400", "0.5", "2.7", "99999999999999999999",
                                      "cup", "ring", "r1=x", "r1=nan", "=", "", "/dev/zero", "/", "tooth.r1", "0:60:13",
                                      "1:0:2", "\u00e9\u00e8", "1,5"]),
                     st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=6))


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["envelope", "sweep", "optimize", "load"]),
       st.lists(st.tuples(_options, _garbage), min_size=1, max_size=3))
def test_the_command_line_takes_garbage_as_one_line(tmp_path, monkeypatch, capsys, command, pairs):
    """Generated options and values on every engine command, run in this process with
    FH_TRACEBACK set (a case no check foresaw raises here instead of becoming the
    'internal' line): exit 0, or 2 with one line on stderr; never a traceback."""
    import signal

    from freecad_harmonic.cli import main

    monkeypatch.setenv("FH_TRACEBACK", "1")
    argv = [command] + [a for pair in pairs for a in pair] + ["--budget", "3", "--out", str(tmp_path / "out")] \
        if command in ("sweep", "optimize") else [command] + [a for pair in pairs for a in pair] + \
        ["--out", str(tmp_path / "out")]
    try:
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
    err = capsys.readouterr().err
    assert code in (0, 2), (argv, code, err)
    assert "Traceback" not in err and "internal" not in err, (argv, err)
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error"), (argv, err)
