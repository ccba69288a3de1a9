"""The report's figures rendered in forked workers (issue 14, "Speed"): the same files and the
same page order whatever the number of workers, costliest figure first, errors not swallowed."""

import numpy as np
import pytest

from hypergap.pipeline.report_figures import FigureJob, render_figures
from hypergap.report.figures import ImageFormat, image_format, plt


def _line():
    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    ax.plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.0])
    return fig


def _scatter():
    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    rng = np.random.default_rng(3)
    ax.scatter(rng.normal(size=4000), rng.normal(size=4000), s=2)
    return fig


def _jobs():
    return [
        FigureJob("line", "a line (SVG kept)", _line, cost=0.1),
        FigureJob("scatter", "a scatter as PNG", _scatter, ImageFormat.PNG, cost=2.0),
        FigureJob("raw", "bytes as they are", lambda: b"\x89PNG\r\n\x1a\n" + b"0" * 16),
        FigureJob("line_png", "a line forced to PNG", _line, ImageFormat.PNG, cost=1.0),
    ]


def test_figures_do_not_depend_on_the_number_of_workers(tmp_path):
    runs = {}
    for workers in (1, 2):
        figs = tmp_path / f"w{workers}"
        figs.mkdir()
        counts = []
        out = render_figures(_jobs(), figs, lambda i, n: counts.append((i, n)), workers=workers)
        assert list(out) == ["line", "scatter", "raw", "line_png"]  # the page's order
        assert counts[0] == (0, 4) and counts[-1] == (4, 4)
        assert [image_format(f.png) for f in out.values()] == [
            ImageFormat.SVG, ImageFormat.PNG, ImageFormat.PNG, ImageFormat.PNG]
        assert out["line"].caption == "a line (SVG kept)"
        files = {p.name: p.read_bytes() for p in figs.iterdir()}
        assert set(files) == {"line.svg", "scatter.png", "raw.png", "line_png.png"}
        assert all(files[f"{k}{image_format(f.png).suffix}"] == f.png for k, f in out.items())
        runs[workers] = out
    assert {k: f.png for k, f in runs[1].items()} == {k: f.png for k, f in runs[2].items()}


def _fails():
    raise RuntimeError("figure bug")


def test_a_failing_figure_is_raised_not_swallowed(tmp_path):
    jobs = _jobs()[:2] + [FigureJob("bad", "raises", _fails)]
    for workers in (1, 2):
        with pytest.raises(RuntimeError, match="figure bug"):
            render_figures(jobs, tmp_path, workers=workers)
