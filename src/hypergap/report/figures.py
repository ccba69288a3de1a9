"""Shared matplotlib setup of the report figures: Agg backend, style, image formats, helpers.

Conventions of every report figure (issue 14):

* raster output at :data:`DPI` (150) and, where the vector file is lighter, SVG
  (:func:`figure_bytes` renders both and keeps the smaller unless a format is forced);
* fonts of at least 8.5 pt on figures at most 10.5 in wide, so that text stays >= 10 px on a
  1024 px page (the report's column is ~1000 px; a figure W in wide is drawn at ~1000/W px per
  inch, so a p-pt font appears ~p * 1000 / (72 W) px high);
* legends outside the axes (:func:`legend_below`) or at the best free spot;
* colour levels and colour-bar ticks at "nice" values (:func:`nice_levels`, the 1-2-2.5-5
  steps of :class:`matplotlib.ticker.MaxNLocator`);
* tick labels as plain text (:class:`PlainScalarFormatter`: unicode minus, the offset factor
  as ``×10⁻³`` in superscript digits): mathtext tick labels looked the same but every one was
  parsed by pyparsing on every draw, most of the report's rendering time (issue 14, "Speed").
"""

from __future__ import annotations

import functools
import io
import re
from enum import Enum

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.backends.backend_svg import FigureCanvasSVG  # noqa: E402
from matplotlib.colors import to_rgb  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.ticker import MaxNLocator, ScalarFormatter  # noqa: E402
from PIL import Image  # noqa: E402

__all__ = ["DPI", "PAD", "STYLE", "ImageFormat", "PlainScalarFormatter", "figure_bytes",
           "image_format", "legend_below", "level_ticks", "nice_levels", "nice_ticks",
           "plain_tick_labels", "plt", "png_bytes", "styled"]

DPI = 150
"""Raster resolution of every report figure [dots per inch]."""

STYLE = {
    "font.size": 10.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 10.0,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
    "legend.fontsize": 8.5,
    "figure.titlesize": 11.0,
    "svg.fonttype": "path",  # glyphs as shared paths: identical in every browser
    "svg.hashsalt": "hypergap",  # deterministic ids: same inputs, same bytes
    "axes.formatter.limits": (-3, 4),  # 1e-3 .. 1e4 plain, outside an offset factor
    "axes.formatter.use_mathtext": False,  # plain tick labels (PlainScalarFormatter)
}
"""matplotlib rcParams applied while a report figure is drawn and saved."""

_SUPERSCRIPT = str.maketrans("0123456789-\u2212", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁻")
_ORDER = re.compile("^1e([-\u2212]?[0-9]+)")  # matplotlib's plain order of magnitude
_E_NOTATION = re.compile("([0-9.]+)e\\+?([-\u2212]?[0-9]+)")  # an offset like 2.59e4


def _power(exponent: str) -> str:
    return "10" + exponent.translate(_SUPERSCRIPT)


class PlainScalarFormatter(ScalarFormatter):
    """:class:`matplotlib.ticker.ScalarFormatter` with plain-text labels and the offset factor
    in unicode superscripts (``×10⁻³`` instead of ``1e−3``).

    With ``axes.formatter.use_mathtext`` the labels look alike but are mathtext strings
    (``$\\mathdefault{0.5}$``), each parsed by pyparsing whenever a figure is laid out (the
    parse cache holds 50 strings); plain text is measured by FreeType directly.
    """

    def __init__(self, useOffset=None, useLocale=None) -> None:
        super().__init__(useOffset=useOffset, useMathText=False, useLocale=useLocale)

    def get_offset(self) -> str:
        """The offset text: ``×10ⁿ`` for the order of magnitude, then any additive offset
        (``+2.59×10⁴``)."""
        s = _ORDER.sub(lambda m: "×" + _power(m.group(1)), super().get_offset())
        return _E_NOTATION.sub(lambda m: ("" if m.group(1) == "1" else m.group(1) + "×")
                               + _power(m.group(2)), s)


def plain_tick_labels(fig):
    """Give every axis of ``fig`` that has matplotlib's default ScalarFormatter a
    :class:`PlainScalarFormatter` (its offset setting kept); returns ``fig``.

    Applied by :func:`styled` to the figures it returns and before every save, so that the
    file shows what the returned figure shows.
    """
    with matplotlib.rc_context(STYLE):
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis, getattr(ax, "zaxis", None)):
                f = None if axis is None else axis.get_major_formatter()
                if type(f) is ScalarFormatter:
                    axis.set_major_formatter(PlainScalarFormatter(
                        useOffset=f.get_useOffset(), useLocale=f.get_useLocale()))
    return fig


class ImageFormat(Enum):
    """File format of a rendered figure."""

    PNG = "png"
    SVG = "svg"

    @property
    def mime(self) -> str:
        """MIME type for a data URI."""
        return "image/png" if self is ImageFormat.PNG else "image/svg+xml"

    @property
    def suffix(self) -> str:
        """File name suffix, with the dot."""
        return f".{self.value}"


def styled(func):
    """Decorator: draw (and save) a figure under :data:`STYLE`."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with matplotlib.rc_context(STYLE):
            out = func(*args, **kwargs)
        return plain_tick_labels(out) if isinstance(out, Figure) else out

    return wrapper


PAD = 0.1
"""White margin kept around a figure's drawn content [in] (matplotlib's ``savefig.pad_inches``)."""


def _png(fig, dpi: int) -> bytes:
    """One Agg draw at ``dpi`` (the layout engine runs inside it), cropped to the drawn pixels
    plus :data:`PAD`, as an RGB PNG (the figures are opaque: no alpha channel to store).

    ``savefig(bbox_inches="tight")`` drew every figure twice (once with drawing disabled, to
    lay it out and measure it) and asked every artist for its extent; cropping the pixels that
    differ from the figure's background gives the same picture from one draw.  3-D axes keep
    a cube of empty space around a slender vehicle, which the crop removes as well.
    """
    old_canvas, old_dpi = fig.canvas, fig.dpi
    try:
        fig.set_dpi(dpi)
        canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba()).copy()  # the canvas may go with the figure's
    finally:
        fig.set_canvas(old_canvas)  # as _svg: the figure keeps the canvas it came with
        fig.set_dpi(old_dpi)
    background = np.append(np.round(np.asarray(to_rgb(fig.get_facecolor())) * 255.0), 255.0)
    # one 32-bit comparison per pixel: RGBA differs from the opaque background
    ink = rgba.view(np.uint32)[..., 0] != background.astype(np.uint8).view(np.uint32)[0]
    rows, cols = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
    if rows.size:
        pad = int(round(PAD * dpi))
        rgba = rgba[max(rows[0] - pad, 0):rows[-1] + pad + 1,
                    max(cols[0] - pad, 0):cols[-1] + pad + 1]
    rgb = np.ascontiguousarray(rgba[..., :3])
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="png", dpi=(dpi, dpi))
    return buf.getvalue()


def _svg(fig) -> bytes:
    """The figure as SVG from one draw (the layout engine runs inside it), at its own size.

    ``savefig`` first draws the figure with drawing disabled to lay it out; the SVG canvas's
    own draw lays it out as well.  No tight crop: the report's vector figures are line plots
    whose constrained layout already fills the figure.
    """
    old_canvas, old_dpi = fig.canvas, fig.dpi
    buf = io.BytesIO()
    try:
        FigureCanvasSVG(fig).print_svg(buf, metadata={"Date": None})
    finally:
        fig.set_canvas(old_canvas)
        fig.set_dpi(old_dpi)
    return buf.getvalue()


def _render(fig, fmt: ImageFormat, dpi: int) -> bytes:
    plain_tick_labels(fig)
    with matplotlib.rc_context(STYLE):
        return _svg(fig) if fmt is ImageFormat.SVG else _png(fig, dpi)


def figure_bytes(fig, fmt: ImageFormat | None = None, *, dpi: int = DPI,
                 close: bool = True) -> bytes:
    """Render a figure to PNG or SVG bytes and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    fmt : ImageFormat, optional
        Forced format; by default both are rendered and the smaller file is kept (SVG where
        the vector file is lighter, as issue 14 asks).
    dpi : int
        Raster resolution [1/in].
    close : bool
        Close the figure afterwards (keep it open to return it as well).

    Returns
    -------
    bytes
        The file; :func:`image_format` tells which format it is.  A PNG is cropped to the
        drawn content plus :data:`PAD`; an SVG keeps the figure's size.
    """
    try:
        if fmt is not None:
            return _render(fig, fmt, dpi)
        png = _render(fig, ImageFormat.PNG, dpi)
        svg = _render(fig, ImageFormat.SVG, dpi)
        return svg if len(svg) < len(png) else png
    finally:
        if close:
            plt.close(fig)


def png_bytes(fig, dpi: int = DPI) -> bytes:
    """Render a figure to PNG bytes at ``dpi`` [1/in] and close it."""
    return figure_bytes(fig, ImageFormat.PNG, dpi=dpi)


def image_format(data: bytes) -> ImageFormat:
    """Format of rendered figure bytes, from the file signature.

    Raises
    ------
    ValueError
        If the bytes are neither PNG nor SVG.
    """
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return ImageFormat.PNG
    head = data[:512].lstrip()
    if head.startswith(b"<?xml") or head.startswith(b"<svg"):
        if b"<svg" in data[:4096]:
            return ImageFormat.SVG
    raise ValueError(f"figure bytes are neither PNG nor SVG (start {data[:16]!r})")


def nice_levels(lo: float, hi: float, n: int = 14, *, symmetric: bool = False) -> np.ndarray:
    """Contour levels at round values covering [lo, hi].

    Parameters
    ----------
    lo, hi : float
        Data range to cover (finite).
    n : int
        Upper bound on the number of intervals.
    symmetric : bool
        Levels symmetric about 0 (for a diverging colour map of a signed quantity).

    Returns
    -------
    numpy.ndarray
        Increasing levels with a 1, 2, 2.5 or 5 x 10^k step (MaxNLocator's steps); the first
        is <= lo and the last >= hi.
    """
    lo, hi = float(lo), float(hi)
    if symmetric:
        b = max(abs(lo), abs(hi))
        lo, hi = -b, b
    if not hi > lo:
        pad = 0.5 * (abs(lo) if lo else 1.0)
        lo, hi = lo - pad, hi + pad
    return MaxNLocator(nbins=n, steps=[1, 2, 2.5, 5, 10], symmetric=symmetric).tick_values(lo, hi)


def nice_ticks(n: int = 6) -> MaxNLocator:
    """Tick locator at round values (1, 2, 2.5, 5 x 10^k steps), at most ``n`` intervals;
    used for colour bars, whose default ticks follow the contour levels."""
    return MaxNLocator(nbins=n, steps=[1, 2, 2.5, 5, 10])


def level_ticks(levels, max_ticks: int = 9) -> np.ndarray:
    """Colour-bar ticks on a subset of evenly spaced contour ``levels``: every k-th level,
    starting where the level is a multiple of k steps, so that each tick sits on a colour
    boundary and stays a round number."""
    levels = np.asarray(levels, dtype=float)
    if levels.size < 2:
        return levels
    step = float(levels[1] - levels[0])
    k = max(1, int(np.ceil((levels.size - 1) / (max_ticks - 1))))
    while k > 1 and not _round_step(k * step):
        k += 1
    multiple = np.abs(levels / (k * step) - np.round(levels / (k * step))) < 1e-6
    start = int(np.argmax(multiple)) if multiple.any() else 0
    return levels[start::k]


def _round_step(step: float) -> bool:
    mant = step / 10.0 ** np.floor(np.log10(step) + 1e-12)
    return any(abs(mant - m) < 1e-6 for m in (1.0, 2.0, 2.5, 5.0, 10.0))


def legend_below(fig, axes=None, *, ncol: int | None = None, handles=None, labels=None):
    """One legend for the figure, centred below the axes (it never covers data).

    The figure must use the constrained layout (which makes room for an ``"outside"``
    legend).  Duplicate labels are merged.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    axes : sequence of Axes, optional
        Where to collect the handles (default: all axes of the figure).
    ncol : int, optional
        Columns (default: all entries on one row, at most 4).
    handles, labels : list, optional
        Explicit entries instead of collected ones.
    """
    if handles is None:
        seen: dict[str, object] = {}
        for ax in (fig.axes if axes is None else axes):
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if not lab.startswith("_") and lab not in seen:
                    seen[lab] = h
        labels, handles = list(seen), list(seen.values())
    if not handles:
        return None
    ncol = ncol or min(4, len(handles))
    return fig.legend(handles, labels, loc="outside lower center", ncol=ncol, frameon=False)
