"""Triangulated panel surfaces: :class:`PanelMesh`, topology checks and file I/O.

A :class:`PanelMesh` is a validated, read-only triangle surface.  On construction it checks,
and reports with the first offending face or edge and how many there are:

* degenerate (zero-area) faces,
* non-manifold edges (shared by more than two faces),
* open edges (boundary edges; allowed only with ``allow_open=True``),
* inconsistent winding (two faces traversing their shared edge in the same direction),
* inward orientation (a closed component with negative enclosed volume).

``orient="outward"`` repairs the last two explicitly (faces are re-wound, never dropped).
Signed volume by the divergence theorem, V = (1/6) sum v0 . (v1 x v2) (e.g. Zhang & Chen,
"Efficient feature extraction for 2D/3D objects in mesh representation", ICIP 2001).

Frame: the body frame of docs/architecture.md, Frames and signs (x aft from the nose,
y starboard, z up) [m].
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from hypergap.mesh.files import MESHIO_FORMATS as _MESHIO_FORMATS
from hypergap.mesh.files import read_mesh_cells
from hypergap.mesh.topology import (
    check_degenerate,
    check_topology,
    face_geometry,
    first_text,
    merge_vertices,
    readonly,
)
from hypergap.validation import InputError, check_choice

__all__ = ["PanelMesh"]

#: Default vertex-merge tolerance on STL load, relative to the bounding-box diagonal.
STL_MERGE_RTOL = 1e-9

_ORIENT_CHOICES = (None, "outward")
_TAG_FIELD_PREFIX = "tag_name:"  # + "<index>:<name>"


class PanelMesh:
    """A validated, read-only triangulated surface for panel aerodynamics.

    Parameters
    ----------
    vertices : array_like, shape (n_vertices, 3)
        Vertex coordinates in the body frame (x aft, y starboard, z up) [m].
    faces : array_like of int, shape (n_faces, 3)
        Vertex indices of each triangle, counter-clockwise seen from outside (right-hand rule
        gives the outward normal).
    tags : array_like of int, shape (n_faces,), optional
        Per-face index into ``tag_names`` (default: all 0).
    tag_names : sequence of str, optional
        Names of the tags (default ``("surface",)``, or ``("tag0", "tag1", ...)`` when only
        ``tags`` are given).
    allow_open : bool
        Accept boundary (open) edges; the orientation check then cannot run and normals are
        taken as wound.
    merge_tol : float or None
        If given, merge vertices closer than this distance [m] before the checks
        (``0.0`` merges exact duplicates only).  ``None`` keeps the vertices as given.
    orient : {None, "outward"}
        ``None``: inconsistent winding or inward orientation is an error.  ``"outward"``:
        re-wind faces so each component is consistently oriented with positive volume.

    Raises
    ------
    InputError
        For malformed arrays, out-of-range indices, degenerate faces, non-manifold or open
        edges, inconsistent winding, non-orientable or inward-oriented components.

    Notes
    -----
    Derived arrays (``centroids``, ``normals``, ``areas``) are computed once and are read-only.
    """

    __slots__ = (
        "_vertices",
        "_faces",
        "_faces_t",
        "_tags",
        "_tag_names",
        "_centroids",
        "_normals",
        "_areas",
        "_is_closed",
        "_n_edges",
        "_face_component",
        "_n_components",
    )

    def __init__(
        self,
        vertices,
        faces,
        tags=None,
        tag_names: Sequence[str] | None = None,
        *,
        allow_open: bool = False,
        merge_tol: float | None = None,
        orient: str | None = None,
    ) -> None:
        check_choice("orient", orient, _ORIENT_CHOICES)
        verts = np.asarray(vertices, dtype=float)
        if verts.ndim != 2 or verts.shape[1] != 3:
            raise InputError("vertices", f"vertices must have shape (n, 3), got {verts.shape}")
        if not np.all(np.isfinite(verts)):
            bad = np.flatnonzero(~np.all(np.isfinite(verts), axis=1))
            raise InputError("vertices", first_text("vertices", bad, "non-finite rows", "vertex"))
        f_raw = np.asarray(faces)
        if f_raw.ndim != 2 or f_raw.shape[1] != 3:
            raise InputError(
                "faces", f"faces must have shape (n, 3) (triangles), got {f_raw.shape}"
            )
        if f_raw.shape[0] == 0:
            raise InputError("faces", "faces: the mesh has no faces")
        if not np.issubdtype(f_raw.dtype, np.integer):
            if not np.all(np.isfinite(f_raw)) or np.any(f_raw != np.round(f_raw)):
                raise InputError("faces", "faces must hold integer vertex indices")
        tri = f_raw.astype(np.int64)
        out = (tri < 0) | (tri >= verts.shape[0])
        if np.any(out):
            rows = np.flatnonzero(out.any(axis=1))
            raise InputError(
                "faces",
                first_text(
                    "faces",
                    rows,
                    f"faces with vertex indices outside [0, {verts.shape[0] - 1}]",
                    "face",
                )
                + f" ({tri[rows[0]].tolist()})",
            )
        if merge_tol is not None:
            tol = float(merge_tol)
            if not (np.isfinite(tol) and tol >= 0.0):
                raise InputError("merge_tol", f"merge_tol = {merge_tol} must be finite and >= 0")
            verts, tri = merge_vertices(verts, tri, tol)

        self._tags, self._tag_names = self._check_tags(tags, tag_names, tri.shape[0])

        cross, twice_area, centroids, edges = face_geometry(verts, np.ascontiguousarray(tri.T))
        check_degenerate(tri, twice_area, edges)

        wound, self._is_closed, self._n_edges, comp, ncomp = check_topology(
            verts, tri, allow_open, orient
        )
        if wound is not tri:  # faces were re-wound by orient="outward"
            tri = wound
            cross, twice_area, centroids, _ = face_geometry(verts, np.ascontiguousarray(tri.T))
        self._vertices = readonly(verts)
        self._faces = readonly(tri)
        self._faces_t = readonly(tri.T)
        self._face_component = readonly(comp)
        self._n_components = int(ncomp)
        self._set_geometry(cross, twice_area, centroids)

    # ------------------------------------------------------------------ construction helpers
    @staticmethod
    def _check_tags(tags, tag_names, n_faces):
        if tags is None:
            t = np.zeros(n_faces, dtype=np.int32)
        else:
            t_raw = np.asarray(tags)
            if t_raw.shape != (n_faces,):
                raise InputError(
                    "tags", f"tags must have shape ({n_faces},) (one per face), got {t_raw.shape}"
                )
            if t_raw.size and not np.issubdtype(t_raw.dtype, np.integer):
                if not np.all(np.isfinite(t_raw)) or np.any(t_raw != np.round(t_raw)):
                    raise InputError("tags", "tags must be integer indices into tag_names")
            t = t_raw.astype(np.int32)
        if tag_names is None:
            top = int(t.max()) if t.size else 0
            names = ("surface",) if top == 0 else tuple(f"tag{i}" for i in range(top + 1))
        else:
            if isinstance(tag_names, str):
                raise InputError("tag_names", "tag_names must be a sequence of str, not a str")
            names = tuple(tag_names)
            if not names or not all(isinstance(n, str) and n for n in names):
                raise InputError("tag_names", f"tag_names must be non-empty strings, got {names}")
            if len(set(names)) != len(names):
                raise InputError("tag_names", f"tag_names must be unique, got {names}")
        bad = (t < 0) | (t >= len(names))
        if np.any(bad):
            idx = np.flatnonzero(bad)
            raise InputError(
                "tags",
                first_text("tags", idx, f"faces with a tag outside [0, {len(names) - 1}]", "face")
                + f" (tag {int(t[idx[0]])})",
            )
        return readonly(t), names

    def _set_geometry(self, cross, twice_area, centroids) -> None:
        self._areas = readonly(0.5 * twice_area)
        self._normals = readonly(cross / twice_area[:, None])
        self._centroids = readonly(centroids)

    # ------------------------------------------------------------------ derived quantities
    @property
    def vertices(self) -> np.ndarray:
        """Vertex coordinates, shape (n_vertices, 3) [m] (read-only)."""
        return self._vertices

    @property
    def faces(self) -> np.ndarray:
        """Triangle vertex indices, shape (n_faces, 3) (read-only)."""
        return self._faces

    @property
    def tags(self) -> np.ndarray:
        """Per-face tag index into :attr:`tag_names`, shape (n_faces,) (read-only)."""
        return self._tags

    @property
    def tag_names(self) -> tuple[str, ...]:
        """Names of the tags."""
        return self._tag_names

    @property
    def centroids(self) -> np.ndarray:
        """Face centroids, shape (n_faces, 3) [m]."""
        return self._centroids

    @property
    def normals(self) -> np.ndarray:
        """Unit outward face normals, shape (n_faces, 3)."""
        return self._normals

    @property
    def areas(self) -> np.ndarray:
        """Face areas, shape (n_faces,) [m^2]."""
        return self._areas

    @property
    def n_faces(self) -> int:
        """Number of triangles."""
        return int(self._faces.shape[0])

    @property
    def n_vertices(self) -> int:
        """Number of vertices stored (including any not referenced by a face)."""
        return int(self._vertices.shape[0])

    @property
    def n_edges(self) -> int:
        """Number of distinct edges."""
        return int(self._n_edges)

    @property
    def is_closed(self) -> bool:
        """True when the surface has no boundary edges."""
        return bool(self._is_closed)

    @property
    def surface_area(self) -> float:
        """Total wetted area [m^2]."""
        return float(self._areas.sum())

    @property
    def volume(self) -> float:
        """Enclosed volume by the divergence theorem [m^3] (meaningful for closed meshes)."""
        return float(
            np.einsum("ij,ij->", self._centroids, self._normals * self._areas[:, None]) / 3.0
        )

    @property
    def euler_characteristic(self) -> int:
        """V - E + F over referenced vertices (2 per sphere-like closed component)."""
        n_used = int(np.unique(self._faces).size)
        return n_used - self.n_edges + self.n_faces

    @property
    def component_count(self) -> int:
        """Number of edge-connected components."""
        return self._n_components

    @property
    def face_component(self) -> np.ndarray:
        """Component index of each face, shape (n_faces,)."""
        return self._face_component

    def tag_mask(self, *names: str) -> np.ndarray:
        """Boolean mask of the faces carrying any of the given tag names.

        Raises
        ------
        InputError
            If a name is not one of :attr:`tag_names`.
        """
        ids = []
        for name in names:
            if name not in self._tag_names:
                raise InputError(
                    "tag", f"tag {name!r} is not one of the mesh tags {list(self._tag_names)}"
                )
            ids.append(self._tag_names.index(name))
        return np.isin(self._tags, ids)

    def with_vertices(self, new_vertices) -> PanelMesh:
        """A mesh with the same connectivity and tags but moved vertices.

        Topology checks are skipped (connectivity is unchanged); degenerate faces are
        re-checked.  Intended for deflected control surfaces and shape perturbations.

        Parameters
        ----------
        new_vertices : array_like, shape (n_vertices, 3)
            New coordinates [m].
        """
        verts = np.asarray(new_vertices, dtype=float)
        if verts.shape != self._vertices.shape:
            raise InputError(
                "new_vertices",
                f"new_vertices must have shape {self._vertices.shape}, got {verts.shape}",
            )
        if not np.all(np.isfinite(verts)):
            bad = np.flatnonzero(~np.all(np.isfinite(verts), axis=1))
            raise InputError(
                "new_vertices", first_text("new_vertices", bad, "non-finite rows", "vertex")
            )
        cross, twice_area, centroids, edges = face_geometry(verts, self._faces_t)
        check_degenerate(self._faces, twice_area, edges)
        new = object.__new__(PanelMesh)
        new._vertices = readonly(verts.copy())
        new._faces = self._faces
        new._faces_t = self._faces_t
        new._tags = self._tags
        new._tag_names = self._tag_names
        new._is_closed = self._is_closed
        new._n_edges = self._n_edges
        new._face_component = self._face_component
        new._n_components = self._n_components
        new._set_geometry(cross, twice_area, centroids)
        return new

    def __repr__(self) -> str:
        return (
            f"PanelMesh(n_faces={self.n_faces}, n_vertices={self.n_vertices}, "
            f"closed={self.is_closed}, tags={list(self._tag_names)})"
        )

    # ------------------------------------------------------------------ file I/O
    @classmethod
    def from_file(
        cls,
        path: str | Path,
        *,
        merge_tol: float | None = None,
        allow_open: bool = False,
        orient: str | None = None,
    ) -> PanelMesh:
        """Read a surface mesh (STL, OBJ, VTK, VTU) with meshio.

        Triangles are kept; quadrilaterals are split into two triangles; any other cell type
        is an error.  Per-face tags come from cell data ``"tag"`` when present, and tag names
        from field data written by :meth:`to_file`.

        Parameters
        ----------
        path : str or Path
            File name; the format follows the suffix.
        merge_tol : float or None
            Vertex-merge distance [m].  ``None``: STL files (triangle soups) merge vertices
            within 1e-9 of the bounding-box diagonal; other formats keep vertices as stored.
        allow_open, orient
            As for :class:`PanelMesh`.
        """
        points, faces, tags, m, fmt = read_mesh_cells(path)
        names = cls._names_from_cell_data(m.cell_data)
        if merge_tol is None and fmt == "stl":
            diag = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
            merge_tol = STL_MERGE_RTOL * diag
        return cls(
            points, faces, tags, names, allow_open=allow_open, merge_tol=merge_tol, orient=orient
        )

    @staticmethod
    def _names_from_cell_data(cell_data: Mapping) -> tuple[str, ...] | None:
        pairs = []
        for key in cell_data:
            k = str(key)
            if k.startswith(_TAG_FIELD_PREFIX):
                idx, _, name = k[len(_TAG_FIELD_PREFIX) :].partition(":")
                if idx.isdigit() and name:
                    pairs.append((int(idx), name))
        pairs.sort()
        if not pairs or [i for i, _ in pairs] != list(range(len(pairs))):
            return None
        return tuple(n for _, n in pairs)

    def to_file(self, path: str | Path, cell_data: Mapping[str, np.ndarray] | None = None) -> None:
        """Write the mesh (STL, OBJ, VTK, VTU) with meshio.

        Tags are written as cell data ``"tag"`` and the tag names as field data (VTK, VTU);
        STL and OBJ store geometry only.

        Parameters
        ----------
        path : str or Path
            Output file; the format follows the suffix.
        cell_data : mapping of str to array_like, optional
            Extra per-face arrays (first dimension n_faces), e.g. ``{"cp": cp}``.
        """
        import meshio

        p = Path(path)
        fmt = _MESHIO_FORMATS.get(p.suffix.lower())
        if fmt is None:
            raise InputError(
                "path", f"path {str(p)!r}: suffix not one of {sorted(_MESHIO_FORMATS)}"
            )
        data: dict[str, list[np.ndarray]] = {}
        if fmt in ("vtk", "vtu"):
            data["tag"] = [np.asarray(self._tags, dtype=np.int32)]
            # meshio writes no field data for VTK/VTU: the names travel as indicator arrays
            for i, name in enumerate(self._tag_names):
                if fmt == "vtk" and any(ch.isspace() for ch in name):
                    raise InputError(
                        "tag_names", f"tag name {name!r} has whitespace; legacy VTK cannot store it"
                    )
                data[f"{_TAG_FIELD_PREFIX}{i}:{name}"] = [(self._tags == i).astype(np.uint8)]
        for name, values in (cell_data or {}).items():
            arr = np.asarray(values)
            if arr.shape[:1] != (self.n_faces,):
                raise InputError(
                    f"cell_data[{name!r}]",
                    f"cell_data[{name!r}] must have first dimension {self.n_faces}, got "
                    f"shape {arr.shape}",
                )
            if fmt not in ("vtk", "vtu"):
                raise InputError(
                    "cell_data", f"{fmt.upper()} files cannot store cell data; write VTK or VTU"
                )
            data[str(name)] = [arr]
        mesh = meshio.Mesh(
            np.asarray(self._vertices),
            [("triangle", np.asarray(self._faces))],
            cell_data=data or None,
        )
        if fmt == "stl":
            mesh.write(p, file_format=fmt, binary=True)
        else:
            mesh.write(p, file_format=fmt)
