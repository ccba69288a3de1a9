"""Surface pressure coefficient on the vehicle mesh: views from below and from above."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import PolyCollection

from hypergap.report.figures import nice_ticks, plt, png_bytes, styled
from hypergap.report.vehicle_views import SEAM

__all__ = ["cp_field_png"]


@styled
def cp_field_png(mesh, cp, *, title: str = "") -> bytes:
    """PNG of Cp per panel seen from below (windward) and from above (leeward).

    Both views keep the body axes of the three-view's top view (x aft to the right, y
    starboard up), so the view from below is its mirror image: labelled on the axis.

    Parameters
    ----------
    mesh : PanelMesh
        Vehicle mesh (x aft, y starboard, z up) [m].
    cp : array_like, shape (n_faces,)
        Pressure coefficient per panel [-] (NaN panels drawn grey).
    title : str
        Figure title (e.g. the flight condition).
    """
    cp = np.asarray(cp, dtype=float)
    tri = mesh.vertices[mesh.faces]
    finite = np.isfinite(cp)
    lo, hi = (np.percentile(cp[finite], [1, 99]) if finite.any() else (0.0, 1.0))
    norm = plt.Normalize(lo, hi if hi > lo else lo + 1e-6)
    cmap = plt.get_cmap("turbo")
    fig, axes = plt.subplots(2, 1, figsize=(9.0, 6.8), layout="constrained")
    for ax, sign, name in ((axes[0], -1.0, "from below (windward)"),
                           (axes[1], 1.0, "from above (leeward)")):
        facing = sign * mesh.normals[:, 2] > 0
        order = np.argsort(sign * tri[:, :, 2].mean(axis=1))
        order = order[facing[order]]
        colors = cmap(norm(np.where(finite, cp, lo)))[order]
        colors[~finite[order]] = (0.6, 0.6, 0.6, 1.0)
        ax.add_collection(PolyCollection(tri[order][:, :, [0, 1]], facecolors=colors,
                                         edgecolors=colors, linewidths=SEAM), autolim=False)
        ax.set_xlim(tri[..., 0].min() - 0.5, tri[..., 0].max() + 0.5)
        ax.set_ylim(tri[..., 1].min() - 0.5, tri[..., 1].max() + 0.5)
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel("x aft [m]")
        ax.set_ylabel("y starboard (up) [m]")
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes, label="Cp [-]",
                 ticks=nice_ticks(), shrink=0.8)
    if title:
        fig.suptitle(title)
    return png_bytes(fig)
