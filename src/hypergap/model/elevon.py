"""Per-condition geometry of the elevon (moving) panels from the deflected vertices."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.mesh import PanelMesh
from hypergap.validation import InputError

__all__ = ["MovingPanels", "split_moving_panels"]


@dataclass(frozen=True)
class MovingPanels:
    """Faces that touch a moving vertex, with what is needed to rebuild them per condition.

    Attributes
    ----------
    faces : numpy.ndarray of int, shape (n_m,)
        Indices of the (integrated) faces touching a moving vertex.
    vertex_slot : numpy.ndarray of int, shape (n_m, 3)
        For each corner of each such face, its index in ``moving_vertices`` (-1: fixed vertex).
    base_corners : numpy.ndarray, shape (n_m, 3, 3)
        Undeflected corner coordinates [m].
    """

    faces: np.ndarray
    vertex_slot: np.ndarray
    base_corners: np.ndarray

    @property
    def count(self) -> int:
        """Number of moving faces."""
        return int(self.faces.size)

    def geometry(self, moved: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Normals, areas and centroids of the moving faces for each condition.

        Parameters
        ----------
        moved : numpy.ndarray, shape (m, n_moving, 3)
            Deflected positions of the moving vertices per condition [m].

        Returns
        -------
        normals : numpy.ndarray, shape (m, n_m, 3)
            Outward unit normals (same winding as the mesh faces).
        areas : numpy.ndarray, shape (m, n_m)
            Face areas [m^2].
        centroids : numpy.ndarray, shape (m, n_m, 3)
            Face centroids [m].
        """
        m = moved.shape[0]
        corners = np.broadcast_to(self.base_corners, (m,) + self.base_corners.shape).copy()
        slot = self.vertex_slot
        for k in range(3):
            sel = slot[:, k] >= 0
            if np.any(sel):
                corners[:, sel, k, :] = moved[:, slot[sel, k], :]
        cross = np.cross(corners[:, :, 1] - corners[:, :, 0], corners[:, :, 2] - corners[:, :, 0])
        twice = np.linalg.norm(cross, axis=-1)
        normals = cross / np.where(twice > 0.0, twice, 1.0)[..., None]
        return normals, 0.5 * twice, corners.mean(axis=2)


def split_moving_panels(mesh: PanelMesh, moving_vertices, integrate: np.ndarray) -> tuple[
    np.ndarray, MovingPanels
]:
    """Split the integrated faces into fixed ones and those touching a moving vertex.

    Parameters
    ----------
    mesh : PanelMesh
        Undeflected mesh.
    moving_vertices : array_like of int
        Mesh vertex indices that move with the elevon.
    integrate : numpy.ndarray of bool, shape (n_faces,)
        Faces the aero load integration includes.

    Returns
    -------
    fixed : numpy.ndarray of bool, shape (n_faces,)
        Integrated faces that do not move.
    moving : MovingPanels
        The integrated faces that move.
    """
    idx = np.asarray(moving_vertices, dtype=np.int64).ravel()
    if idx.size and (idx.min() < 0 or idx.max() >= mesh.n_vertices):
        raise InputError("moving_vertices", "moving_vertices index outside the mesh vertices")
    slot_of = np.full(mesh.n_vertices, -1, dtype=np.int64)
    slot_of[idx] = np.arange(idx.size)
    faces = mesh.faces
    touch = (slot_of[faces] >= 0).any(axis=1)
    fixed = integrate & ~touch
    mov = np.nonzero(integrate & touch)[0]
    corners = mesh.vertices[faces[mov]]
    panels = MovingPanels(mov, slot_of[faces[mov]], corners)
    # the winding must reproduce the mesh's outward normals
    if panels.count:
        n, _, _ = panels.geometry(mesh.vertices[idx][None])
        dots = np.einsum("mk,mk->m", n[0], mesh.normals[mov])
        if np.any(dots < 0.99):
            raise InputError("mesh", "moving faces' winding does not match the mesh normals")
    return fixed, panels
