"""Reading surface files with meshio: the one reader of :meth:`hypergap.mesh.PanelMesh.from_file`
and :func:`hypergap.aero.importers.read_surface`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from hypergap.validation import InputError

__all__ = ["MESHIO_FORMATS", "read_mesh_cells"]

#: File suffix -> meshio format name.
MESHIO_FORMATS = {
    ".stl": "stl",
    ".obj": "obj",
    ".vtk": "vtk",
    ".vtu": "vtu",
}


def read_mesh_cells(path: str | Path, *, skip: Sequence[str] = ()):
    """Read a surface file (STL, OBJ, VTK, VTU) with meshio, before any check of the surface.

    Triangles are kept; quadrilaterals are split into two triangles; cell types in ``skip``
    (e.g. ``("vertex", "line")``) are dropped; any other cell type is an error.

    Returns
    -------
    points : numpy.ndarray
        (n, 3) vertices (2-D points get z = 0).
    faces : numpy.ndarray
        (m, 3) vertex indices.
    tags : numpy.ndarray or None
        Per-face cell data ``"tag"`` when present.
    mesh : meshio.Mesh
        The file as read (for its cell and field data).
    fmt : str
        The meshio format name.
    """
    import meshio

    p = Path(path)
    fmt = MESHIO_FORMATS.get(p.suffix.lower())
    if fmt is None:
        raise InputError("path", f"path {str(p)!r}: suffix not one of {sorted(MESHIO_FORMATS)}")
    if not p.is_file():
        raise InputError("path", f"path {str(p)!r} does not exist")
    with np.errstate(over="ignore"):  # meshio's binary-STL size probe on ASCII files
        m = meshio.read(p, file_format=fmt)
    points = np.asarray(m.points, dtype=float)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise InputError("path", f"path {str(p)!r}: points of shape {points.shape}")
    if points.shape[1] == 2:
        points = np.c_[points, np.zeros(points.shape[0])]
    tri_blocks, tag_blocks = [], []
    tag_data = m.cell_data.get("tag")
    for i, block in enumerate(m.cells):
        data = np.asarray(block.data, dtype=np.int64)
        tags = None if tag_data is None else np.asarray(tag_data[i]).reshape(-1)
        if block.type == "triangle":
            tri_blocks.append(data)
            if tags is not None:
                tag_blocks.append(tags)
        elif block.type == "quad":
            tri_blocks.append(np.r_[data[:, [0, 1, 2]], data[:, [0, 2, 3]]])
            if tags is not None:
                tag_blocks.append(np.r_[tags, tags])
        elif block.type not in skip:
            raise InputError(
                "path",
                f"path {str(p)!r}: {data.shape[0]} cells of type {block.type!r}; only "
                "triangle and quad surface cells are supported",
            )
    if not tri_blocks:
        raise InputError("path", f"path {str(p)!r} holds no triangle or quad cells")
    faces = np.concatenate(tri_blocks)
    tags = np.concatenate(tag_blocks).astype(np.int64) if tag_data is not None else None
    return points, faces, tags, m, fmt
