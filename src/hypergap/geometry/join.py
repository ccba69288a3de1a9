"""One wetted surface: the wing-root fairings and the boolean union of body and wings.

The body (+ engine pod) and the two wings are built as separate closed shells
(:mod:`hypergap.geometry.assembly`).  The wing root section lies in the plane y = y_root (the
largest body half-width along the root chord), so it touches the body at most along the chine
and, where the chine line climbs above or below the root chord plane, hangs beside or under the
body.  Each wing is therefore extended inboard by a **root fairing**: a ruled surface from every
root-section point P = (x, y_root, z) along the straight line towards the interior point
C(x) = (x, w(x)/2, z_c(x)) of the body section at the same x (w half-width, z_c chine line),
past the analytic body surface (found by bisection on the segment) by 30 % of the rest of the
way to C, so that the fairing ends inside the body.  The rays stay in the plane x = const, so
the fairing keeps the root's chordwise stations and the root leading edge stays the wing's
leading point.

The shells are then joined by a robust mesh boolean (union; Manifold, manifold3d: exact
symbolic perturbation, Lévy 2022 / the library's docs), which removes the parts of each shell
inside another -- the wing-root caps, the buried part of the fairings and the body surface under
them -- and leaves one closed, consistently oriented 2-manifold (Euler characteristic 2).
Every output triangle carries the index of the input triangle it lies in (Manifold's face ids),
so tags and the shell of origin (body, starboard wing, port wing) carry over; untouched
vertices keep their exact coordinates, so the elevon vertices are found again by value.  The
output is put in a canonical order (vertices lexicographic, faces by origin) so the build is
deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.geometry.fuselage import Fuselage

__all__ = ["FAIRING_OVERSHOOT", "JoinedSurface", "join_shells", "root_fairing_ring"]

#: Fraction of the remaining distance to the section's interior point by which the fairing is
#: carried past the analytic body surface (so it ends inside the faceted body too).
FAIRING_OVERSHOOT = 0.3
_BISECTIONS = 40  # t to 1e-12


def root_fairing_ring(root: np.ndarray, fus: Fuselage) -> np.ndarray:
    """Inner end ring of the root fairing for the starboard wing-root ring ``root``.

    Parameters
    ----------
    root : numpy.ndarray, shape (n, 3)
        Root-section points (x, y_root, z) [m].
    fus : Fuselage

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Points on the segments P -> C(x), inside the body [m] (see the module docstring).
    """
    x, y, z = root[:, 0], root[:, 1], root[:, 2]
    w = fus.half_width(x)
    yc, zc = 0.5 * w, fus.chine(x)
    hu, hl = fus.upper_height(x), fus.lower_height(x)
    sec = fus.config

    def point(t):
        return y + t * (yc - y), z + t * (zc - z)

    def inside(t):  # the section of Fuselage.upper_surface / lower_surface at these x
        yy, zz = point(t)
        psi = np.clip(0.5 * (1.0 + yy / w), 0.0, 1.0)
        return (np.abs(yy) < w) & (zz > zc - hl * sec.lower_section(psi)) & (
            zz < zc + hu * sec.upper_section(psi))

    lo, hi = np.zeros_like(x), np.ones_like(x)  # C is inside, P on or outside the body
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        ins = inside(mid)
        hi = np.where(ins, mid, hi)
        lo = np.where(ins, lo, mid)
    t_end = hi + FAIRING_OVERSHOOT * (1.0 - hi)
    ye, ze = point(t_end)
    return np.stack([x, ye, ze], axis=-1)


@dataclass(frozen=True)
class JoinedSurface:
    """The union of closed shells (see :func:`join_shells`).

    Attributes
    ----------
    vertices : numpy.ndarray, shape (n_v, 3)
        Vertices [m], lexicographic order.
    faces : numpy.ndarray of int, shape (n_f, 3)
        Outward-wound triangles.
    origin : numpy.ndarray of int, shape (n_f,)
        Index of the input triangle (over the concatenated shells) each face lies in.
    shell : numpy.ndarray of int, shape (n_f,)
        Index of the input shell each face comes from.
    cut : numpy.ndarray of bool, shape (n_f,)
        Faces that are not an input triangle kept unchanged (re-triangulated along the
        intersection curves; they may be slivers).
    """

    vertices: np.ndarray
    faces: np.ndarray
    origin: np.ndarray
    shell: np.ndarray
    cut: np.ndarray

    def find_vertices(self, points: np.ndarray) -> np.ndarray:
        """Indices of the (untouched) input ``points`` (n, 3) among :attr:`vertices`.

        Raises
        ------
        RuntimeError
            If a point is not an exact vertex of the union (the boolean moved it: a bug).
        """
        where = {tuple(p): i for i, p in enumerate(self.vertices.tolist())}
        idx = np.array([where.get(tuple(p), -1) for p in np.asarray(points).tolist()],
                       dtype=np.int64)
        if np.any(idx < 0):
            raise RuntimeError(f"join_shells: {int((idx < 0).sum())} vertices meant to be "
                               "untouched were moved by the union")
        return idx


def join_shells(shells: list[tuple[np.ndarray, np.ndarray]]) -> JoinedSurface:
    """Boolean union of closed, outward-wound triangle shells.

    Parameters
    ----------
    shells : list of (vertices (n, 3), faces (f, 3))
        Each a closed oriented 2-manifold [m].

    Returns
    -------
    JoinedSurface

    Raises
    ------
    RuntimeError
        If the union fails (an input is not an oriented 2-manifold: a bug of the assembly).
    """
    import manifold3d

    offsets = np.cumsum([0] + [f.shape[0] for _, f in shells])
    solids = []
    for k, (v, f) in enumerate(shells):
        mesh = manifold3d.Mesh64(
            vert_properties=np.ascontiguousarray(v, dtype=np.float64),
            tri_verts=np.ascontiguousarray(f, dtype=np.uint64),
            face_id=np.arange(offsets[k], offsets[k + 1], dtype=np.uint64))
        solid = manifold3d.Manifold(mesh)
        if solid.status() != manifold3d.Error.NoError:
            raise RuntimeError(f"join_shells: shell {k} is not a closed oriented manifold "
                               f"({solid.status()})")
        solids.append(solid)
    union = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add)
    out = union.to_mesh64()
    verts = np.asarray(out.vert_properties)[:, :3]
    faces = np.asarray(out.tri_verts, dtype=np.int64)
    origin = np.asarray(out.face_id, dtype=np.int64)
    # canonical order: vertices lexicographic; faces rotated to start at their lowest vertex
    # (orientation kept), then sorted by (origin, vertices)
    order = np.lexsort(verts.T[::-1])
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    verts = verts[order]
    faces = rank[faces]
    r = np.argmin(faces, axis=1)
    rows = np.arange(faces.shape[0])[:, None]
    faces = faces[rows, (r[:, None] + np.arange(3)[None, :]) % 3]
    fo = np.lexsort((faces[:, 2], faces[:, 1], faces[:, 0], origin))
    faces, origin = faces[fo], origin[fo]
    shell = np.searchsorted(offsets, origin, side="right") - 1
    tri_in = np.concatenate([v[f] for v, f in shells])[origin]  # (n_f, 3, 3)
    tri_out = verts[faces]
    same = np.zeros(faces.shape[0], dtype=bool)
    for r in range(3):
        same |= np.all(np.roll(tri_in, r, axis=1) == tri_out, axis=(1, 2))
    return JoinedSurface(verts, faces, origin, shell, ~same)
