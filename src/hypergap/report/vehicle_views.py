"""Three-view and isometric pictures of a vehicle mesh (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.patches import Patch

from hypergap.fileio import atomic_write_bytes
from hypergap.report.figures import plt, png_bytes, styled

__all__ = ["SEAM", "isometric_png", "plot_isometric", "plot_three_view", "three_view_plot"]

_COLORS = {
    "fuselage": "#b0b8c8",
    "ramp": "#e0a040",
    "inlet_capture": "#ff3030",
    "cowl": "#707070",
    "sidewall": "#909090",
    "nozzle_exit": "#ff3030",
    "aftbody": "#d08040",
    "base": "#404040",
    "wing": "#8fb0e0",
    "elevon": "#3060c0",
}


SEAM = 0.3
"""Width of each face's outline, in its own colour [pt]: closes the anti-aliasing cracks
between adjacent faces, which otherwise show as a light mesh pattern."""


def _face_colors(mesh) -> np.ndarray:
    names = mesh.tag_names
    lut = np.array([matplotlib.colors.to_rgba(_COLORS.get(n, "#cccccc")) for n in names])
    return lut[mesh.tags]


def _shade(mesh, colors: np.ndarray, light) -> np.ndarray:
    light = np.asarray(light, dtype=float)
    light = light / np.linalg.norm(light)
    k = 0.45 + 0.55 * np.clip(mesh.normals @ light, 0.0, 1.0)
    out = colors.copy()
    out[:, :3] *= k[:, None]
    return out


def _facing(mesh, toward_viewer) -> np.ndarray:
    """Faces that can be seen from direction ``toward_viewer`` (a parallel projection): on a
    closed outward-oriented mesh a face turned away is always hidden behind one turned
    towards the viewer (back-face culling, Foley et al., *Computer Graphics*, 2nd ed.,
    sec. 15.2.4), so only about half the faces need drawing; an open mesh keeps all."""
    if not mesh.is_closed:
        return np.ones(mesh.n_faces, dtype=bool)
    return mesh.normals @ np.asarray(toward_viewer, dtype=float) > 0.0


def _view(ax, mesh, i: int, j: int, depth: int, sign: float, title: str) -> None:
    """Project the mesh on axes (i, j), painting far faces first along ``depth``.

    ``sign`` = +1 when the viewer looks along -depth (sits on the + side), -1 otherwise.
    """
    tri = mesh.vertices[mesh.faces]
    light = np.zeros(3)
    light[depth] = sign
    seen = np.flatnonzero(_facing(mesh, light))
    order = seen[np.argsort(sign * tri[seen, :, depth].mean(axis=1))]  # far faces first
    light += 0.3
    cols = _shade(mesh, _face_colors(mesh), light)[order]
    pc = PolyCollection(tri[order][:, :, [i, j]], facecolors=cols, edgecolors=cols,
                        linewidths=SEAM)
    ax.add_collection(pc, autolim=False)  # the limits are set below
    pts = mesh.vertices[:, [i, j]]
    ax.set_xlim(pts[:, 0].min() - 0.5, pts[:, 0].max() + 0.5)
    ax.set_ylim(pts[:, 1].min() - 0.5, pts[:, 1].max() + 0.5)
    ax.set_aspect("equal")
    ax.set_title(title)


def _tag_legend(ax, mesh) -> None:
    """Colour key of the surface tags present in the mesh."""
    present = np.unique(mesh.tags)
    handles = [Patch(facecolor=_COLORS.get(mesh.tag_names[k], "#cccccc"), edgecolor="0.3",
                     label=mesh.tag_names[k].replace("_", " ")) for k in present]
    ax.legend(handles=handles, loc="center", title="surface tags", frameon=False,
              ncol=1 if len(handles) <= 6 else 2)
    ax.set_axis_off()


@styled
def three_view_plot(mesh, title: str = ""):
    """Top, side and front views of a :class:`~hypergap.mesh.PanelMesh` at one scale.

    Third-angle layout: the top view (seen from above: x aft to the right, y starboard up, so
    that x, y, z form the right-handed body frame with z towards the viewer) above the side
    view (seen from port: x aft to the right, z up); the front view (seen from ahead: y
    starboard to the left, z up) right of the side view; the tag colour key right of the top
    view.

    Parameters
    ----------
    mesh : PanelMesh
        Vehicle mesh (body frame: x aft, y starboard, z up) [m].
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    lo, hi = mesh.vertices.min(axis=0) - 0.5, mesh.vertices.max(axis=0) + 0.5
    dx, dy, dz = np.maximum(hi - lo, 1e-9)
    fig = plt.figure(figsize=(10.0, 10.0 * (dy + dz) / (dx + dy) + 1.6), layout="constrained")
    gs = fig.add_gridspec(2, 2, width_ratios=[dx, dy], height_ratios=[dy, dz])
    top = fig.add_subplot(gs[0, 0])
    side = fig.add_subplot(gs[1, 0], sharex=top)
    front = fig.add_subplot(gs[1, 1], sharey=side)
    _view(top, mesh, 0, 1, 2, 1.0, "top view, from above")
    top.set_xlabel("x aft [m]")
    top.set_ylabel("y starboard (up) [m]")
    _view(side, mesh, 0, 2, 1, -1.0, "side view, from port")
    side.set_xlabel("x aft [m]")
    side.set_ylabel("z up [m]")
    _view(front, mesh, 1, 2, 0, -1.0, "front view, from ahead")
    front.invert_xaxis()
    front.set_xlabel("y starboard (left) [m]")
    front.tick_params(labelleft=False)
    _tag_legend(fig.add_subplot(gs[0, 1]), mesh)
    if title:
        fig.suptitle(title)
    return fig


def plot_three_view(mesh, path: str | Path, title: str = "") -> Path:
    """Write :func:`three_view_plot` as a PNG (thousands of shaded panels: a raster is
    lighter than SVG).

    Parameters
    ----------
    mesh : PanelMesh
        Vehicle mesh (body frame: x aft, y starboard, z up) [m].
    path : str or Path
        Output PNG.
    title : str
        Figure title.

    Returns
    -------
    Path
        The written file.
    """
    p = Path(path)
    atomic_write_bytes(p, png_bytes(three_view_plot(mesh, title)))
    return p


def plot_isometric(mesh, path: str | Path, title: str = "") -> Path:
    """Write :func:`isometric_png` to ``path``; returns the path."""
    p = Path(path)
    atomic_write_bytes(p, isometric_png(mesh, title))
    return p


def _parallel_projection(tri, elev: float, azim: float):
    """Screen coordinates (n, 3, 2), depth (n,) of each face's centroid (larger: nearer) and
    the unit vector towards the viewer, for a parallel projection seen from elevation ``elev``
    and azimuth ``azim`` [deg] with z up the screen (the camera angles of
    :meth:`mpl_toolkits.mplot3d.axes3d.Axes3D.view_init`; the look-at frame of Foley et al.,
    *Computer Graphics*, 2nd ed., sec. 6.5: right = forward x up, up = right x forward)."""
    e, a = np.radians(elev), np.radians(azim)
    toward = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    up = np.cross(right, -toward)
    screen = np.stack([tri @ right, tri @ up], axis=-1)
    return screen, tri.mean(axis=1) @ toward, toward


@styled
def isometric_png(mesh, title: str = "") -> bytes:
    """PNG of shaded isometric views of a mesh from above and from below, coloured by tag.

    Parameters
    ----------
    mesh : PanelMesh
        Vehicle mesh [m].
    title : str
        Figure title.
    """
    fig = plt.figure(figsize=(10.0, 4.6))
    tri = mesh.vertices[mesh.faces]
    for k, (elev, azim, name) in enumerate(((25.0, -125.0, "from above"),
                                            (-25.0, -125.0, "from below"))):
        ax = fig.add_axes((0.5 * k, 0.0, 0.5, 0.85))
        light = (-0.3, -0.5, 1.0) if elev > 0 else (-0.3, -0.5, -1.0)
        screen, depth, toward = _parallel_projection(tri, elev, azim)
        seen = np.flatnonzero(_facing(mesh, toward))
        order = seen[np.argsort(depth[seen])]  # far faces first (painter's algorithm)
        cols = _shade(mesh, _face_colors(mesh), light)[order]
        ax.add_collection(PolyCollection(screen[order], facecolors=cols, edgecolors=cols,
                                         linewidths=SEAM), autolim=False)
        pts = screen.reshape(-1, 2)
        ax.set_xlim(pts[:, 0].min(), pts[:, 0].max())
        ax.set_ylim(pts[:, 1].min(), pts[:, 1].max())
        ax.set_aspect("equal", anchor="N")  # both titles on one line
        ax.set_title(name)
        ax.set_axis_off()
    if title:
        fig.suptitle(title)
    return png_bytes(fig)
