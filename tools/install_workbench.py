"""Install the workbench into the user's FreeCAD Mod folder (0.20 and 1.0).

    /usr/bin/python3 tools/install_workbench.py            # install (link this checkout)
    /usr/bin/python3 tools/install_workbench.py --uninstall

Links ``<Mod>/HarmonicDrive`` to this repository in every Mod folder FreeCAD reads on
Linux: ``~/.local/share/FreeCAD/Mod`` (0.20 and 1.0), plus the legacy
``~/.FreeCAD/Mod`` when that folder exists. Idempotent: a correct link is left as it
is, and a dangling link (its target gone) is replaced.

It never deletes what it did not create: a real folder or file of that name (a git
clone with local edits, the Addon Manager's copy) or a link to another place is left
untouched, and the script says so in one line and exits 1. ``--uninstall`` removes
only links that point to this repository.
"""
import argparse
import os
import sys

NAME = "HarmonicDrive"
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def mod_folders(home):
    folders = [os.path.join(home, ".local", "share", "FreeCAD", "Mod")]
    legacy = os.path.join(home, ".FreeCAD")
    if os.path.isdir(legacy):
        folders.append(os.path.join(legacy, "Mod"))
    return folders


def _ours(path):
    """True for a link to this repository (the only thing the script creates)."""
    return os.path.islink(path) and os.path.realpath(path) == os.path.realpath(REPO)


def install(home):
    """(lines, refused): what was done in each Mod folder, and whether a folder held
    something that is not ours."""
    done, refused = [], False
    for folder in mod_folders(home):
        os.makedirs(folder, exist_ok=True)
        target = os.path.join(folder, NAME)
        if _ours(target):
            done.append(f"{target}: already linked")
            continue
        if os.path.islink(target) and not os.path.exists(target):
            os.unlink(target)  # a dangling link: nothing is lost
        elif os.path.lexists(target):
            kind = f"a link to {os.readlink(target)}" if os.path.islink(target) else "a folder or file"
            done.append(f"{target}: left alone, it is {kind} this script did not create "
                        "(move it away, then install again)")
            refused = True
            continue
        os.symlink(REPO, target)
        done.append(f"{target} -> {REPO}")
    return done, refused


def uninstall(home):
    done = []
    for folder in mod_folders(home):
        target = os.path.join(folder, NAME)
        if _ours(target):
            os.unlink(target)
            done.append(f"removed {target}")
        elif os.path.lexists(target):
            done.append(f"{target}: left alone (not a link to {REPO})")
    return done, False


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--uninstall", action="store_true")
    parser.add_argument("--home", default=os.path.expanduser("~"), help="home folder (default: yours)")
    args = parser.parse_args(argv)
    lines, refused = (uninstall if args.uninstall else install)(args.home)
    for line in lines:
        print(line)
    return 1 if refused else 0


if __name__ == "__main__":
    sys.exit(main())
