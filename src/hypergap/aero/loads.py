"""The vectorized :func:`panel_loads` driver: pressure (and friction) loads over conditions.

Frame and signs (docs/architecture.md, Frames and signs): body frame x aft from the nose, y
starboard, z up.  The freestream flows along v = (cos a cos b, -sin b, sin a cos b) (for b = 0: (cos
a, 0, sin a), aft and up into the belly).  The pressure force is F = -q sum Cp_i n_i A_i with
outward normals n_i (integrating p - p_inf, so open or partially excluded surfaces add no spurious
force), and M = sum (r_i - r_ref) x F_i.

Coefficients returned by :func:`panel_loads`:

* ``CX, CY, CZ`` -- force along the body-frame axes x (aft), y (starboard), z (up) / (q S);
* ``CD`` -- along the freestream, ``CL`` -- along (-sin a, 0, cos a) (normal to the freestream
  in the x-z plane, positive up);
* ``Cm`` -- pitching moment M_y / (q S c), positive nose up (+y in this frame is the nose-up
  rotation: a lift aft of the moment point gives Cm < 0);
* ``Cl`` -- rolling moment, positive right wing down, = -M_x / (q S b);
* ``Cn`` -- yawing moment, positive nose right (starboard), = -M_z / (q S b)
  (the conventional body axes x forward, z down are the negatives of this frame's x, z).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.aero.integration import (
    PanelCoefficients,
    coefficients_from_body_vectors,
    freestream_direction,
    load_weights,
    local_inclination,
)
from hypergap.aero.pressure import (
    N_FLAGS,
    PanelFlag,
    PanelMethod,
    _pressure_kernel,
    check_conditions,
)
from hypergap.aero.viscous import (
    Freestream,
    ViscousSettings,
    friction_coefficients,
    friction_stress,
    running_lengths,
)
from hypergap.mesh.panel_mesh import PanelMesh
from hypergap.mesh.reference import Reference
from hypergap.validation import InputError, check_range, readonly

__all__ = [
    "FrictionInputs",
    "PanelLoads",
    "panel_chunk_loads",
    "panel_loads",
]

#: Elements (conditions x panels) evaluated per chunk: bounds temporaries to a few MiB.
CHUNK_ELEMENTS = 1 << 16


@dataclass(frozen=True)
class PanelLoads:
    """Aerodynamic coefficients of a panel mesh over flight conditions.

    All coefficient arrays have the broadcast shape of the conditions (``mach``, ``alpha``,
    ``beta``, ``gamma``).  See the module docstring for axes and signs.

    Attributes
    ----------
    CL, CD, Cm, CX, CY, CZ, Cl, Cn : numpy.ndarray
        Coefficients (reference quantities from :class:`Reference`).
    mach, alpha, beta, gamma : numpy.ndarray
        The conditions, broadcast [-, rad, rad, -].
    method : PanelMethod
        Surface-pressure method used.
    flag_counts : numpy.ndarray of int, shape (..., len(PanelFlag))
        Number of integrated panels per :class:`PanelFlag` in each condition.
    valid : numpy.ndarray of bool
        False where any panel pressure was not finite (its flag is ``FAILED``).
    friction : PanelCoefficients or None
        The skin-friction part of the coefficients above (already included in them); ``None``
        for an inviscid evaluation (no ``freestream``).
    q_hat : numpy.ndarray
        Non-dimensional pitch rate q c / (2 V) of the conditions [-] (0 without rotation).
    cp : numpy.ndarray or None, shape (..., n_faces)
        Pressure coefficient of every face (``return_cp=True``), including faces excluded
        from the integration by ``mask``.
    method_flags : numpy.ndarray of int8 or None, shape (..., n_faces)
        :class:`PanelFlag` of every face (``return_cp=True``).
    """

    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CX: np.ndarray
    CY: np.ndarray
    CZ: np.ndarray
    Cl: np.ndarray
    Cn: np.ndarray
    mach: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    method: PanelMethod
    flag_counts: np.ndarray
    valid: np.ndarray
    friction: PanelCoefficients | None = None
    q_hat: np.ndarray | float = 0.0
    cp: np.ndarray | None = None
    method_flags: np.ndarray | None = None

    @property
    def lift_to_drag(self) -> np.ndarray:
        """CL / CD."""
        return self.CL / self.CD

    @property
    def CD_friction(self) -> np.ndarray:  # noqa: N802 (the coefficient's name)
        """Skin-friction drag coefficient (0 for an inviscid evaluation)."""
        return np.zeros_like(self.CD) if self.friction is None else self.friction.CD


@dataclass(frozen=True)
class FrictionInputs:
    """What the friction kernel needs for one chunk of conditions (see :mod:`.viscous`).

    Attributes
    ----------
    running_length : numpy.ndarray, shape (m, n)
        Running length of each panel [m] (:func:`hypergap.aero.viscous.running_lengths`).
    pressure, temperature : numpy.ndarray, shape (m, 1)
        Freestream static pressure [Pa] and temperature [K].
    gas_constant : float
        [J/(kg K)].
    settings : ViscousSettings
    """

    running_length: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    gas_constant: float
    settings: ViscousSettings


def panel_chunk_loads(normals, areas, centroids, dirs, mach, gamma, method: PanelMethod,
                      reference: Reference, *, weights=None, q_hat=None,
                      friction: FrictionInputs | None = None, include=None):
    """Pressure (and friction) coefficients of one chunk of conditions: the shared kernel of
    :func:`panel_loads` and :class:`hypergap.model.FullModel` (unchecked inputs).

    Parameters
    ----------
    normals, centroids : numpy.ndarray, shape (n, 3) or (m, n, 3)
        Outward unit normals and centroids [m].
    areas : numpy.ndarray, shape (n,) or (m, n)
        Areas [m^2].
    dirs : numpy.ndarray, shape (m, 3)
        Freestream directions.
    mach : numpy.ndarray, shape (m, 1)
        Freestream Mach numbers.
    gamma : float or numpy.ndarray, shape (m, 1)
    method : PanelMethod
    reference : Reference
    weights : numpy.ndarray, shape (n, 6), optional
        Precomputed :func:`load_weights` (fixed panels).
    q_hat : numpy.ndarray, shape (m,), optional
        Pitch rate q c / (2 V) (see :func:`panel_loads`, Notes).
    friction : FrictionInputs, optional
        Given: the friction coefficients are computed too.
    include : numpy.ndarray of bool, shape (n,), optional
        Panels to integrate (others get cp and flags but add nothing).

    Returns
    -------
    pressure : numpy.ndarray, shape (m, 6)
        Pressure force and moment coefficients (FAILED panels left out).
    friction : numpy.ndarray, shape (m, 6) or None
    cp : numpy.ndarray, shape (m, n)
        Pressure coefficients on the freestream dynamic pressure.
    flags : numpy.ndarray of int8, shape (m, n)
    """
    if q_hat is not None:
        r = np.asarray(centroids) - np.asarray(reference.moment_point)
        ycr = np.stack([r[..., 2], np.zeros(r.shape[:-1]), -r[..., 0]], axis=-1)  # y x r
        u = dirs[:, None, :] - (2.0 * q_hat / reference.length)[:, None, None] * ycr
        speed = np.linalg.norm(u, axis=-1)
        flow = u / speed[..., None]
        theta = np.arcsin(np.clip(-np.sum(flow * normals, axis=-1), -1.0, 1.0))
        mloc = mach * speed
        if np.any(mloc <= 1.0):
            raise InputError("q_hat", "q_hat makes the flow some panels see subsonic "
                                      f"(local Mach down to {float(mloc.min()):.4g})")
        cp_loc, flags = _pressure_kernel(mloc, theta, gamma, method)
        cp = cp_loc * speed**2
    else:
        flow = dirs
        theta = local_inclination(normals, dirs)
        mloc = mach
        cp_loc, flags = _pressure_kernel(mloc, theta, gamma, method)
        cp = cp_loc
    w = load_weights(normals, areas, centroids, reference) if weights is None else weights
    if include is not None:
        w = w * include[:, None]
    cpi = np.where(flags == PanelFlag.FAILED, 0.0, cp) if np.any(
        flags == PanelFlag.FAILED) else cp
    pressure = cpi @ w if w.ndim == 2 else np.einsum("mn,mnk->mk", cpi, w)
    fric = None
    if friction is not None:
        tau = friction_stress(mloc, gamma, cp_loc, flags, friction.running_length,
                              friction.pressure, friction.temperature, friction.gas_constant,
                              friction.settings)
        if q_hat is not None:
            tau = tau * speed**2
        if include is not None:
            tau = tau * include
        fric = friction_coefficients(tau, normals, areas, centroids, flow, reference)
    return pressure, fric, cp, flags


def _check_mask(mesh: PanelMesh, mask) -> np.ndarray | None:
    if mask is None:
        return None
    m = np.asarray(mask)
    if m.dtype != bool or m.shape != (mesh.n_faces,):
        raise InputError(
            "mask",
            f"mask must be a bool array of shape ({mesh.n_faces},) (one per face), got "
            f"dtype {m.dtype} shape {m.shape}",
        )
    if not np.any(m):
        raise InputError("mask", "mask excludes every face; nothing to integrate")
    return m


def panel_loads(
    mesh: PanelMesh,
    mach,
    alpha,
    *,
    gamma=1.4,
    reference: Reference,
    beta=0.0,
    method: PanelMethod | str = PanelMethod.TANGENT_WEDGE_PM,
    mask=None,
    return_cp: bool = False,
    chunk_elements: int = CHUNK_ELEMENTS,
    freestream: Freestream | None = None,
    viscous: ViscousSettings | None = None,
    components=None,
    q_hat=None,
) -> PanelLoads:
    """Pressure force and moment coefficients of a panel mesh, vectorized over conditions.

    Parameters
    ----------
    mesh : PanelMesh
        Closed (or open, with ``allow_open``) outward-oriented surface.
    mach : float or array_like
        Freestream Mach number (> 1).
    alpha : float or array_like
        Angle of attack [rad] in (-pi/2, pi/2), positive nose up.
    gamma : float or array_like
        Ratio of specific heats (> 1).
    reference : Reference
        Reference area, lengths and moment point.
    beta : float or array_like
        Sideslip [rad] in (-pi/2, pi/2).
    method : PanelMethod or str
        Surface-pressure method (default tangent wedge + Prandtl-Meyer).
    mask : array_like of bool, shape (n_faces,), optional
        Faces to integrate (False: excluded, e.g. inlet capture and nozzle exit planes).
    return_cp : bool
        Also return ``cp`` and ``method_flags`` of every face, shape (..., n_faces).
    chunk_elements : int
        Conditions are processed in chunks of about this many condition x panel elements, so
        peak memory stays bounded whatever the number of conditions.
    freestream : Freestream, optional
        Static freestream state (pressure, temperature), broadcast against the conditions.
        Given, skin friction is added (:mod:`hypergap.aero.viscous`); ``None``: inviscid.
    viscous : ViscousSettings, optional
        Friction options (default :class:`ViscousSettings`); ``enabled=False`` is inviscid.
    components : array_like of int, shape (n_faces,), optional
        Component label of each face for the friction running length (default: the mesh's
        connected shells, :attr:`PanelMesh.face_component`).
    q_hat : float or array_like, optional
        Non-dimensional pitch rate q c / (2 V) [-], positive nose up, in [-0.05, 0.05]:
        quasi-steady rotation about the moment reference point (see Notes).

    Returns
    -------
    PanelLoads

    Notes
    -----
    Composed of :func:`freestream_direction`, :func:`local_inclination`,
    :func:`hypergap.aero.pressure.panel_pressure_coefficients` and :func:`load_weights`;
    the geometry weights are computed once, then one matrix product per chunk.

    Rotation (docs/architecture.md, Frames and signs): the body turns at omega = (0, q, 0) in this
    frame (+y is nose up: a point ahead of the moment point, r_x < 0, moves up).  A panel at r (from
    the moment point) moves at omega x r, so the air it sees moves at V_inf d - omega x r =
    V_inf (d - (2 q_hat / c) (r_z, 0, -r_x)): panels aft of the moment point see the flow turned
    upward (more windward), the nose sees it turned downward, giving Cm_q < 0.  Each panel's
    inclination, local Mach number M |u| and dynamic pressure (|u|^2 q_inf) follow from its own
    relative velocity u; the friction running length stays the freestream one.
    """
    if not isinstance(mesh, PanelMesh):
        raise InputError("mesh", f"mesh must be a PanelMesh, got {type(mesh).__name__}")
    if not isinstance(reference, Reference):
        raise InputError("reference", "reference must be a Reference")
    method = PanelMethod.coerce(method)
    mach, gamma = check_conditions(mach, gamma)
    alpha = check_range(
        "alpha", alpha, -np.pi / 2, np.pi / 2, lo_open=True, hi_open=True, unit="rad"
    )
    beta = check_range("beta", beta, -np.pi / 2, np.pi / 2, lo_open=True, hi_open=True, unit="rad")
    chunk_elements = int(check_range("chunk_elements", chunk_elements, 1, None))
    sel = _check_mask(mesh, mask)
    rotating = q_hat is not None
    qh = 0.0 if q_hat is None else check_range("q_hat", q_hat, -0.05, 0.05)
    if freestream is not None and not isinstance(freestream, Freestream):
        raise InputError("freestream", f"freestream must be a Freestream, got "
                                       f"{type(freestream).__name__}")
    viscous = ViscousSettings() if viscous is None else viscous
    if not isinstance(viscous, ViscousSettings):
        raise InputError("viscous", "viscous must be a ViscousSettings")
    viscid = freestream is not None and viscous.enabled
    comp = mesh.face_component if components is None else np.asarray(components)
    if comp.shape != (mesh.n_faces,) or not np.issubdtype(comp.dtype, np.integer) or (
            comp.size and comp.min() < 0):
        raise InputError("components", f"components must be {mesh.n_faces} non-negative "
                                       f"integer labels (one per face), got {comp.dtype} "
                                       f"shape {comp.shape}")
    fs_p = freestream.pressure if viscid else 1.0
    fs_t = freestream.temperature if viscid else 1.0
    try:
        bcast = np.broadcast_arrays(
            *(np.asarray(x, float) for x in (mach, alpha, beta, gamma, qh, fs_p, fs_t))
        )
    except ValueError as exc:
        raise InputError("mach", f"conditions do not broadcast: {exc}") from exc
    shape = bcast[0].shape
    mf, af, bf, gf, qf, pf, tf = (np.ascontiguousarray(x).reshape(-1) for x in bcast)
    ncond = mf.size
    scalar_gamma = bool(np.all(gf == gf[0]))

    if return_cp or sel is None:
        normals, areas, centroids = mesh.normals, mesh.areas, mesh.centroids
        weights = load_weights(normals, areas, centroids, reference)
    else:
        normals, areas, centroids = mesh.normals[sel], mesh.areas[sel], mesh.centroids[sel]
        weights = load_weights(normals, areas, centroids, reference)
    npan = normals.shape[0]
    sub = None if (return_cp or sel is None) else np.flatnonzero(sel)
    keep = None if (sel is None or not return_cp) else sel
    coeffs_f = np.zeros((ncond, 6)) if viscid else None
    counted = np.ones(npan, dtype=bool) if (sel is None or not return_cp) else sel

    coeffs = np.empty((ncond, 6))
    counts = np.zeros((ncond, N_FLAGS), dtype=np.int64)
    valid = np.ones(ncond, dtype=bool)
    cp_all = np.empty((ncond, npan)) if return_cp else None
    flags_all = np.empty((ncond, npan), dtype=np.int8) if return_cp else None

    step = max(1, chunk_elements // max(npan, 1))
    dirs = freestream_direction(af, bf)
    for i0 in range(0, ncond, step):
        i1 = min(ncond, i0 + step)
        g = float(gf[0]) if scalar_gamma else gf[i0:i1, None]
        fr = None
        if viscid:
            x = running_lengths(mesh.vertices, mesh.faces, comp, centroids, dirs[i0:i1], sub)
            fr = FrictionInputs(x, pf[i0:i1, None], tf[i0:i1, None], freestream.gas_constant,
                                viscous)
        pres, fric, cp, flags = panel_chunk_loads(
            normals, areas, centroids, dirs[i0:i1], mf[i0:i1, None], g, method, reference,
            weights=weights, q_hat=qf[i0:i1] if rotating else None, friction=fr,
            include=keep)
        coeffs[i0:i1] = pres
        if viscid:
            coeffs_f[i0:i1] = fric
        fl = flags if counted.all() else flags[:, counted]
        rows = np.arange(i1 - i0, dtype=np.int64)[:, None] * N_FLAGS
        counts[i0:i1] = np.bincount((fl + rows).ravel(), minlength=(i1 - i0) * N_FLAGS).reshape(
            i1 - i0, N_FLAGS
        )
        if return_cp:
            cp_all[i0:i1] = cp
            flags_all[i0:i1] = flags
    failed = counts[:, PanelFlag.FAILED] > 0
    if viscid:
        coeffs += coeffs_f
    if np.any(failed):
        valid &= ~failed
        coeffs[failed] = np.nan
        if viscid:
            coeffs_f[failed] = np.nan

    c = coefficients_from_body_vectors(coeffs[:, :3], coeffs[:, 3:], af, bf)

    def out(x):
        y = np.array(x).reshape(shape)
        y.flags.writeable = False
        return y

    return PanelLoads(
        CL=out(c.CL),
        CD=out(c.CD),
        Cm=out(c.Cm),
        CX=out(c.CX),
        CY=out(c.CY),
        CZ=out(c.CZ),
        Cl=out(c.Cl),
        Cn=out(c.Cn),
        mach=out(mf),
        alpha=out(af),
        beta=out(bf),
        gamma=out(gf),
        method=method,
        friction=None if not viscid else PanelCoefficients(**{
            k: out(v) for k, v in vars(coefficients_from_body_vectors(
                coeffs_f[:, :3], coeffs_f[:, 3:], af, bf)).items()}),
        q_hat=out(qf),
        flag_counts=readonly(counts.reshape(*shape, N_FLAGS), copy=False),
        valid=out(valid),
        cp=None if cp_all is None else readonly(cp_all.reshape(*shape, npan), copy=False),
        method_flags=None if flags_all is None else readonly(flags_all.reshape(*shape, npan),
                                                                  copy=False),
    )


