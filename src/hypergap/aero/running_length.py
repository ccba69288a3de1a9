"""Friction running lengths: distance along the flow from a component's leading point.

The leading point of a component (a connected shell, or a caller-given grouping of faces) for
flow direction d is the vertex of its faces minimizing d . r; a face's running length is
x = d . c - min_v d . r_v (the "local flat plate" of HABP-type codes: Gentry, Smyth & Oliver,
AFFDL-TR-73-159, 1973; Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed.,
2006, ch. 6).  :class:`RunningLengths` sets the (component, vertex) pairs of a mesh once; each
call then costs one small matrix product and a segmented minimum per condition.
"""

from __future__ import annotations

import numpy as np

__all__ = ["RunningLengths", "running_lengths"]


class RunningLengths:
    """The component leading-point structure of a mesh, evaluated per flow direction.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n_v, 3)
        Mesh vertices [m].
    faces : numpy.ndarray of int, shape (n_f, 3)
        Vertex indices of all faces (every face of a component sets its leading point).
    components : numpy.ndarray of int, shape (n_f,)
        Component label of each face (non-negative integers).

    Notes
    -----
    A vertex on the seam of a joined surface belongs to the faces of both parts, and each
    part's leading point must see it, so the vertex sets are (component, vertex) pairs (a
    vertex -> label map would give it to one part only, and the other part's faces at the
    seam could then lie upstream of their own "leading point", with x < 0).
    """

    __slots__ = ("_comp", "_points_t", "_starts")

    def __init__(self, vertices, faces, components) -> None:
        vertices = np.asarray(vertices, dtype=float)
        labels, comp = np.unique(np.asarray(components, dtype=np.int64), return_inverse=True)
        n_v = vertices.shape[0]
        pairs = np.unique(np.repeat(comp, 3) * n_v + np.asarray(faces).ravel())
        pcomp, pvert = np.divmod(pairs, n_v)
        self._comp = comp
        # vertex coordinates of the pairs, grouped by component, as (3, n_pairs)
        self._points_t = np.ascontiguousarray(vertices[pvert].T)
        self._starts = np.searchsorted(pcomp, np.arange(labels.size))

    def __call__(self, centroids, directions, subset=None) -> np.ndarray:
        """Running lengths [m] of the faces ``subset`` for each flow direction.

        Parameters
        ----------
        centroids : numpy.ndarray, shape (n, 3) or (m, n, 3)
            Centroids of the faces wanted [m] (per condition for moving faces).
        directions : numpy.ndarray, shape (m, 3)
            Unit flow direction of each condition.
        subset : numpy.ndarray of int, shape (n,), optional
            Indices (into ``faces``) of the faces of ``centroids`` (default: all).

        Returns
        -------
        numpy.ndarray, shape (m, n)
            x = d . c - min over the component's vertices of d . r.
        """
        lead = np.minimum.reduceat(directions @ self._points_t, self._starts, axis=1)  # (m, k)
        c = np.asarray(centroids)
        pc = directions @ c.T if c.ndim == 2 else np.einsum("mnk,mk->mn", c, directions)
        sub = self._comp if subset is None else self._comp[np.asarray(subset)]
        if lead.shape[1] == 1:
            pc -= lead
        else:
            pc -= lead.take(sub, axis=1)
        return pc


def running_lengths(vertices, faces, components, centroids, directions, subset=None
                    ) -> np.ndarray:
    """Distance along the flow from each face's component leading point to its centroid [m].

    One evaluation of :class:`RunningLengths` (build it once to evaluate many chunks of
    conditions); parameters as there.

    Returns
    -------
    numpy.ndarray, shape (m, n)
        x = d . c - min over the component's vertices of d . r.
    """
    return RunningLengths(vertices, faces, components)(centroids, directions, subset)
