"""Shared helpers of the geometry tests: the separate shells as one mesh, a winding number."""

from __future__ import annotations

import numpy as np
import pytest

from hypergap.geometry.assembly import TAG_NAMES
from hypergap.geometry.vehicle import vehicle_shells
from hypergap.mesh import PanelMesh


def shells_mesh(vehicle, *, fairings: bool = False) -> PanelMesh:
    """The vehicle's closed shells (body, two wings) side by side in one (3-component) mesh;
    ``fairings=False``: the bare wings of the three-shell surface the quadrature describes."""
    shells = vehicle_shells(vehicle.fuselage, vehicle.wing, vehicle.config.mesh,
                            fairings=fairings)
    offs = np.cumsum([0] + [s[0].shape[0] for s in shells])
    v = np.concatenate([s[0] for s in shells])
    f = np.concatenate([s[1] + o for s, o in zip(shells, offs)])
    t = np.concatenate([s[2] for s in shells])
    return PanelMesh(v, f, t, TAG_NAMES)


def solid_angle_winding(points: np.ndarray, tri: np.ndarray, chunk: int = 64) -> np.ndarray:
    """Generalized winding number of points w.r.t. a closed triangle surface: the sum of the
    signed solid angles of its triangles / 4 pi (Van Oosterom & Strackee, IEEE Trans. Biomed.
    Eng. 30(2), 1983).  ``tri``: (f, 3, 3) corner coordinates; points in chunks (memory)."""
    out = []
    for i in range(0, points.shape[0], chunk):
        p = points[i:i + chunk]
        a = tri[None, :, 0] - p[:, None]
        b = tri[None, :, 1] - p[:, None]
        c = tri[None, :, 2] - p[:, None]
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        num = np.einsum("pfi,pfi->pf", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("pfi,pfi->pf", a, b) * lc
               + np.einsum("pfi,pfi->pf", b, c) * la + np.einsum("pfi,pfi->pf", c, a) * lb)
        out.append((2.0 * np.arctan2(num, den)).sum(axis=1) / (4.0 * np.pi))
    return np.concatenate(out) if out else np.zeros(0)


@pytest.fixture(scope="session")
def winding():
    return solid_angle_winding


@pytest.fixture(scope="session")
def shells():
    return shells_mesh


def cut_face_mask(vehicle) -> np.ndarray:
    """Faces of ``vehicle.base_mesh`` re-triangulated by the join (JoinedSurface.cut)."""
    from hypergap.geometry.join import join_shells

    sh = vehicle_shells(vehicle.fuselage, vehicle.wing, vehicle.config.mesh)
    j = join_shells([(v, f) for v, f, _, _ in sh])
    assert np.array_equal(j.faces, vehicle.base_mesh.faces)  # same (deterministic) build
    return j.cut


@pytest.fixture(scope="session")
def cut_faces():
    return cut_face_mask
