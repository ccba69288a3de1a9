"""Closed primitive bodies for validation and benchmarks.

Simple analytic shapes with known exact aerodynamic answers: an ellipsoid (geodesic
icosphere, scaled) and prisms extruded from a convex x-z profile (flat plate, wedge, diamond
airfoil).  All are built in the body frame (x aft, y starboard, z up) [m] and oriented outward.
"""

from __future__ import annotations

import numpy as np

from hypergap.mesh.panel_mesh import PanelMesh
from hypergap.validation import InputError, check_range

__all__ = ["diamond_prism", "ellipsoid", "flat_plate", "prism", "wedge_prism"]

_PHI = (1.0 + np.sqrt(5.0)) / 2.0
_ICO_V = np.array(
    [
        [-1, _PHI, 0], [1, _PHI, 0], [-1, -_PHI, 0], [1, -_PHI, 0],
        [0, -1, _PHI], [0, 1, _PHI], [0, -1, -_PHI], [0, 1, -_PHI],
        [_PHI, 0, -1], [_PHI, 0, 1], [-_PHI, 0, -1], [-_PHI, 0, 1],
    ],
    dtype=float,
)  # fmt: skip
_ICO_F = np.array(
    [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ],
    dtype=np.int64,
)  # fmt: skip


def _subdivide(vertices: np.ndarray, faces: np.ndarray):
    """Split every triangle into four through its edge midpoints (projected to the sphere)."""
    nv = vertices.shape[0]
    e = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    key = np.minimum(e[:, 0], e[:, 1]) * nv + np.maximum(e[:, 0], e[:, 1])
    uniq, inv = np.unique(key, return_inverse=True)
    mid = 0.5 * (vertices[uniq // nv] + vertices[uniq % nv])
    mid /= np.linalg.norm(mid, axis=1, keepdims=True)
    m = (inv.reshape(-1, 3) + nv).astype(np.int64)  # midpoints of edges 01, 12, 20
    a, b, c = faces[:, 0], faces[:, 1], faces[:, 2]
    m01, m12, m20 = m[:, 0], m[:, 1], m[:, 2]
    new = np.concatenate(
        [
            np.stack([a, m01, m20], axis=1),
            np.stack([b, m12, m01], axis=1),
            np.stack([c, m20, m12], axis=1),
            np.stack([m01, m12, m20], axis=1),
        ]
    )
    return np.vstack([vertices, mid]), new


def ellipsoid(
    semi_axes=(1.0, 1.0, 1.0), subdivisions: int = 3, center=(0.0, 0.0, 0.0)
) -> PanelMesh:
    """A geodesic ellipsoid: an icosphere with 20 * 4**subdivisions faces, scaled.

    Parameters
    ----------
    semi_axes : (a, b, c)
        Semi-axes along x, y, z [m].
    subdivisions : int
        Number of 4-way subdivisions of the icosahedron (0 to 7).
    center : (x, y, z)
        Centre [m].
    """
    axes = check_range("semi_axes", np.asarray(semi_axes, dtype=float), 0.0, None, lo_open=True)
    if axes.shape != (3,):
        raise InputError("semi_axes", f"semi_axes must have 3 entries, got {axes.shape}")
    k = int(check_range("subdivisions", subdivisions, 0, 7))
    v = _ICO_V / np.linalg.norm(_ICO_V, axis=1, keepdims=True)
    f = _ICO_F
    for _ in range(k):
        v, f = _subdivide(v, f)
    return PanelMesh(v * axes + np.asarray(center, dtype=float), f, orient="outward")


def prism(profile_xz, span: float, n_span: int = 1) -> PanelMesh:
    """Extrude a convex closed x-z profile along y from -span/2 to +span/2.

    Parameters
    ----------
    profile_xz : array_like, shape (k, 2)
        Vertices of a convex polygon in the x-z plane [m], in order (either sense).
    span : float
        Extent along y [m].
    n_span : int
        Number of panels across the span.

    Notes
    -----
    The two end caps are triangle fans from the profile centroid; the faces are oriented
    outward (``orient="outward"``).
    """
    prof = np.asarray(profile_xz, dtype=float)
    if prof.ndim != 2 or prof.shape[1] != 2 or prof.shape[0] < 3:
        raise InputError("profile_xz", f"profile_xz must have shape (k>=3, 2), got {prof.shape}")
    b = check_range("span", span, 0.0, None, lo_open=True, unit="m")
    ns = int(check_range("n_span", n_span, 1, None))
    k = prof.shape[0]
    ys = np.linspace(-b / 2, b / 2, ns + 1)
    # rings of profile vertices at each span station
    ring = np.stack([np.c_[prof[:, 0], np.full(k, y), prof[:, 1]] for y in ys])  # (ns+1, k, 3)
    verts = ring.reshape(-1, 3)
    centre = prof.mean(axis=0)
    c0 = verts.shape[0]
    verts = np.vstack([verts, [centre[0], ys[0], centre[1]], [centre[0], ys[-1], centre[1]]])
    j = np.arange(k)
    jn = (j + 1) % k
    faces = []
    for s in range(ns):
        a0, a1 = s * k + j, s * k + jn
        b0, b1 = (s + 1) * k + j, (s + 1) * k + jn
        faces.append(np.stack([a0, a1, b1], axis=1))
        faces.append(np.stack([a0, b1, b0], axis=1))
    faces.append(np.stack([np.full(k, c0), jn, j], axis=1))
    faces.append(np.stack([np.full(k, c0 + 1), ns * k + j, ns * k + jn], axis=1))
    return PanelMesh(verts, np.concatenate(faces), orient="outward")


def flat_plate(chord: float, thickness: float, span: float, n_chord: int = 1) -> PanelMesh:
    """A thin rectangular plate (closed box) with its leading edge at x = 0, mid-plane z = 0.

    ``n_chord`` panels along the chord on each face (collinear profile points), so that
    chordwise-varying loads (e.g. under pitch rate) are resolved.
    """
    c = check_range("chord", chord, 0.0, None, lo_open=True, unit="m")
    t = check_range("thickness", thickness, 0.0, None, lo_open=True, unit="m")
    nc = int(check_range("n_chord", n_chord, 1, None))
    xs = np.linspace(0.0, c, nc + 1)
    prof = [(x, -t / 2) for x in xs] + [(x, t / 2) for x in xs[::-1]]
    return prism(prof, span)


def wedge_prism(chord: float, half_angle: float, span: float) -> PanelMesh:
    """A symmetric wedge, apex at x = 0 on z = 0, base at x = chord [m]; half angle [rad]."""
    c = check_range("chord", chord, 0.0, None, lo_open=True, unit="m")
    d = check_range(
        "half_angle", half_angle, 0.0, np.pi / 2, lo_open=True, hi_open=True, unit="rad"
    )
    h = c * np.tan(d)
    return prism([(0.0, 0.0), (c, -h), (c, h)], span)


def diamond_prism(chord: float, half_angle: float, span: float) -> PanelMesh:
    """A symmetric diamond (double-wedge) airfoil of chord [m] and half angle [rad], extruded.

    The leading edge is at x = 0, the trailing edge at x = chord, maximum thickness at
    mid-chord: t = chord * tan(half_angle).
    """
    c = check_range("chord", chord, 0.0, None, lo_open=True, unit="m")
    d = check_range(
        "half_angle", half_angle, 0.0, np.pi / 2, lo_open=True, hi_open=True, unit="rad"
    )
    h = 0.5 * c * np.tan(d)
    return prism([(0.0, 0.0), (c / 2, -h), (c, 0.0), (c / 2, h)], span)
