"""Reading surfaces made by other tools (OpenVSP, CAD, Cart3D) into a :class:`PanelMesh`.

Formats: STL, OBJ, VTK, VTU through meshio (:meth:`PanelMesh.from_file`), and Cart3D ``.tri``
by :func:`read_cart3d_tri` (the ASCII format of Aftosmis, "Cart3D v1.3 surface triangulation"
documentation: a line ``nVerts nTris``, then nVerts lines of x y z, nTris lines of three
1-based vertex indices, and optionally nTris component ids).

Every file is brought into the body frame of docs/architecture.md, Frames and signs (x aft from the
nose, y starboard, z up) [m] by a stated :class:`Frame` and :class:`LengthUnit`.  Both frame changes
are proper rotations (determinant +1), so the winding and the outward normals are kept.

Bad meshes are refused by :class:`PanelMesh` (open, non-manifold, degenerate, inconsistently
wound or inward), with the count and the first offending face or edge.  ``repair=True``
explicitly merges duplicate vertices, drops degenerate faces (their number is reported) and
re-winds the faces consistently outward; the report lists what was done.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap.mesh.files import read_mesh_cells
from hypergap.mesh.panel_mesh import STL_MERGE_RTOL, PanelMesh
from hypergap.mesh.reference import Reference
from hypergap.mesh.topology import DEGENERATE_RTOL, face_geometry
from hypergap.units import FT
from hypergap.validation import InputError, as_enum

__all__ = [
    "Frame",
    "ImportedMesh",
    "LengthUnit",
    "body_frame_factors",
    "default_reference",
    "planform_area",
    "read_cart3d_tri",
    "read_surface",
    "volume_centroid",
]


class Frame(enum.Enum):
    """Axes of the file's coordinates (all right-handed)."""

    #: x aft from the nose, y starboard, z up (hypergap; OpenVSP uses the same axes).
    HYPERGAP = "hypergap"
    #: x forward, y port, z up (a z-up CAD frame with the nose towards +x).
    X_FORWARD_Z_UP = "x-forward-z-up"
    #: x forward, y starboard, z down (conventional aircraft body axes; JSBSim).
    X_FORWARD_Z_DOWN = "x-forward-z-down"


#: Diagonal of the proper rotation from each frame to hypergap's.
_FRAME_SIGNS = {
    Frame.HYPERGAP: np.array([1.0, 1.0, 1.0]),
    Frame.X_FORWARD_Z_UP: np.array([-1.0, -1.0, 1.0]),
    Frame.X_FORWARD_Z_DOWN: np.array([-1.0, 1.0, -1.0]),
}


class LengthUnit(enum.Enum):
    """Length unit of the file's coordinates."""

    M = "m"
    FT = "ft"
    IN = "in"
    MM = "mm"


_UNIT_SCALE = {LengthUnit.M: 1.0, LengthUnit.FT: FT, LengthUnit.IN: FT / 12.0, LengthUnit.MM: 1e-3}


def body_frame_factors(frame: Frame | str, units: LengthUnit | str) -> np.ndarray:
    """Per-axis factors taking file coordinates to the body frame [m], shape (3,).

    Both frame changes are rotations by pi about one axis (x, z -> -x, -z or x, y -> -x, -y),
    so multiplying each coordinate by its factor is the whole transformation.
    """
    frame = as_enum("--frame", frame, Frame)
    units = as_enum("--units", units, LengthUnit)
    return _FRAME_SIGNS[frame] * _UNIT_SCALE[units]


@dataclass(frozen=True)
class ImportedMesh:
    """A surface read from a file, in the body frame [m], and what was repaired.

    Attributes
    ----------
    mesh : PanelMesh
        The validated surface.
    merged_vertices : int
        Vertices removed by merging duplicates (STL soups always merge; see ``repairs``).
    dropped_faces : int
        Degenerate faces dropped (only with ``repair=True``).
    rewound_faces : int
        Faces whose winding was reversed (only with ``repair=True``).
    repairs : tuple of str
        Human-readable list of the repairs made (empty when none).
    """

    mesh: PanelMesh
    merged_vertices: int
    dropped_faces: int
    rewound_faces: int
    repairs: tuple[str, ...]


def read_cart3d_tri(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Parse an ASCII Cart3D ``.tri`` file.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    vertices : numpy.ndarray, shape (n_vertices, 3)
        Coordinates as stored (file units and frame).
    faces : numpy.ndarray of int64, shape (n_faces, 3)
        0-based vertex indices.
    components : numpy.ndarray of int64 or None, shape (n_faces,)
        Component ids when present.

    Raises
    ------
    InputError
        Missing or malformed header, wrong number of values, non-numeric or non-finite
        coordinates, indices outside [1, nVerts].
    """
    p = Path(path)
    if not p.is_file():
        raise InputError("path", f"path {str(p)!r} does not exist")
    tokens = p.read_text(encoding="ascii", errors="replace").split()
    name = f"{p.name}"
    if len(tokens) < 2:
        raise InputError("path", f"{name}: no 'nVerts nTris' header")
    try:
        nv, nt = int(tokens[0]), int(tokens[1])
    except ValueError:
        raise InputError(
            "path", f"{name}: header {tokens[0]!r} {tokens[1]!r} is not two integers nVerts nTris"
        ) from None
    if nv < 3 or nt < 1:
        raise InputError("path", f"{name}: header nVerts = {nv}, nTris = {nt} (need >= 3 and >= 1)")
    body = tokens[2:]
    need = 3 * nv + 3 * nt
    if len(body) not in (need, need + nt):
        raise InputError(
            "path",
            f"{name}: {len(body)} values after the header; nVerts = {nv} and nTris = {nt} need "
            f"{need} (or {need + nt} with component ids)",
        )
    try:
        verts = np.array(body[: 3 * nv], dtype=float).reshape(nv, 3)
    except ValueError:
        raise InputError("path", f"{name}: a vertex coordinate is not a number") from None
    if not np.all(np.isfinite(verts)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(verts), axis=1))[0])
        raise InputError("path", f"{name}: vertex {bad + 1} has a non-finite coordinate")
    try:
        ints = np.array(body[3 * nv :], dtype=np.int64)
    except ValueError:
        raise InputError("path", f"{name}: a triangle index or component id is not an integer") \
            from None
    faces = ints[: 3 * nt].reshape(nt, 3)
    bad = np.flatnonzero(((faces < 1) | (faces > nv)).any(axis=1))
    if bad.size:
        raise InputError(
            "path",
            f"{name}: {bad.size} triangles with vertex indices outside [1, {nv}]; first is "
            f"triangle {int(bad[0]) + 1} ({faces[bad[0]].tolist()})",
        )
    comps = ints[3 * nt :] if ints.size > 3 * nt else None
    return verts, faces - 1, comps


def _raw(path: Path):
    """Vertices, faces, tags and tag names of a file, before any check."""
    if path.suffix.lower() == ".tri":
        verts, faces, comps = read_cart3d_tri(path)
        if comps is None:
            return verts, faces, None, None
        ids, tags = np.unique(comps, return_inverse=True)
        return verts, faces, tags.reshape(-1), tuple(f"component{int(i)}" for i in ids)
    if path.suffix.lower() not in (".stl", ".obj", ".vtk", ".vtu"):
        raise InputError(
            "path", f"path {str(path)!r}: suffix not one of .obj, .stl, .tri, .vtk, .vtu"
        )
    # the reading of PanelMesh.from_file, without its checks (they come after the frame change
    # and the repairs here); points and lines that CAD exports carry are dropped
    points, faces, _, _, _ = read_mesh_cells(path, skip=("vertex", "line"))
    return points, faces, None, None


def read_surface(
    path: str | Path,
    *,
    frame: Frame | str = Frame.HYPERGAP,
    units: LengthUnit | str = LengthUnit.M,
    repair: bool = False,
) -> ImportedMesh:
    """Read a closed triangulated surface into the body frame.

    Parameters
    ----------
    path : str or Path
        ``.stl``, ``.obj``, ``.vtk``, ``.vtu`` (meshio) or ``.tri`` (Cart3D, ASCII).
    frame : Frame or str
        Axes of the file (see :class:`Frame`).
    units : LengthUnit or str
        Length unit of the file.
    repair : bool
        Merge duplicate vertices (within 1e-9 of the bounding-box diagonal), drop degenerate
        faces and re-wind faces consistently outward.  Without it, any defect is an error.

    Returns
    -------
    ImportedMesh

    Raises
    ------
    InputError
        Unreadable file, bad frame or unit, or a defect of the surface (with its location).
    """
    frame = as_enum("--frame", frame, Frame)
    units = as_enum("--units", units, LengthUnit)
    p = Path(path)
    verts, faces, tags, names = _raw(p)
    verts = verts * body_frame_factors(frame, units)
    n_v0 = verts.shape[0]
    repairs: list[str] = []
    dropped = 0
    diag = float(np.linalg.norm(verts.max(axis=0) - verts.min(axis=0))) if n_v0 else 0.0
    soup = p.suffix.lower() == ".stl"  # STL stores each triangle's corners separately
    merge_tol = STL_MERGE_RTOL * diag if (soup or repair) else None
    if repair:
        fa = np.asarray(faces, dtype=np.int64)
        if fa.size and fa.min() >= 0 and fa.max() < n_v0:
            from hypergap.mesh.topology import merge_vertices

            verts_m, fa_m = merge_vertices(verts, fa, merge_tol)
            cross, twice, _, (e1, e2) = face_geometry(verts_m, np.ascontiguousarray(fa_m.T))
            e3 = e2 - e1
            lmax2 = np.maximum.reduce([np.einsum("ij,ij->i", e, e) for e in (e1, e2, e3)])
            keep = twice > DEGENERATE_RTOL * lmax2
            dropped = int(np.count_nonzero(~keep))
            if dropped:
                first = int(np.flatnonzero(~keep)[0])
                repairs.append(f"dropped {dropped} degenerate faces (first: face {first})")
                faces = fa[keep]
                tags = None if tags is None else tags[keep]
    try:
        mesh = PanelMesh(
            verts, faces, tags, names, merge_tol=merge_tol,
            orient="outward" if repair else None,
        )
    except InputError as exc:
        hint = "" if repair else "; --repair merges duplicate vertices, drops degenerate faces " \
            "and re-winds faces outward (holes and non-manifold edges are not repaired)"
        raise InputError("mesh", f"{p.name}: {exc}{hint}") from None
    merged = n_v0 - mesh.n_vertices
    if repair and merged:
        repairs.insert(0, f"merged {merged} duplicate vertices")
    rewound = 0
    if repair:
        kept = np.asarray(faces, dtype=np.int64)
        # the face order is kept by PanelMesh; compare each face's cyclic orientation
        v = mesh.vertices
        cross_in = np.cross(verts[kept[:, 1]] - verts[kept[:, 0]],
                            verts[kept[:, 2]] - verts[kept[:, 0]])
        cross_out = np.cross(v[mesh.faces[:, 1]] - v[mesh.faces[:, 0]],
                             v[mesh.faces[:, 2]] - v[mesh.faces[:, 0]])
        rewound = int(np.count_nonzero(np.einsum("ij,ij->i", cross_in, cross_out) < 0.0))
        if rewound:
            repairs.append(f"re-wound {rewound} faces consistently outward")
    return ImportedMesh(mesh, merged, dropped, rewound, tuple(repairs))


def planform_area(mesh: PanelMesh) -> float:
    """Planform (projected on the x-y plane) area of a closed surface [m^2].

    For a closed surface the upward- and downward-facing projections are equal, so the
    planform area is (1/2) sum A_i |n_z,i| (exact for a surface whose every vertical line
    crosses it twice).
    """
    return float(0.5 * np.sum(mesh.areas * np.abs(mesh.normals[:, 2])))


def volume_centroid(mesh: PanelMesh) -> np.ndarray:
    """Centroid of the enclosed volume [m] (divergence theorem over tetrahedra to the origin).

    Each face and the origin form a tetrahedron of signed volume v0 . (v1 x v2) / 6 and
    centroid (v0 + v1 + v2) / 4; the volume centroid is their volume-weighted mean.
    """
    v = mesh.vertices
    f = mesh.faces
    v0, v1, v2 = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    vol = np.einsum("ij,ij->i", v0, np.cross(v1, v2)) / 6.0
    total = vol.sum()
    if not total > 0.0:
        raise InputError("mesh", f"mesh: enclosed volume {total:.6g} m^3 is not positive")
    return (vol[:, None] * (v0 + v1 + v2)).sum(axis=0) / (4.0 * total)


def default_reference(mesh: PanelMesh, *, area: float | None = None, length: float | None = None,
                      moment_point=None) -> Reference:
    """Reference quantities with documented defaults.

    Defaults: ``area`` the planform area (:func:`planform_area`), ``length`` the x extent of
    the mesh (nose to tail), ``moment_point`` the centroid of the enclosed volume.
    """
    s = planform_area(mesh) if area is None else area
    c = float(np.ptp(mesh.vertices[:, 0])) if length is None else length
    mp = volume_centroid(mesh) if moment_point is None else moment_point
    return Reference(area=s, length=c, moment_point=tuple(np.asarray(mp, dtype=float)))
