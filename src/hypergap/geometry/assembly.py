"""Assembly of the vehicle shells: body + engine pod as one closed surface, two closed wings.

Body rings (one per x station) run around the section: across the engine strip of the
underside (the cowl and a side wall along the engine), outboard along the lower surface to the
chine, over the top to the other chine and back.  Ahead of the cowl lip and aft of the nozzle
exit the engine-strip points lie on the underside (the forebody ramps and the aft-body
expansion surface).  The lip and nozzle-exit stations are duplicated: between the two copies the
strip points jump from the underside to the cowl, which makes the inlet capture plane and the
nozzle exit plane mesh faces; all other points of the duplicate rings coincide and are welded.
The engine's internal duct is not meshed: the surface closes over it through those two planes.
The nose ring collapses to a point (welded) and a zipper closes the base.
The shells are joined into one surface by :mod:`hypergap.geometry.join`.
"""

from __future__ import annotations

import numpy as np

from hypergap.geometry.config import MeshConfig
from hypergap.geometry.fuselage import Fuselage
from hypergap.geometry.mesh import orient_like, ring_grid_faces, weld, zipper
from hypergap.geometry.wing import WingGeometry

__all__ = ["TAG_NAMES", "body_surface", "wing_surface"]

#: Face tags of the vehicle mesh, in this order (index = tag id).
TAG_NAMES: tuple[str, ...] = (
    "fuselage",
    "ramp",
    "inlet_capture",
    "cowl",
    "sidewall",
    "nozzle_exit",
    "aftbody",
    "base",
    "wing",
    "elevon",
)
_T = {name: i for i, name in enumerate(TAG_NAMES)}


def _body_stations(fus: Fuselage, n_total: int):
    """x stations with the ramp breaks; lip and nozzle exit duplicated.  Returns (x, pod)."""
    lay = fus.layout
    L = fus.length
    breaks = [*lay.ramp_start_x, lay.lip_x, lay.nozzle_exit_x, L]
    lengths = np.diff(breaks)
    xs = [np.array([0.0])]
    pod = [np.array([False])]
    for k, ln in enumerate(lengths):
        n = max(3, int(round(n_total * ln / L)))
        t = np.linspace(0.0, 1.0, n + 1)[1:]
        if k == 0:
            t = t**1.5  # nose clustering
        seg = breaks[k] + ln * t
        in_pod = breaks[k] >= lay.lip_x and breaks[k + 1] <= lay.nozzle_exit_x
        xs.append(seg)
        pod.append(np.full(seg.size, in_pod))
        if np.isclose(breaks[k + 1], lay.lip_x):  # duplicate: first pod station
            xs.append(np.array([lay.lip_x]))
            pod.append(np.array([True]))
        if np.isclose(breaks[k + 1], lay.nozzle_exit_x):  # duplicate: first aft station
            xs.append(np.array([lay.nozzle_exit_x]))
            pod.append(np.array([False]))
    x = np.concatenate(xs)
    p = np.concatenate(pod)
    # the station at the lip ending the forebody is not a pod station; the last pod station
    # (at the nozzle exit, before its duplicate) is
    return x, p


def body_surface(fus: Fuselage, m: MeshConfig):
    """Vertices, faces and tags of the closed body + engine surface.

    Returns
    -------
    (vertices (n, 3), faces (f, 3), tags (f,))
    """
    lay = fus.layout
    x, pod = _body_stations(fus, m.body_stations)
    nc, nw, no, nu = m.engine_points, m.wall_points, m.lower_points, m.upper_points
    n_p = nc + nw
    ns = x.size
    X = x[:, None]
    w = fus.half_width(x)[:, None]
    ya = fus.engine_edge(x)[:, None]
    # --- engine strip (starboard half, centre line to just below point A)
    k = np.arange(n_p)[None, :]
    y_strip = ya * k / n_p
    z_strip = fus.lower_surface(X, y_strip)
    wpod = 0.5 * lay.width
    xp = np.clip(x, lay.lip_x, lay.nozzle_exit_x)[:, None]
    zc = lay.cowl(xp)
    za = fus.lower_surface(xp, np.full_like(xp, wpod))
    kc = np.minimum(k, nc)
    y_pod = np.where(k <= nc, wpod * kc / nc, wpod) * np.ones_like(X)
    z_pod = np.where(k <= nc, zc, zc + (za - zc) * (k - nc) / nw)
    y_strip = np.where(pod[:, None], y_pod, y_strip)
    z_strip = np.where(pod[:, None], z_pod, z_strip)
    # --- outboard lower surface, A to the chine (chine excluded), clustered at the chine
    s = np.sin(0.5 * np.pi * np.arange(no) / no)[None, :]
    y_out = ya + (w - ya) * s
    z_out = fus.lower_surface(X, y_out)
    # --- upper surface, + chine to - chine
    phi = np.pi * np.arange(nu + 1) / nu
    y_up = w * np.cos(phi)[None, :]
    z_up = fus.upper_surface(X, y_up)
    y_ring = np.concatenate([y_strip, y_out, y_up, -y_out[:, ::-1], -y_strip[:, :0:-1]], axis=1)
    z_ring = np.concatenate([z_strip, z_out, z_up, z_out[:, ::-1], z_strip[:, :0:-1]], axis=1)
    n_loop = y_ring.shape[1]
    verts = np.stack([np.broadcast_to(X, y_ring.shape), y_ring, z_ring], axis=-1)
    verts = verts.reshape(-1, 3)
    verts[np.abs(verts) == 0.0] = 0.0  # no signed zeros (exact welding)
    faces = ring_grid_faces(ns, n_loop)
    # tags per quad (interval i, j) -> two triangles
    j = np.arange(n_loop)
    strip_j = (j < n_p) | (j >= n_loop - n_p)
    cowl_j = (j < nc) | (j >= n_loop - nc)
    iv = np.arange(ns - 1)
    x0, x1 = x[:-1], x[1:]
    capture = (x0 == x1) & pod[1:] & ~pod[:-1]
    exit_ = (x0 == x1) & pod[:-1] & ~pod[1:]
    in_pod = pod[:-1] & pod[1:]
    fore = x1 <= lay.lip_x
    tag = np.full((iv.size, n_loop), _T["fuselage"])
    sj = strip_j[None, :]
    tag = np.where(sj & fore[:, None], _T["ramp"], tag)
    tag = np.where(sj & ~fore[:, None] & ~in_pod[:, None], _T["aftbody"], tag)
    tag = np.where(sj & in_pod[:, None], np.where(cowl_j[None, :], _T["cowl"], _T["sidewall"]),
                   tag)
    tag = np.where(sj & capture[:, None], _T["inlet_capture"], tag)
    tag = np.where(sj & exit_[:, None], _T["nozzle_exit"], tag)
    tags = np.repeat(tag.reshape(-1), 2)
    # outward orientation: the top of the mid-body faces up
    i_mid = ns // 2
    j_top = n_p + no + nu // 2
    q = 2 * (i_mid * n_loop + j_top)
    f = faces[q]
    nrm = np.cross(verts[f[1]] - verts[f[0]], verts[f[2]] - verts[f[0]])
    if nrm[2] < 0.0:
        faces = faces[:, ::-1].copy()
    # base cap: upper chain and lower chain, both from - chine to + chine in y
    base0 = (ns - 1) * n_loop
    up_idx = np.arange(n_p + no, n_p + no + nu + 1)[::-1]  # -chine .. +chine
    lo_idx = np.concatenate([np.arange(n_p + no + nu, n_loop), np.arange(0, n_p + no + 1)])
    yb = y_ring[-1]
    tri = zipper(yb[up_idx], yb[lo_idx])
    cap = np.array([[up_idx[t] if t >= 0 else lo_idx[-t - 1] for t in tr] for tr in tri]) + base0
    cap = orient_like(verts, cap, (1.0, 0.0, 0.0))
    faces = np.concatenate([faces, cap])
    tags = np.concatenate([tags, np.full(cap.shape[0], _T["base"])])
    v, f2, kept, _ = weld(verts, faces)
    return v, f2, tags[kept]


def wing_surface(wing: WingGeometry, mirror: bool, root_fairing: np.ndarray | None = None):
    """Vertices, faces, tags and moving-vertex mask of one closed wing.

    Parameters
    ----------
    wing : WingGeometry
    mirror : bool
        The port wing (mirror image in y).
    root_fairing : numpy.ndarray, shape (n_loop, 3), optional
        Starboard ring prepended inboard of the root ring (the inner end of the root fairing,
        :func:`hypergap.geometry.join.root_fairing_ring`); the cap then closes it.

    Returns
    -------
    (vertices (n, 3), faces (f, 3), tags (f,), moving (n,) bool)
    """
    pts, ring_xi = wing.grid()
    moving = wing.moving_mask(ring_xi)
    if root_fairing is not None:
        pts = np.concatenate([root_fairing[None], pts])
        moving = np.concatenate([np.zeros((1, moving.shape[1]), dtype=bool), moving])
    n_eta, n_loop, _ = pts.shape
    nh = n_loop // 2  # LE index in the ring
    verts = pts.reshape(-1, 3).copy()
    moving = moving.reshape(-1)
    faces = ring_grid_faces(n_eta, n_loop)
    # caps in the (x, z) plane: upper chain LE -> TE, lower chain LE -> TE
    up = np.concatenate([np.arange(nh, 0, -1), [0]])
    lo = np.concatenate([np.arange(nh, n_loop), [0]])
    caps = []
    for ring, outward in ((0, (0.0, -1.0, 0.0)), (n_eta - 1, (0.0, 1.0, 0.0))):
        xr = pts[ring, :, 0]
        tri = zipper(xr[up], xr[lo])
        cap = np.array([[up[t] if t >= 0 else lo[-t - 1] for t in tr] for tr in tri])
        caps.append(orient_like(verts, cap + ring * n_loop, outward))
    # sides: the upper surface at mid-span, mid-chord faces up
    q = 2 * ((n_eta // 2) * n_loop + nh // 2)
    f = faces[q]
    nrm = np.cross(verts[f[1]] - verts[f[0]], verts[f[2]] - verts[f[0]])
    if nrm[2] < 0.0:
        faces = faces[:, ::-1].copy()
    faces = np.concatenate([faces, *caps])
    tags = np.where(moving[faces].any(axis=1), _T["elevon"], _T["wing"])
    if mirror:
        verts[:, 1] *= -1.0
        faces = faces[:, ::-1].copy()
    return verts, faces, tags, moving
