"""The Mod-folder install script: idempotent, replaces stale entries, and FreeCAD
(freecadcmd, where installed) finds the workbench package through it."""
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import install_workbench  # noqa: E402


def test_install_is_idempotent_and_uninstall_removes_only_its_links(tmp_path):
    home = str(tmp_path)
    os.makedirs(os.path.join(home, ".FreeCAD"))
    first, refused = install_workbench.install(home)
    second, _ = install_workbench.install(home)
    assert not refused
    for folder in install_workbench.mod_folders(home):
        link = os.path.join(folder, "HarmonicDrive")
        assert os.path.islink(link) and os.path.realpath(link) == os.path.realpath(ROOT)
    assert all("already linked" in line for line in second)
    install_workbench.uninstall(home)
    assert not any(os.path.lexists(os.path.join(f, "HarmonicDrive")) for f in install_workbench.mod_folders(home))


def test_install_never_deletes_what_it_did_not_create(tmp_path):
    """A real folder (a git clone with local edits) and a link elsewhere survive both
    install and uninstall; the script says why and exits 1; a dangling link is replaced."""
    home = str(tmp_path)
    os.makedirs(os.path.join(home, ".FreeCAD", "Mod"))
    clone = os.path.join(home, ".FreeCAD", "Mod", "HarmonicDrive")
    os.makedirs(clone)
    with open(os.path.join(clone, "my_edits.py"), "w") as fh:
        fh.write("# local work\n")
    other = tmp_path / "elsewhere"
    other.mkdir()
    link = os.path.join(home, ".local", "share", "FreeCAD", "Mod", "HarmonicDrive")
    os.makedirs(os.path.dirname(link))
    os.symlink(str(other), link)
    lines, refused = install_workbench.install(home)
    assert refused and sum("left alone" in line for line in lines) == 2
    assert install_workbench.main(["--home", home]) == 1
    install_workbench.uninstall(home)
    assert os.path.isfile(os.path.join(clone, "my_edits.py"))
    assert os.path.islink(link) and os.path.realpath(link) == os.path.realpath(str(other))
    os.unlink(link)
    os.symlink(str(tmp_path / "gone"), link)  # dangling
    lines, _ = install_workbench.install(home)
    assert os.path.realpath(link) == os.path.realpath(ROOT)


@pytest.mark.skipif(shutil.which("freecadcmd") is None, reason="freecadcmd not installed")
def test_freecadcmd_finds_the_workbench(tmp_path):
    install_workbench.install(str(tmp_path))
    env = dict(os.environ, HOME=str(tmp_path))
    script = tmp_path / "probe.py"
    script.write_text("import freecad_harmonic, FreeCAD\n"
                      "md = FreeCAD.Metadata(freecad_harmonic.__file__.rsplit('/', 2)[0] + '/package.xml')\n"
                      "print('FOUND', md.Name, md.Version)\n")
    proc = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, env=env, timeout=120)
    import xml.etree.ElementTree as ET
    import freecad_harmonic
    xml_version = ET.parse(os.path.join(os.path.dirname(os.path.dirname(freecad_harmonic.__file__)),
                                        "package.xml")).getroot().find("{*}version").text
    assert xml_version == freecad_harmonic.__version__
    assert f"FOUND Harmonic Drive {xml_version}" in proc.stdout + proc.stderr


@pytest.mark.skipif(shutil.which("freecadcmd") is None, reason="freecadcmd not installed")
def test_installed_workbench_restores_saved_drives(tmp_path):
    """With the workbench in the Mod folder, a file reopens with a live feature even
    though nothing imported the package (FreeCAD permits installed add-ons)."""
    install_workbench.install(str(tmp_path))
    fixture = os.path.join(ROOT, "tests", "fixtures", "drive_020.FCStd")
    script = tmp_path / "reopen.py"
    script.write_text("import FreeCAD as App\n"
                      f"doc = App.openDocument({fixture!r})\n"
                      "obj = doc.getObject('HarmonicDrive')\n"
                      "obj.touch(); doc.recompute()\n"
                      "print('LIVE', obj.Proxy is not None, obj.Status)\n")
    env = dict(os.environ, HOME=str(tmp_path))
    proc = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, env=env, timeout=300)
    assert "LIVE True ok" in proc.stdout + proc.stderr


def test_package_xml_is_complete_for_freecads_own_reader():
    """FreeCAD's metadata class (the Addon Manager's reader) sees the name, a real
    license file, the URLs, the workbench with its class and icon, and every runtime
    dependency the package imports."""
    App = pytest.importorskip("FreeCAD")
    md = App.Metadata(os.path.join(ROOT, "package.xml"))
    assert md.Name == "Harmonic Drive" and md.Version
    licenses = md.License
    assert licenses and all(os.path.isfile(os.path.join(ROOT, lic["file"])) for lic in licenses)
    urls = {u["type"]: u["location"] for u in md.Urls}
    assert {"repository", "bugtracker"} <= set(urls) and all(u.startswith("https://") for u in urls.values())
    wb = md.Content["workbench"][0]
    assert wb.Name == "Harmonic Drive" and wb.Classname == "HarmonicDriveWorkbench"
    assert os.path.isfile(os.path.join(ROOT, wb.Icon)) and os.path.isfile(os.path.join(ROOT, md.Icon))
    depends = {d["package"] for d in md.Depend}
    assert {"numpy", "scipy", "matplotlib", "shapely", "ezdxf"} <= depends


@pytest.mark.skipif(shutil.which("freecadcmd") is None or shutil.which("git") is None
                    or not os.path.isdir(os.path.join(ROOT, ".git")), reason="needs freecadcmd, git and a git checkout")
def test_addon_manager_style_clone_is_found_and_started(tmp_path):
    """The Addon Manager's way: a git clone of the repository as Mod/HarmonicDrive.
    freecadcmd then runs the clone's Init.py (the restore observer is registered),
    imports the package from the clone, and FreeCAD's metadata class reads its
    package.xml with the workbench and an icon that exists."""
    mod = tmp_path / ".local" / "share" / "FreeCAD" / "Mod"
    mod.mkdir(parents=True)
    clone = mod / "HarmonicDrive"
    subprocess.run(["git", "clone", "-q", ROOT, str(clone)], check=True, timeout=120)
    script = tmp_path / "probe.py"
    script.write_text(
        "import os, FreeCAD\n"
        "import freecad_harmonic\n"
        "from freecad_harmonic.cad import restore\n"
        "root = os.path.dirname(os.path.dirname(freecad_harmonic.__file__))\n"
        "md = FreeCAD.Metadata(os.path.join(root, 'package.xml'))\n"
        "wb = md.Content['workbench'][0]\n"
        "print('CLONE', root, 'OBSERVER', bool(restore._OBSERVER), 'WB', wb.Classname,\n"
        "      'ICON', os.path.isfile(os.path.join(root, wb.Icon)))\n")
    env = dict(os.environ, HOME=str(tmp_path))
    env.pop("PYTHONPATH", None)
    proc = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, env=env, timeout=300,
                          cwd=str(tmp_path))
    out = proc.stdout + proc.stderr
    assert f"CLONE {clone}" in out and "OBSERVER True" in out, out[-2000:]
    assert "WB HarmonicDriveWorkbench ICON True" in out
