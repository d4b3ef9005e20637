"""The workbench in a real FreeCAD window under Xvfb (FreeCAD 0.20 on the host,
FreeCAD 1.0 in the Debian 13 chroot).

One FreeCAD session (gui_session.py) activates the workbench, runs every command,
edits through the task panel (omega* = 1.2, accept, undo), enters a bad value, runs ten
animation frames and saves screenshots; this test reads what it wrote."""
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HERE = os.path.dirname(os.path.abspath(__file__))
pytestmark = pytest.mark.skipif(shutil.which("freecad") is None or shutil.which("xvfb-run") is None,
                                reason="needs the FreeCAD GUI and xvfb-run")


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    home = tmp_path_factory.mktemp("home")
    out = tmp_path_factory.mktemp("gui")
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import install_workbench
    install_workbench.install(str(home))
    env = dict(os.environ, HOME=str(home), FH_GUI_OUT=str(out), QTWEBENGINE_DISABLE_SANDBOX="1")
    proc = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", "freecad",
                           os.path.join(HERE, "gui_session.py")], env=env, capture_output=True, text=True,
                          encoding="utf-8", errors="replace", timeout=600)
    path = out / "session.json"
    assert path.exists(), proc.stdout[-3000:] + proc.stderr[-3000:]
    report = json.loads(path.read_text())
    report["_out"] = str(out)
    report["_log"] = proc.stdout + proc.stderr
    return report


def non_background(path):
    from matplotlib.image import imread
    img = imread(path)[..., :3]
    return float(np.mean(np.any(np.abs(img - img[0, 0]) > 0.1, axis=-1)))


#: the session's picture of every window and view -> its name in docs/images (with gui_
#: for FreeCAD 0.20, gui10_ for 1.0); FH_GUI_IMAGES=docs/images copies them there
WINDOWS = {"view_drive.png": "view_drive", "view_bodies.png": "view_bodies", "panel.png": "task_panel",
           "panel_bad.png": "task_panel_bad_fields", "envelope_window.png": "envelope_window",
           "study_window.png": "study_window", "optimize_window.png": "optimize_window",
           "main_window.png": "main_window", "view_animation.png": "animation", "view_assembly.png": "assembly",
           "assembly_tree.png": "assembly_tree", "drawing_window.png": "drawing_window",
           "view_stress.png": "stress", "view_tooth_loads.png": "tooth_loads"}


def test_every_window_is_pictured_and_none_is_blank(session):
    """Each window and view of the afternoon has its picture, and it shows something (a
    tenth of a per cent of its pixels off the background at least); with FH_GUI_IMAGES
    set they become the documentation's pictures of this FreeCAD version."""
    prefix = "gui10_" if session["freecad_version"].startswith("1.") else "gui_"
    target = os.environ.get("FH_GUI_IMAGES")
    for shot, name in WINDOWS.items():
        path = os.path.join(session["_out"], shot)
        assert os.path.exists(path), shot
        assert non_background(path) > 0.001, f"{shot} is blank"
        if target:
            shutil.copyfile(path, os.path.join(target, f"{prefix}{name}.png"))


#: lines FreeCAD itself writes into the Report view on a first start (not the workbench's)
FREECAD_OWN = ("Migrating Start Workbench to Start command",
               # TechDraw on Debian 13's FreeCAD 1.0, at its first page: two fonts the package lacks
               "TechDraw failed to load font file")


def test_no_python_exception_and_a_clean_report_view(session):
    assert session["errors"] == []
    assert "Traceback" not in session["_log"]
    lines = [ln for ln in session["report_view_before_stress"].splitlines() if ln.strip()
             and not any(own in ln for own in FREECAD_OWN)]
    # the session's bad inputs, each its one line, as meant: a property (Z_R - Z_F = 1)
    # and an export (an .iges name); no traceback, no "Recompute failed!"
    meant = ["HarmonicDrive: z_circular: Z_R - Z_F = 1: it must be a positive multiple of 2 (the number of "
             "waves), e.g. z_circular = 202",
             "HarmonicDrive: export: 'export.iges' has no known file type: use .step, .stl, .dxf, .svg, .csv "
             "(the bore profile, the circular spline)"]
    assert [ln.split("  ", 1)[-1].strip() for ln in lines] == meant, lines
    # the stress run: FreeCAD FEM's own progress lines and the workbench's summary, no error
    after = session["report_view"]
    assert "Flexspline stress (" in after and "Error" not in after and "Traceback" not in after


def test_every_command_is_there_and_runs(session):
    assert set(session["commands"]) == {"HarmonicDrive_Create", "HarmonicDrive_Edit",
                                        "HarmonicDrive_EnvelopePlot", "HarmonicDrive_OmegaStudy",
                                        "HarmonicDrive_Animate", "HarmonicDrive_Export", "HarmonicDrive_Optimize",
                                        "HarmonicDrive_Stress", "HarmonicDrive_Assembly", "HarmonicDrive_ToothLoads",
                                        "HarmonicDrive_Drawings"}
    assert session["steps"][-1] == "tooth loads"


def test_tooth_loads_colour_every_flexspline_tooth(session):
    forces = session["tooth_load_forces"]
    assert session["tooth_load_faces"] == len(forces) == 200
    loaded = sum(f > 0 for f in forces)
    assert 0 < loaded < len(forces)
    assert session["tooth_load_colours"] >= 10  # grey for the idle teeth, a scale for the loaded ones
    # seen square-on, the loaded teeth in their colours and the drive in its grey (FreeCAD
    # 1.0's specular highlight washed both out to white)
    from matplotlib.image import imread
    img = imread(session["view_tooth_loads"])[..., :3]
    assert ((img.max(-1) - img.min(-1)) > 0.3).mean() > 2e-4
    assert (np.abs(img - np.array([0.55, 0.60, 0.68])).max(-1) < 0.12).mean() > 0.02


def test_assembly_command_turns_the_flexspline_at_the_ratio(session):
    assert session["assembly_out"] == pytest.approx(-60.0 * 2 / 80, abs=1e-9)
    # WaveGeneratorAngle -360 typed: one turn of the input, the flexspline 2/80 of a turn back
    assert session["assembly_whole_turn"] == pytest.approx((-360.0 * 2 / 80, -360.0), abs=1e-9)
    assert session["assembly_type"] in ("Assembly::AssemblyObject", "App::Part")
    assert non_background(session["view_assembly"]) > 0.02


def test_drawings_command_makes_the_pages_and_they_export(session):
    """The Drawings command's two pages, every view with edges, TechDraw's own SVG
    export of the first holding the gear data table; run again, the same two pages."""
    assert session["drawing_pages"] == ["CircularSplineDrawing", "FlexsplineDrawing"]
    assert session["drawing_problems"] == [None, None]
    table = session["drawing_table"]
    assert table[table.index("Module m") + len(table) // 2] == "0.5 mm" and "Dimension between 2 pins" in table
    # TechDraw's export (1.0 writes the table's text as paths, the sheet's fields as text)
    svg = open(session["drawing_svg"], encoding="utf-8").read()
    assert "Circular spline, Z = 82, m = 0.5 mm" in svg and svg.count("<path") > 100
    assert session["drawing_pages_again"] == ["CircularSplineDrawing", "FlexsplineDrawing"]
    assert non_background(session["drawing_window"]) > 0.02


def test_stress_command_shows_the_result_pipeline(session):
    assert session["stress_vm"] is not None and session["stress_vm"] > 0
    assert "Fem::FemPostPipeline" in session["stress_group"]
    assert any(t.startswith("Fem::FemResultObject") for t in session["stress_group"])
    assert session["stress_safety"] > 1
    assert session["stress_drive_status"].startswith("ok")
    assert non_background(session["view_stress"]) > 0.02
    # one pipeline shown: the surface in MPa (FreeCAD's own of the result is in Pa), seen
    # square-on to the free end with the stresses in their colours
    assert session["stress_shown"] == [["Flexspline stress (MPa)", "von Mises stress (MPa)"]]
    from matplotlib.image import imread
    img = imread(session["view_stress"])[..., :3]
    assert ((img.max(-1) - img.min(-1)) > 0.3).mean() > 0.02
    # the bar moves while CalculiX solves, with its own stages in words
    solving = [(f, s) for f, s in session["stress_bar"] if s.startswith("solving (CalculiX): ")]
    shares = [f for f, _ in solving]
    assert shares == sorted(shares) and len(set(shares)) >= 5 and shares[-1] > 0.5, solving[-5:]
    assert any("factoring the equations" in s for _, s in solving)


def test_the_panel_fits_the_dock_and_shows_the_verdict_first(session):
    """Task boxes: the verdict and preview first, then the gear fields; each fits the
    dock's default width (labels wrap above their fields); the verdict is in words."""
    assert session["panel_boxes"][:2] == ["Verdict and preview", "Gear"]
    assert max(session["panel_box_widths"].values()) <= 260, session["panel_box_widths"]
    assert session["panel_open"] == [True, True, True, True, False]  # the engine's settings folded
    shown, needed = session["panel_gear_rows_height"]
    assert shown >= needed  # the rows are not squeezed: the task view scrolls
    # omega* 1.2 typed: few pairs on the flanks, a warning with its finding in words
    assert "Verdict: warnings" in session["panel_verdict"] and "<li>small contact zone" in session["panel_verdict"]
    assert "&lt; 20 pairs</li>" in session["panel_verdict"]  # the threshold shown, not eaten as a tag


def test_the_panel_marks_every_bad_field_reads_a_decimal_comma_and_takes_a_points_file(session):
    bad = session["two_bad"]
    assert bad["marked"] == ["OmegaStar", "ZFlex"]
    assert "Flexspline tooth count Z_F: " in bad["message"] and "Radial deformation coefficient omega*: " in bad["message"]
    assert bad["note"] == "The preview shows the last valid design."
    assert session["comma"] == pytest.approx(1.15)
    assert session["enter_kept_open"] is True
    assert session["custom_ok"] is True and session["custom_visible"] is True, session["custom_message"]


def test_panel_edit_changes_the_solid_and_undo_restores_it(session):
    assert session["accepted"] is True and session["omega_after"] == pytest.approx(1.2)
    assert session["v_omega12"] != pytest.approx(session["v0"], rel=1e-6)
    assert session["omega_undo"] == pytest.approx(1.0)
    assert session["v_undo"] == pytest.approx(session["v0"], rel=1e-9)


def test_bad_value_is_shown_inline_and_never_applied(session):
    assert session["bad_message"].startswith("Circular-spline tooth count Z_R: ") and "multiple of 2" in session["bad_message"]
    assert "z_circular" not in session["bad_message"]  # the label on screen, not the JSON key
    assert session["bad_marked"] is True
    assert session["bad_accept"] is False and session["z_after_bad"] == 202


def test_the_study_and_optimiser_name_parameters_in_words(session):
    """Parameter lists, table heads and results read as the task panel does: the
    parameter's label (its doc in words), never a design key like omega_star."""
    shown, key = session["study_param"]
    assert key == "omega_star" and shown.startswith("Radial deformation coefficient")
    assert session["study_heads"][0] == shown
    raw = re.compile(r"\b(omega_star|neutral_offset|teeth_in_contact|tooth\.\w+)\b")
    for text in session["study_heads"] + session["opt_checks"] + [session["opt_message"]]:
        assert not raw.search(text), text


def test_omega_study_and_animation(session):
    assert session["study_rows"] == 3 and set(session["study_verdicts"]) <= {"good", "warnings", "fails"}
    assert session["study_verdicts"][1] == session["drive_verdict"] == "good"  # omega* = 1 is the drive itself
    assert session["anim_angle"] == pytest.approx(10.0)
    # the angle shown, with the flexspline's turn: (Z_R - Z_F) / Z_F = 2 / 200 of the angle, right hand
    assert session["anim_readout"].startswith("wave generator at 10.0°") and "turned +0.100°" in session["anim_readout"]
    assert session["anim_over_centre"] is False  # the dialog is off the middle of the 3D view
    for name in ("study.csv", "study.png", "export.step", "export.dxf", "export.svg", "export.csv"):
        assert os.path.getsize(os.path.join(session["_out"], name)) > 0


def test_a_bad_property_is_one_line_the_error_icon_and_the_shape_kept(session):
    bad = session["bad_property"]
    assert bad["status"].startswith("error: z_circular: Z_R - Z_F = 1")
    assert bad["icon"] == "HarmonicDriveError.svg" and bad["icon_after"] == "HarmonicDrive.svg"
    assert bad["volume"] == pytest.approx(session["v0"])


def test_a_saved_drive_reopens_live_and_in_its_colour(session):
    r = session["reopened"]
    assert r["restored"] == "restored: recompute to refresh" and r["status"].startswith("ok") and r["proxy"] == "HarmonicDrive" and r["view"] == "ViewProviderHarmonicDrive"
    assert r["colour"] == pytest.approx([0.55, 0.60, 0.68], abs=0.01)  # not drawn white
    assert r["volume"] == pytest.approx(session["v0"], rel=1e-9)
    assert non_background(session["view_reopened"]) > 0.02


def test_the_drive_is_displayed_at_the_coarser_angle(session):
    """The drive's display mesh takes DISPLAY_ANGLE (FreeCAD's default 28.65 deg made
    every edit seconds longer), and only where FreeCAD's default stood."""
    shown, wanted = session["angular_deflection"]  # the GUI module is imported inside FreeCAD only
    assert wanted > 28.65 and shown == pytest.approx(wanted, abs=1e-3)


def test_the_new_drive_is_in_view(session):
    """After the Harmonic drive command the 3D view shows the drive fitted (its
    picture spans most of the view), before anything else touches the view."""
    from matplotlib.image import imread
    img = imread(session["view_created"])[..., :3]
    drawn = np.any(np.abs(img - img[0, 0]) > 0.1, axis=-1)
    rows, cols = np.nonzero(drawn)
    assert drawn.mean() > 0.01
    assert (rows.max() - rows.min()) / img.shape[0] > 0.5 or (cols.max() - cols.min()) / img.shape[1] > 0.5


def test_the_export_command_adds_the_chosen_type_and_remembers_it(session):
    """A name typed without an extension gets the type chosen in the dialog; the next
    Export proposes that folder, that type and its file name; an unknown type is one
    line in a message box, nothing written."""
    assert session["export_typed"] is True
    assert session["export_proposed"]["chosen"].startswith("DXF")
    assert session["export_proposed"]["where"] == os.path.join(session["_out"], "bore.dxf")
    assert session["export_bad"] is True and "has no known file type" in session.get("export_message", "")
    assert not os.path.exists(os.path.join(session["_out"], "export.iges"))


def test_optimiser_applies_in_one_undo_step(session):
    assert session["opt_ran"] is True, session["opt_message"]
    # the optimiser's goal, the pairs at the worse end of the omega* band, is the drive's
    # or better (the nominal pairs, drive.TeethInContact, may fall: a trade it may make)
    start, end = session["opt_goal"]
    assert start > 0 and end >= start
    assert session["opt_applied"] is True and session["pairs_applied"] == pytest.approx(session["opt_best_pairs"])
    assert session["pairs_undo"] == pytest.approx(session["pairs_before"])
    assert session["opt_applied_message"].startswith("Applied to HarmonicDrive: ") and "Undo" in session[
        "opt_applied_message"]
    assert session["opt_empty_plot"] and session["opt_empty_plot"][0].startswith("Run to see")
    # an honest time left: past the first third of the run, within a factor 3 (or 3 s) of the time it took
    progress = session["opt_progress"]
    assert progress and all("s left" in text for _, text in progress)
    run = progress[0][0]
    for really, text in progress:
        said = float(re.search(r"about (\d+) s left", text).group(1))
        if really < 2 * run / 3:
            assert really / 3 - 3 <= said, (said, really, text)  # never much too short
            if "at most" not in text:  # the polish may stop early: its figure is a bound
                assert said <= 3 * really + 3, (said, really, text)


@pytest.mark.parametrize("key", ["view_drive", "view_bodies", "view_animation", "panel", "panel_bad",
                                 "envelope_window", "study_window", "opt_window"])
def test_screenshots_show_something(session, key):
    assert non_background(session[key]) > 0.02, key
