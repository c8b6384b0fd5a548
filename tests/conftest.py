"""Shared fixtures."""
import os
from pathlib import Path

import pytest


@pytest.fixture
def figure_texts(monkeypatch):
    """``{file name: [every text of the figure]}`` of each figure saved during the test (titles,
    axis labels, tick labels, legends), recorded as matplotlib's ``Figure.savefig`` writes it."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.text import Text

    texts = {}
    savefig = Figure.savefig

    def recording(fig, fname, *args, **kwargs):
        # hybrid.output.write_figure renders into a buffer named after the file
        texts[Path(getattr(fname, "name", fname)).name] = [t.get_text() for t in fig.findobj(Text)]
        return savefig(fig, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", recording)
    return texts


@pytest.fixture
def umask_022():
    """The process umask 022 for the test (files then get mode 0644), restored after."""
    old = os.umask(0o022)
    yield
    os.umask(old)
