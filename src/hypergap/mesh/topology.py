"""Topology and geometry checks of triangle surfaces (used by :class:`~hypergap.mesh.PanelMesh`).

Edges are keyed by their sorted vertex pair and counted after one sort: count > 2 is a
non-manifold edge, 1 an open edge, and a manifold edge traversed the same way by both faces is
inconsistent winding.  Components are the connected components of the face-adjacency graph;
signed volume per component by the divergence theorem, V = (1/6) sum v0 . (v1 x v2).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from hypergap.validation import InputError

__all__ = [
    "DEGENERATE_RTOL",
    "check_degenerate",
    "check_topology",
    "face_geometry",
    "first_text",
    "merge_vertices",
    "readonly",
]

#: A face is degenerate when twice its area is below this fraction of its longest edge squared
#: (i.e. its height is below 1e-12 of its longest edge).
DEGENERATE_RTOL = 1e-12


def readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


def first_text(name: str, idx: np.ndarray, what: str, noun: str) -> str:
    return f"{name}: {idx.size} {what}; first is {noun} {int(idx[0])}"


def merge_vertices(vertices: np.ndarray, faces: np.ndarray, tol: float):
    """Merge vertices closer than ``tol`` [m]; return (vertices, faces)."""
    if vertices.shape[0] == 0:
        return vertices, faces
    if tol == 0.0:
        uniq, first, inverse = np.unique(vertices, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.reshape(-1)
    else:
        from scipy.spatial import cKDTree

        pairs = cKDTree(vertices).query_pairs(tol, output_type="ndarray")
        nv = vertices.shape[0]
        graph = coo_matrix(
            (np.ones(pairs.shape[0], dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(nv, nv)
        )
        _, labels = connected_components(graph, directed=False)
        _, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
    # keep the order of first occurrence
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    new_vertices = vertices[first[order]]
    return new_vertices, rank[inverse][faces]


def face_geometry(vertices: np.ndarray, faces_t: np.ndarray):
    """Return (cross, 2 * areas, centroids, edges) of triangles; cross = (v1 - v0) x (v2 - v0).

    ``faces_t`` is the contiguous transpose (3, n_faces) of the face array (fast gathers).
    """
    v0 = np.take(vertices, faces_t[0], axis=0)
    v1 = np.take(vertices, faces_t[1], axis=0)
    v2 = np.take(vertices, faces_t[2], axis=0)
    e1 = v1 - v0
    e2 = v2 - v0
    cross = np.cross(e1, e2)
    twice_area = np.sqrt(np.einsum("ij,ij->i", cross, cross))
    centroids = v0 + v1
    centroids += v2
    centroids /= 3.0
    return cross, twice_area, centroids, (e1, e2)


def check_degenerate(faces: np.ndarray, twice_area: np.ndarray, edges) -> None:
    e1, e2 = edges
    e3 = e2 - e1
    lmax2 = np.maximum(np.einsum("ij,ij->i", e1, e1), np.einsum("ij,ij->i", e2, e2))
    np.maximum(lmax2, np.einsum("ij,ij->i", e3, e3), out=lmax2)
    bad = ~(twice_area > DEGENERATE_RTOL * lmax2)  # also catches repeated indices (area 0)
    if np.any(bad):
        idx = np.flatnonzero(bad)
        raise InputError(
            "faces",
            first_text("faces", idx, "degenerate (zero-area) faces", "face")
            + f" with vertices {faces[idx[0]].tolist()}; fix or remove them in the source "
            "geometry (panels are never dropped silently)",
        )


def check_topology(verts, tri, allow_open, orient):
    """Edge checks, components and orientation; return (faces, closed, n_edges, comp, ncomp).

    Raises :class:`InputError` for non-manifold, open (unless ``allow_open``), inconsistently
    wound or inward faces; ``orient="outward"`` re-winds instead (faces are never dropped).
    """
    n = tri.shape[0]
    directed = tri[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    lo = directed.min(axis=1)
    hi = directed.max(axis=1)
    key = lo * np.int64(verts.shape[0]) + hi
    order = np.argsort(key, kind="stable")
    skey = key[order]
    start = np.flatnonzero(np.r_[True, skey[1:] != skey[:-1]])
    counts = np.diff(np.r_[start, skey.size])
    n_edges = start.size
    edge_face = order // 3

    nonman = counts > 2
    if np.any(nonman):
        idx = np.flatnonzero(nonman)
        e = directed[order[start[idx[0]]]]
        faces_at = edge_face[start[idx[0]] : start[idx[0]] + counts[idx[0]]]
        raise InputError(
            "faces",
            f"faces: {idx.size} non-manifold edges (shared by more than two faces); first "
            f"is edge {sorted(e.tolist())} shared by faces {faces_at.tolist()}",
        )
    open_edges = counts == 1
    is_closed = not np.any(open_edges)
    if not is_closed and not allow_open:
        idx = np.flatnonzero(open_edges)
        e = directed[order[start[idx[0]]]]
        raise InputError(
            "faces",
            f"faces: {idx.size} open (boundary) edges; first is edge {sorted(e.tolist())} "
            f"of face {int(edge_face[start[idx[0]]])}; close the surface or pass "
            "allow_open=True",
        )
    pair = start[counts == 2]
    fa = edge_face[pair]
    fb = edge_face[pair + 1]
    forward = directed[:, 0] < directed[:, 1]
    same = forward[order[pair]] == forward[order[pair + 1]]

    # connected components over shared edges
    graph = coo_matrix((np.ones(fa.size, dtype=np.int8), (fa, fb)), shape=(n, n))
    ncomp, comp = connected_components(graph, directed=False)

    if np.any(same):
        if orient != "outward":
            idx = np.flatnonzero(same)
            e = directed[order[pair[idx[0]]]]
            raise InputError(
                "faces",
                f"faces: {idx.size} edges with inconsistent winding (both faces run the edge "
                f"the same way); first is edge {sorted(e.tolist())} between faces "
                f"{int(fa[idx[0]])} and {int(fb[idx[0]])} (a flipped face); fix the winding "
                'or pass orient="outward"',
            )
        tri = _rewind(tri, fa, fb, same, comp, ncomp)

    if is_closed:
        v0 = verts[tri[:, 0]]
        vol6 = np.einsum("ij,ij->i", v0, np.cross(verts[tri[:, 1]], verts[tri[:, 2]]))
        comp_vol = np.bincount(comp, weights=vol6, minlength=ncomp)
        inward = comp_vol < 0.0
        if np.any(inward):
            if orient != "outward":
                ci = np.flatnonzero(inward)
                f0 = int(np.flatnonzero(comp == ci[0])[0])
                raise InputError(
                    "faces",
                    f"faces: {ci.size} of {ncomp} closed components are wound inward "
                    f"(negative volume {comp_vol[ci[0]] / 6.0:.6g} m^3); first contains "
                    f'face {f0}; reverse the winding or pass orient="outward"',
                )
            flip = inward[comp]
            tri = tri.copy()
            tri[flip] = tri[flip][:, ::-1]
    return tri, is_closed, n_edges, comp.astype(np.int32), ncomp


def _rewind(tri, fa, fb, same, comp, ncomp):
    """Make winding consistent per component (a doubled orientation graph, vectorized)."""
    n = tri.shape[0]
    # node f = face f as wound, node f + n = face f flipped
    a_keep = np.where(same, fb + n, fb)
    b_keep = np.where(same, fb, fb + n)
    rows = np.r_[fa, fa + n]
    cols = np.r_[a_keep, b_keep]
    graph = coo_matrix((np.ones(rows.size, dtype=np.int8), (rows, cols)), shape=(2 * n, 2 * n))
    _, lab = connected_components(graph, directed=False)
    if np.any(lab[:n] == lab[n:]):
        f0 = int(np.flatnonzero(lab[:n] == lab[n:])[0])
        raise InputError(
            "faces",
            f"faces: the surface is not orientable (Moebius-like); face {f0} cannot be "
            "wound consistently with its neighbours",
        )
    root = np.zeros(ncomp, dtype=np.int64)
    root[comp[::-1]] = np.arange(n)[::-1]  # first face of each component
    flip = lab[:n] != lab[root[comp]]
    out = tri.copy()
    out[flip] = out[flip][:, ::-1]
    return out
