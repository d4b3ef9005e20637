"""The documentation against the code and the files: the design-key table of
docs/design-file.md is the one the parameter tables give (tools/design_table.py),
every relative link of the README and docs/ leads to a file (and a heading, where it
names one), every document in docs/ is in the README's contents, and every image shown
exists and is not blank (decoded: a white or one-colour picture fails)."""
import importlib.util
import os
import re

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOCS = os.path.join(ROOT, "docs")
PAGES = ["README.md"] + sorted(os.path.join("docs", f) for f in os.listdir(DOCS) if f.endswith(".md"))
LINK = re.compile(r"\]\(([^)\s]+)\)")


def _tool():
    spec = importlib.util.spec_from_file_location("design_table", os.path.join(ROOT, "tools", "design_table.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _anchor(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to '-'."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def _links(page):
    text = open(os.path.join(ROOT, page), encoding="utf-8").read()
    return [m.group(1) for m in LINK.finditer(text) if "://" not in m.group(1)]


def test_the_design_key_table_is_the_parameter_tables():
    tool = _tool()
    assert tool.written() == tool.table(), "docs/design-file.md differs: run tools/design_table.py --write"


def test_the_table_reader_sees_a_drifted_row(tmp_path):
    tool = _tool()
    doc = tmp_path / "design-file.md"
    rows = tool.table()
    doc.write_text("\n".join(["x", tool.BEGIN] + rows[:-1] + [rows[-1].replace("mm", "in"), tool.END]))
    assert tool.written(str(doc)) != tool.table()


@pytest.mark.parametrize("page", PAGES)
def test_every_link_leads_to_a_file_and_heading(page):
    here = os.path.dirname(os.path.join(ROOT, page))
    bad = []
    for link in _links(page):
        path, _, anchor = link.partition("#")
        target = os.path.normpath(os.path.join(here, path)) if path else os.path.join(ROOT, page)
        if not os.path.exists(target):
            bad.append(link)
        elif anchor and target.endswith(".md"):
            headings = [l.lstrip("#") for l in open(target, encoding="utf-8").read().split("\n")
                        if re.match(r"^#+ ", l)]
            if anchor not in {_anchor(h) for h in headings}:
                bad.append(link)
    assert not bad, bad


def test_every_document_is_in_the_readmes_contents():
    linked = {os.path.normpath(l.partition("#")[0]) for l in _links("README.md")}
    assert {os.path.join("docs", f) for f in os.listdir(DOCS) if f.endswith(".md")} <= linked


def _images():
    found = set()
    for page in PAGES:
        here = os.path.dirname(os.path.join(ROOT, page))
        found |= {os.path.normpath(os.path.join(here, l)) for l in _links(page) if l.endswith(".png")}
    return sorted(found)


def blank(path):
    """True when the picture shows (almost) nothing: under 0.2 % of its pixels differ
    from its most common colour by more than 8 %."""
    import matplotlib.image

    pixels = matplotlib.image.imread(path)[::3, ::3, :3].reshape(-1, 3)  # every third pixel: enough
    values, counts = np.unique(np.round(pixels, 2), axis=0, return_counts=True)
    background = values[np.argmax(counts)]
    return np.mean(np.abs(pixels - background).max(axis=1) > 0.08) < 0.002


@pytest.mark.parametrize("path", _images(), ids=os.path.basename)
def test_every_image_shown_exists_and_is_not_blank(path):
    assert os.path.getsize(path) > 0
    assert not blank(path), f"{os.path.relpath(path, ROOT)} is blank"


def test_the_blank_test_sees_a_white_picture(tmp_path):
    import matplotlib.image

    white = np.ones((60, 80, 3))
    matplotlib.image.imsave(tmp_path / "white.png", white)
    white[20:40, 30:50] = 0.2
    matplotlib.image.imsave(tmp_path / "square.png", white)
    assert blank(str(tmp_path / "white.png")) and not blank(str(tmp_path / "square.png"))


def test_no_paragraph_is_written_twice():
    """One source for every fact: no paragraph of the README or docs/ (200 characters
    or more, code blocks and tables aside) appears twice."""
    seen, twice = {}, []
    for page in PAGES:
        text = open(os.path.join(ROOT, page), encoding="utf-8").read()
        text = re.sub(r"```.*?```", "", text, flags=re.S)
        for para in text.split("\n\n"):
            para = para.strip()
            if len(para) < 200 or para.startswith("|"):
                continue
            if para in seen:
                twice.append(f"{page} and {seen[para]}: {para[:60]}")
            seen.setdefault(para, page)
    assert not twice, twice
