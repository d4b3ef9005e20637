"""The figure processes (painters): the draws of one job come out as drawn in this
process, side by side in forked processes, and a draw that fails is named."""
import os

import pytest

from freecad_harmonic.core import Design, run_design
from freecad_harmonic.painters import Painters
from freecad_harmonic.report import files

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="the painters fork")


@pytest.fixture(scope="module")
def result():
    return run_design(Design())


def test_the_figures_drawn_side_by_side_are_those_drawn_here(result, tmp_path, monkeypatch):
    forked, here = tmp_path / "forked", tmp_path / "here"
    forked.mkdir()
    here.mkdir()
    painter = Painters(1)
    painter.send([files.envelope_draws(result, str(forked))])
    painter.wait()
    monkeypatch.setenv("FH_FIGURES_INLINE", "1")
    inline = Painters(1)
    inline.send([files.envelope_draws(result, str(here))])
    names = sorted(os.listdir(forked))
    assert names == sorted(os.listdir(here)) == ["envelope.png", "fit_deviation.png"]  # no job file left
    for name in names:
        assert (forked / name).read_bytes() == (here / name).read_bytes()


@pytest.mark.parametrize("broken", [0, 1])
def test_a_draw_that_fails_is_named(result, tmp_path, broken):
    """The first draw runs in the painter, the second in a process forked from it:
    either failing makes wait() raise and name the job's figures; the other is drawn."""
    draws = [("deviation_figure", result, str(tmp_path / "a.png")),
             ("deviation_figure", result, str(tmp_path / "b.png"))]
    draws[broken] = ("no_such_figure", result, draws[broken][2])
    painter = Painters(1)
    painter.send([draws])
    with pytest.raises(OSError, match=r"could not draw a\.png or b\.png"):
        painter.wait()
    assert [os.path.exists(d[2]) for d in draws] == [k != broken for k in range(2)]
