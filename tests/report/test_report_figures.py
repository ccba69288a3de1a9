"""Report figure conventions of issue 14: resolution and format, round colour levels, legends
that do not cover data, non-overlapping tick labels, the three-view orientation and the marking
of untrimmed map points."""

import io
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from hypergap.mesh import PanelMesh
from hypergap.report.figures import (
    DPI,
    ImageFormat,
    PlainScalarFormatter,
    figure_bytes,
    image_format,
    nice_levels,
    plain_tick_labels,
    plt,
)
from hypergap.report.html import Figure, HtmlReport
from hypergap.report.robustness_plots import (
    NO_TRIM_LABEL,
    gap_margin_figure,
    gap_margin_plot,
    ncsm_nu_figure,
    ncsm_nu_plot,
    path_margin_figure,
)
from hypergap.report.surrogate_plots import fit_figure_png, fit_plot
from hypergap.report.vehicle_views import plot_three_view, three_view_plot

from ._maps import synthetic_map

PATH = [("constant q", (np.linspace(1933.0, 2330.0, 30), np.linspace(23.5e3, 25.9e3, 30)),
         "tab:blue")]


def _round_step(step: float, rtol: float = 1e-9) -> bool:
    """A 1, 2, 2.5 or 5 x 10^k step (Heckbert, "Nice numbers for graph labels", Graphics
    Gems, 1990; matplotlib's MaxNLocator steps)."""
    mant = step / 10.0 ** math.floor(math.log10(step) + 1e-12)
    return any(abs(mant - m) <= rtol * m for m in (1.0, 2.0, 2.5, 5.0, 10.0))


# -- nice levels -------------------------------------------------------------------------------

@settings(max_examples=200, deadline=None)
@given(st.floats(-1e4, 1e4), st.floats(1e-6, 1e4), st.integers(4, 20), st.booleans())
def test_nice_levels_cover_the_range_with_a_round_step(lo, width, n, symmetric):
    hi = lo + width
    lv = nice_levels(lo, hi, n, symmetric=symmetric)
    step = np.diff(lv)
    # covering: first level <= lo, last >= hi (relative slack: float rounding of the levels)
    tol = 1e-9 * max(abs(lo), abs(hi), width)
    assert lv[0] <= lo + tol and lv[-1] >= hi - tol
    if symmetric:
        assert lv[0] == pytest.approx(-lv[-1], abs=tol)
    # a difference of two levels carries their float spacing: eps * |level| / step, relative
    rtol = 1e-9 + 8.0 * np.finfo(float).eps * float(np.max(np.abs(lv))) / float(step[0])
    assert np.allclose(step, step[0], rtol=max(rtol, 1e-9))
    assert _round_step(float(step[0]), rtol)
    assert lv.size - 1 <= n + 2  # MaxNLocator may add one interval at each end to cover


def test_nice_levels_replace_the_odd_colour_bar_values_of_issue_14():
    # the baseline map spanned -24.941 .. -19.966 dB with linspace levels (-19.966 ticks)
    lv = nice_levels(-24.941, -19.966, 12)
    assert _round_step(float(lv[1] - lv[0]))
    assert np.allclose(lv / 0.5, np.round(lv / 0.5), atol=1e-9)


# -- formats ------------------------------------------------------------------------------------

def test_image_format_from_signature():
    # PNG signature: ISO/IEC 15948 (PNG) section 5.2; SVG: an XML document with an svg root
    assert image_format(b"\x89PNG\r\n\x1a\n" + b"\0" * 8) is ImageFormat.PNG
    assert image_format(b'<?xml version="1.0"?>\n<svg xmlns="x"></svg>') is ImageFormat.SVG
    assert ImageFormat.SVG.mime == "image/svg+xml" and ImageFormat.PNG.suffix == ".png"
    with pytest.raises(ValueError, match="neither PNG nor SVG"):
        image_format(b"GIF89a")


def test_figure_bytes_keeps_the_lighter_format_and_the_resolution():
    fig, ax = plt.subplots(figsize=(4.0, 3.0))
    ax.plot([0, 1, 2], [0, 1, 0])  # three points: the vector file is lighter
    light = figure_bytes(fig)
    assert image_format(light) is ImageFormat.SVG
    fig, ax = plt.subplots(figsize=(4.0, 3.0))
    rng = np.random.default_rng(1)
    ax.scatter(rng.normal(size=20_000), rng.normal(size=20_000), s=2)  # raster is lighter
    heavy = figure_bytes(fig)
    assert image_format(heavy) is ImageFormat.PNG
    img = Image.open(io.BytesIO(heavy))
    # pHYs stores pixels per metre as an integer: 150 dpi = 5905.5 /m, so +-0.02 dpi
    assert img.info["dpi"][0] == pytest.approx(DPI, abs=0.02)
    assert DPI >= 150


def test_svg_figures_are_embedded_with_their_mime_type():
    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    ax.plot([0, 1], [1, 0])
    svg = figure_bytes(fig, ImageFormat.SVG)
    rep = HtmlReport("t")
    rep.section("s").figure(Figure("line", svg))
    assert "data:image/svg+xml;base64," in rep.render()


def _png_size_in(data: bytes) -> tuple[float, float]:
    img = Image.open(io.BytesIO(data))
    return img.size[0] / DPI, img.size[1] / DPI


def _fit_args(coefficient="Cm"):
    rng = np.random.default_rng(0)
    y = rng.uniform(-0.0088, 0.0075, 300)  # the Cm range whose tick labels overlapped
    a = np.linspace(-1.0, 7.0, 17)
    mc = np.array([0.004 + 5e-4 * a - 0.003 * k for k in range(4)])
    return dict(coefficient=coefficient, y_model=y, y_fit=y + rng.normal(0, 1.2e-4, y.size),
                alphas_deg=a, delta_es_deg=[-10, 0, 10, 20], model_curves=mc,
                fit_curves=mc + 1e-4, condition="Mach 7, 25.9 km, phi 0.5",
                metrics_text="held-out VAF 99.91 %, RMSE 0.000125")


@pytest.mark.parametrize("render", [
    lambda: ncsm_nu_figure(synthetic_map(), path=PATH, terminal=(2336.0, 26.6e3)),
    lambda: gap_margin_figure([synthetic_map(), synthetic_map("terminal point")], path=PATH),
], ids=["ncsm_nu", "gap_margin"])
def test_raster_figures_kind_and_size(render):
    data = render()
    assert image_format(data) is ImageFormat.PNG
    assert 20_000 < len(data) < 800_000  # bytes: a real picture, not a page-weight hog
    w, h = _png_size_in(data)
    # <= 10.5 in (plus the outside legend) keeps 8.5 pt text >= 10 px on a 1024 px page
    assert 8.0 < w < 11.5 and 3.0 < h < 7.0


def test_fit_figure_kind_and_size():
    data = fit_figure_png(**_fit_args())
    assert image_format(data) is ImageFormat.PNG
    assert 20_000 < len(data) < 800_000
    w, h = _png_size_in(data)
    assert 8.0 < w < 11.5 and 3.0 < h < 7.0


def test_path_margin_figure_is_a_light_vector_file():
    t = np.linspace(0.0, 316.0, 60)
    data = path_margin_figure([("ascent start", t, 0.09 - 1e-4 * t, 4e-4 * t),
                               ("terminal point", t, 0.077 + 2e-5 * t, 0.136 - 4e-4 * t)])
    assert image_format(data) is ImageFormat.SVG
    assert 5_000 < len(data) < 400_000


# -- legends, ticks -----------------------------------------------------------------------------

def _overlaps(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def _legends_clear_of_axes(fig):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    assert legends
    data_axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    for leg in legends:
        box = leg.get_window_extent(r)
        for ax in data_axes:
            assert not _overlaps(box, ax.get_window_extent(r)), leg.get_texts()[0].get_text()


def test_fit_legend_does_not_cover_the_curves():
    fig = fit_plot(**_fit_args())
    _legends_clear_of_axes(fig)
    plt.close(fig)


def test_map_legends_do_not_cover_the_maps():
    for fig in (ncsm_nu_plot(synthetic_map(), path=PATH, terminal=(2336.0, 26.6e3)),
                gap_margin_plot([synthetic_map(), synthetic_map("terminal point")], path=PATH)):
        _legends_clear_of_axes(fig)
        plt.close(fig)


def test_cm_parity_tick_labels_do_not_overlap():
    fig = fit_plot(**_fit_args())
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    parity = fig.axes[0]
    for axis in (parity.xaxis, parity.yaxis):
        boxes = [t.get_window_extent(r) for t in axis.get_ticklabels() if t.get_text()]
        assert len(boxes) >= 3
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                assert not _overlaps(boxes[i], boxes[j])
    plt.close(fig)


_SUPER = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")


_NUMBER = re.compile("([+-]?[0-9.]*?)(?:×?10([⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+))?")


def _read_number(text: str) -> float:
    """A tick label or offset term as a float: unicode minus, ``m×10ⁿ``, ``×10ⁿ``, ``10ⁿ``."""
    m = _NUMBER.fullmatch(text.replace("\u2212", "-"))
    assert m, text
    mant, exp = m.groups()
    if exp is None:
        return float(mant)
    sign = -1.0 if mant.startswith("-") else 1.0
    return sign * float(mant.lstrip("+-") or 1.0) * 10.0 ** int(exp.translate(_SUPER))


def _offset_terms(offset: str) -> tuple[float, float]:
    """(factor, additive offset) of an offset text such as ``×10⁻³+2.5×10⁴``."""
    factor, body = 1.0, offset.replace("\u2212", "-")
    m = re.match("×10([⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+)", body)
    if m:
        factor, body = 10.0 ** int(m.group(1).translate(_SUPER)), body[m.end():]
    return factor, (_read_number(body) if body else 0.0)


@settings(max_examples=60, deadline=None)
@given(st.floats(-8.0, 8.0), st.floats(-3.0, 3.0), st.floats(0.0, 1.0))
def test_plain_tick_labels_read_back_to_the_tick_positions(log_scale, log_width, shift):
    # invariant: label x factor + offset = tick location (matplotlib ScalarFormatter's
    # documented offset / scientific notation), now written without mathtext
    scale, width = 10.0 ** log_scale, 10.0 ** log_width
    lo = shift * scale * 1e4
    fig, ax = plt.subplots(figsize=(4.0, 3.0))
    ax.plot([0.0, 1.0], [lo, lo + width * scale])
    plain_tick_labels(fig)
    fig.canvas.draw()
    axis = ax.yaxis
    assert type(axis.get_major_formatter()) is PlainScalarFormatter
    factor, add = _offset_terms(axis.get_offset_text().get_text())
    locs = axis.get_majorticklocs()
    labels = [t.get_text() for t in axis.get_ticklabels()]
    span = float(np.ptp(locs)) or 1.0
    for loc, text in zip(locs, labels):
        assert "$" not in text
        # labels are rounded to the step's digits: within 1e-6 of the tick span
        assert _read_number(text) * factor + add == pytest.approx(loc, abs=1e-6 * span)
    plt.close(fig)


def test_cm_parity_offset_factor_is_a_superscript_power_of_ten():
    fig = fit_plot(**_fit_args())
    fig.canvas.draw()
    parity = fig.axes[0]
    for axis in (parity.xaxis, parity.yaxis):
        assert axis.get_offset_text().get_text() == "×10⁻³"
        assert not any("$" in t.get_text() for t in axis.get_ticklabels())
    plt.close(fig)


def test_colour_bar_ticks_are_round():
    fig = ncsm_nu_plot(synthetic_map())
    fig.canvas.draw()
    cbars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert len(cbars) == 2
    for cax in cbars:
        ticks = np.array([t for t in cax.get_yticks()
                          if cax.get_ylim()[0] <= t <= cax.get_ylim()[1]])
        assert ticks.size >= 3
        step = float(np.diff(ticks)[0])
        assert _round_step(step)
        assert np.allclose(ticks / step, np.round(ticks / step), atol=1e-6)
    # every tick sits on a colour boundary (a contour level) of its map
    levels = np.concatenate([c.levels for ax in fig.axes for c in ax.collections
                             if hasattr(c, "levels")])
    for cax in cbars:
        for t in cax.get_yticks():
            if cax.get_ylim()[0] <= t <= cax.get_ylim()[1]:
                assert np.min(np.abs(levels - t)) < 1e-9 * max(1.0, abs(t))
    plt.close(fig)


# -- untrimmed points ---------------------------------------------------------------------------

def _no_trim_lines(fig):
    return [ln for ax in fig.axes for ln in ax.get_lines()
            if ln.get_label().startswith("no trim")]


@pytest.mark.parametrize("plot", [
    lambda m: ncsm_nu_plot(m),
    lambda m: gap_margin_plot([m]),
], ids=["ncsm_nu", "gap_margin"])
def test_untrimmed_points_are_marked_and_counted(plot):
    m = synthetic_map(n_bad=2)
    fig = plot(m)
    lines = _no_trim_lines(fig)
    assert lines and all(ln.get_label() == NO_TRIM_LABEL.format(n=2) for ln in lines)
    # the crosses sit on the two untrimmed grid points (top-left corner), in [m/s] and [km]
    x, y = lines[0].get_data()
    np.testing.assert_allclose(np.sort(x), m.velocities[:2])
    np.testing.assert_allclose(y, [m.altitudes[-1] / 1e3] * 2)
    texts = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    assert "no trim (2 points)" in texts
    plt.close(fig)
    fig = plot(synthetic_map(n_bad=0))
    assert not _no_trim_lines(fig)
    plt.close(fig)


# -- three-view ---------------------------------------------------------------------------------

def _two_plates():
    """A flat plate at y = +2..+4 tagged "wing" (blue) and one at y = -4..-2 tagged "cowl"
    (grey), both facing up."""
    v = np.array([[0, 2, 0], [4, 2, 0], [0, 4, 0], [4, 4, 0],
                  [0, -4, 0], [4, -4, 0], [0, -2, 0], [4, -2, 0]], dtype=float)
    f = np.array([[0, 1, 2], [1, 3, 2], [4, 5, 6], [5, 7, 6]])
    return PanelMesh(v, f, tags=[0, 0, 1, 1], tag_names=("wing", "cowl"), allow_open=True)


def _pixel(fig, ax, x, y):
    fig.canvas.draw()
    buf = np.asarray(fig.canvas.buffer_rgba())
    px, py = ax.transData.transform((x, y))
    return buf[int(round(buf.shape[0] - py)), int(round(px)), :3].astype(float) / 255.0


def test_three_view_top_view_shows_starboard_up_as_seen_from_above():
    # body frame x aft, y starboard, z up (right-handed): seen from above with x to the right,
    # +y must point up the page, so the starboard (+y) wing plots above the port (-y) cowl
    fig = three_view_plot(_two_plates())
    top, side, front = fig.axes[:3]
    assert top.get_title().startswith("top view")
    assert not top.yaxis_inverted()
    assert top.transData.transform((2.0, 3.0))[1] > top.transData.transform((2.0, -3.0))[1]
    starboard, port = _pixel(fig, top, 2.0, 3.0), _pixel(fig, top, 2.0, -3.0)
    assert starboard[2] - starboard[0] > 0.15  # wing #8fb0e0: blue
    assert abs(port[2] - port[0]) < 0.05  # cowl #707070: grey
    # the front view is seen from ahead (looking aft): starboard on the left
    assert front.transData.transform((3.0, 0.0))[0] < front.transData.transform((-3.0, 0.0))[0]
    assert "starboard" in top.get_ylabel() and "left" in front.get_xlabel()
    # a colour key of the tags
    texts = [t.get_text() for ax in fig.axes if ax.get_legend()
             for t in ax.get_legend().get_texts()]
    assert {"wing", "cowl"} <= set(texts)
    plt.close(fig)


def test_three_view_file(tmp_path):
    p = plot_three_view(_two_plates(), tmp_path / "v.png", title="plates")
    data = p.read_bytes()
    assert image_format(data) is ImageFormat.PNG and len(data) > 10_000
    assert Image.open(p).info["dpi"][0] == pytest.approx(DPI, abs=0.02)


def _closed_box():
    """A closed box x 0..4, y -1..1, z -0.5..0.5 (outward faces): top faces tagged "wing"
    (blue #8fb0e0), the port side (y = -1) "elevon" (dark blue #3060c0), the rest "cowl"
    (grey #707070)."""
    v = np.array([[x, y, z] for x in (0.0, 4.0) for y in (-1.0, 1.0) for z in (-0.5, 0.5)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    f = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    mesh = PanelMesh(v, f, tags=[0] * 12, tag_names=("cowl",), orient="outward")
    tags = np.where(mesh.normals[:, 2] > 0.5, 1, np.where(mesh.normals[:, 1] < -0.5, 2, 0))
    return PanelMesh(mesh.vertices, mesh.faces, tags=tags, tag_names=("cowl", "wing", "elevon"))


def test_three_view_of_a_closed_mesh_shows_the_faces_towards_the_viewer():
    # only the faces turned towards the viewer are drawn (back-face culling of a closed
    # mesh): seen from above the top (blue), from port the port side (dark blue)
    mesh = _closed_box()
    assert mesh.is_closed
    fig = three_view_plot(mesh)
    top, side = fig.axes[:2]
    up = _pixel(fig, top, 2.0, 0.0)
    assert up[2] - up[0] > 0.15 and up[1] > 0.55  # #8fb0e0 (shaded), not #707070
    port = _pixel(fig, side, 2.0, 0.0)
    assert port[2] - port[0] > 0.3 and port[1] < 0.45  # #3060c0 (shaded)
    # the faces drawn: the 2 top triangles in the top view, the 2 port ones in the side view
    counts = [len(ax.collections[0].get_paths()) for ax in (top, side)]
    assert counts == [2, 2]
    plt.close(fig)


def test_png_is_cropped_to_the_drawn_content_plus_the_pad():
    # a 1 x 0.5 in black rectangle on a 6 x 4 in white figure: the PNG holds the rectangle
    # and PAD on each side, at DPI (exact geometry, +-2 px for anti-aliased edges)
    from hypergap.report.figures import PAD

    fig = plt.figure(figsize=(6.0, 4.0))
    fig.add_artist(plt.Rectangle((0.25, 0.5), 1.0 / 6.0, 0.5 / 4.0, color="k", lw=0,
                                 transform=fig.transFigure))
    img = Image.open(io.BytesIO(figure_bytes(fig, ImageFormat.PNG)))
    assert img.mode == "RGB"  # opaque figures: no alpha channel
    assert img.size[0] == pytest.approx((1.0 + 2 * PAD) * DPI, abs=2)
    assert img.size[1] == pytest.approx((0.5 + 2 * PAD) * DPI, abs=2)
    assert img.info["dpi"][0] == pytest.approx(DPI, abs=0.02)
    px = np.asarray(img)
    assert px[img.size[1] // 2, img.size[0] // 2].max() < 10  # the rectangle
    assert px[2, 2].min() > 245  # the pad is background


@settings(max_examples=100, deadline=None)
@given(st.floats(-89.0, 89.0), st.floats(-180.0, 180.0))
def test_parallel_projection_frame_is_orthonormal_and_right_handed(elev, azim):
    # screen right, screen up and the direction towards the viewer form a right-handed
    # orthonormal frame (the look-at frame, Foley et al., Computer Graphics, sec. 6.5), with
    # z up the screen: projected lengths along the screen are true lengths
    from hypergap.report.vehicle_views import _parallel_projection

    basis = np.eye(3)[None]  # one "face" whose vertices are the unit vectors
    screen, _, toward = _parallel_projection(basis, elev, azim)
    right, up = screen[0, :, 0], screen[0, :, 1]  # components of x, y, z on each screen axis
    np.testing.assert_allclose([right @ right, up @ up, toward @ toward], 1.0, atol=1e-12)
    np.testing.assert_allclose([right @ up, right @ toward, up @ toward], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(right, up), toward, atol=1e-12)
    assert up[2] >= 0.0  # z points up the screen


def test_parallel_projection_matches_mplot3d_camera_angles():
    # view_init(elev=0, azim=-90) looks from -y: x to the right, z up (matplotlib's mplot3d
    # convention); elev=90 looks down from +z with x to the right for azim=-90
    from hypergap.report.vehicle_views import _parallel_projection

    p = np.array([[[1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]])
    screen, depth, toward = _parallel_projection(p, 0.0, -90.0)
    np.testing.assert_allclose(screen[0, 0], [1.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(toward, [0.0, -1.0, 0.0], atol=1e-12)
    screen, _, toward = _parallel_projection(p, 90.0, -90.0)
    np.testing.assert_allclose(screen[0, 0], [1.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(toward, [0.0, 0.0, 1.0], atol=1e-12)
