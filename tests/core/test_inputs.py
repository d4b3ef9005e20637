"""Outlines as users have them, and hostile inputs: every one ends in one line and
exit 2 (130/143 for signals), never a traceback, never a half-written folder."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from freecad_harmonic.core import Design, DesignError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAMPLES = os.path.join(os.path.dirname(ROOT), "shared", "samples")
STRAIGHT = [[-0.30, -0.18], [-0.20, -0.18], [-0.09, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]


def outline_from(tmp_path, name, data):
    p = tmp_path / name
    p.write_bytes(data if isinstance(data, bytes) else data.encode())
    return Design.from_dict({"tooth": {"form": "custom", "file": str(p)}}).pitch_outline()


@pytest.mark.parametrize("name,data", [
    ("header.csv", "x,y\n" + "\n".join(f"{x},{y}" for x, y in STRAIGHT)),
    ("bom_noheader.csv", "\ufeff" + "\r\n".join(f"{x},{y}" for x, y in STRAIGHT)),
    ("semicolon.csv", "x;y\r\n" + "\r\n".join(f"{x};{y}".replace(".", ",") for x, y in STRAIGHT)),
    ("tabs.txt", "\n".join(f"{x}\t{y}" for x, y in STRAIGHT)),
    ("spaces.dat", "# my tooth\n\n" + "\n".join(f"  {x}   {y}" for x, y in STRAIGHT)),
    ("bom.json", "\ufeff" + json.dumps({"points": STRAIGHT})),
    ("latin1.csv", b"x (\xb5m),y\n" + "\n".join(f"{x},{y}" for x, y in STRAIGHT).encode()),
])
def test_outline_files_in_the_forms_people_write(tmp_path, name, data):
    assert np.allclose(outline_from(tmp_path, name, data), STRAIGHT, atol=1e-12)


@pytest.mark.skipif(not os.path.isdir(SAMPLES), reason="shared/samples is not beside the repository")
@pytest.mark.parametrize("sample", ["tooth_lines.dxf", "tooth_excel_semicolon.csv"])
def test_shared_samples_give_the_inline_points(sample):
    got = Design.from_dict({"tooth": {"form": "custom", "file": os.path.join(SAMPLES, sample)}}).pitch_outline()
    assert np.allclose(got, STRAIGHT, atol=1e-9)


def test_dxf_lines_arcs_and_splines_chain_into_one_outline(tmp_path):
    """Entities in scrambled order and sense, an arc for the tip: one outline."""
    ezdxf = pytest.importorskip("ezdxf")
    doc = ezdxf.new()
    msp = doc.modelspace()
    msp.add_line((0.2, -0.18), (0.3, -0.18))
    msp.add_line((-0.09, 0.14), (-0.2, -0.18))  # reversed
    msp.add_arc((0.0, 0.14), 0.09, 0, 180)  # tip, counter-clockwise from (0.09, 0.14) to (-0.09, 0.14)
    msp.add_lwpolyline([(-0.3, -0.18), (-0.2, -0.18)])
    msp.add_spline([(0.09, 0.14), (0.15, -0.02), (0.2, -0.18)])
    doc.saveas(tmp_path / "t.dxf")
    out = Design.from_dict({"tooth": {"form": "custom", "file": str(tmp_path / "t.dxf")}}).pitch_outline()
    assert np.allclose(out[0], [-0.3, -0.18]) and np.allclose(out[-1], [0.3, -0.18])
    assert np.max(out[:, 1]) == pytest.approx(0.23, abs=1e-5)  # the arc's top


def test_half_tooth_with_mirror():
    half = [[0.0, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]
    d = Design.from_dict({"tooth": {"form": "custom", "points": half, "mirror": True}})
    assert np.allclose(d.pitch_outline(), STRAIGHT[:3] + [[0.0, 0.16]] + STRAIGHT[3:], atol=1e-12) or \
        np.allclose(d.pitch_outline(), STRAIGHT, atol=1e-12)


@pytest.mark.parametrize("data,where", [
    ("x,y\n0.1,0.2\nabc,0.3\n", "line 3"),
    ("x,y,z\n0.1,0.2,0.3\n", "3 values"),
    ("", "no points"),
])
def test_bad_csv_says_what_and_where(tmp_path, data, where):
    with pytest.raises(DesignError) as info:
        outline_from(tmp_path, "bad.csv", data)
    assert where in str(info.value) and info.value.parameter == "tooth.file"


def test_binary_outline_file(tmp_path):
    with pytest.raises(DesignError) as info:
        outline_from(tmp_path, "bin.csv", b"\x00\x01\x02garbage")
    assert "binary" in str(info.value)


def _cli(tmp_path, *args, config=None):
    if config is not None:
        path = tmp_path / "design.json"
        path.write_bytes(config if isinstance(config, bytes) else config.encode())
        args = args + ("--config", str(path))
    return subprocess.run([sys.executable, "-m", "freecad_harmonic", *args], capture_output=True, text=True,
                          cwd=ROOT)


HOSTILE = [
    ('{"tooth": [1, 2]}', "tooth"),
    ('{"tooth": "involute"}', "tooth"),
    ('{"tooth": {"form": ["custom"]}}', "tooth.form"),
    ('{"tooth": {"form": {}}}', "tooth.form"),
    ('{"tooth": {"form": "custom", "file": null}}', "tooth.file"),
    ('{"z_flex": NaN}', "z_flex"),
    ('{"steps": Infinity}', "steps"),
    ('{"rays": 1e400}', "rays"),
    ('{"z_flex": ' + "9" * 400 + '}', "z_flex"),
    ('{"tooth": {"form": "custom", "points": [[0, 0], [0, 0.1], [0, 0.2]]}}', "tooth"),
    ('{"tooth": {"form": "custom", "points": [[-0.0005, 0], [0, 0.001], [0.0005, 0]]}}', None),
    ('{"tooth": {"form": "custom", "points": [[-1e300, 0], [0, 0.1], [1e300, 0]]}}', "tooth"),
    ('{"fit_tolerance": 1e-6}', "fit_tolerance"),
    ('{"steps": 200001, "rays": 200000}', "steps"),
    (b'{"module": 0.2, "tooth": {"form": "double_arc"}} \xe9\xe8', "config"),
    (b"\x00\x01binary", "config"),
    ("[1, 2]", "config"),
]


@pytest.mark.parametrize("config,param", HOSTILE, ids=[str(i) for i in range(len(HOSTILE))])
def test_hostile_design_files_end_in_one_line(tmp_path, config, param):
    proc = _cli(tmp_path, "envelope", "--out", str(tmp_path / "o"), config=config)
    assert proc.returncode == 2, proc.stderr
    errors = [line for line in proc.stderr.splitlines() if not line.startswith("warning: ")]
    assert len(errors) == 1 and errors[0].startswith("error: "), proc.stderr
    assert param is None or errors[0].startswith(f"error: {param}"), errors[0]
    assert "Traceback" not in proc.stderr and not (tmp_path / "o").exists()


@pytest.mark.parametrize("make", ["file", "under_file", "empty"])
def test_bad_output_folders_are_refused_before_computing(tmp_path, make):
    target = {"file": tmp_path / "f", "under_file": tmp_path / "f" / "o", "empty": ""}[make]
    (tmp_path / "f").write_text("x")
    start = time.perf_counter()
    proc = _cli(tmp_path, "envelope", "--out", str(target))
    assert proc.returncode == 2 and proc.stderr.startswith("error: out:"), proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert time.perf_counter() - start < 5


def test_argument_errors_are_one_line(tmp_path):
    proc = _cli(tmp_path, "envelope", "--steps", "many")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1 and "--help" in proc.stderr


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_killed_run_leaves_the_previous_results(tmp_path, sig, code):
    """A good run, then a slow run into the same folder, interrupted: the folder still
    holds the first run's complete results, and the second says nothing was written."""
    out = tmp_path / "o"
    assert _cli(tmp_path, "envelope", "--out", str(out)).returncode == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc = subprocess.Popen([sys.executable, "-m", "freecad_harmonic", "envelope", "--out", str(out),
                             "--steps", "3001", "--rays", "8000", "--tooth-form", "s_tooth"],
                            cwd=ROOT, stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert len(err.strip().splitlines()) == 1 and "nothing was written" in err and "Traceback" not in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert not [p for p in tmp_path.iterdir() if ".partial-" in p.name]


def test_a_sweep_keeps_going_past_a_refused_value(tmp_path):
    proc = _cli(tmp_path, "sweep", "--omega", "0.9", "1e-9", "--out", str(tmp_path / "s"))
    assert proc.returncode == 0, proc.stderr
    rows = json.loads((tmp_path / "s" / "sweep.json").read_text())["rows"]
    assert rows[0]["figures"] is not None and rows[0]["verdict"] != "fails"
    assert rows[1]["verdict"] == "fails" and rows[1]["figures"] is None
    assert [f["name"] for f in rows[1]["findings"]] == ["no_mesh"] and "omega_star" in rows[1]["reason"]
    assert (tmp_path / "s" / "study.png").stat().st_size > 10000


def test_every_parameter_has_a_label_in_words():
    """Task-panel labels: words with the unit, distinct within a tooth form and the
    design, never a bare symbol."""
    from freecad_harmonic.core.design import PARAMS
    from freecad_harmonic.core.teeth import FORMS
    for params in [PARAMS] + [m.PARAMS for m in FORMS.values()]:
        labels = [p.label() for p in params]
        assert len(set(labels)) == len(labels), labels
        for p, label in zip(params, labels):
            assert len(label.split()) >= 2 and label[0].isupper(), (p.key, label)
            if p.unit == "mm":
                assert label.endswith("[mm]")
