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
)
from hypergap.aero.kernel import ChunkSums, FrictionState, PanelGroup, chunked_loads
from hypergap.aero.pressure import N_FLAGS, PanelMethod, check_conditions
from hypergap.aero.running_length import RunningLengths
from hypergap.aero.viscous import Freestream, ViscousSettings
from hypergap.mesh.panel_mesh import PanelMesh
from hypergap.mesh.reference import Reference
from hypergap.validation import InputError, check_range, readonly

__all__ = ["PanelLoads", "panel_loads"]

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


@dataclass(frozen=True)
class _Conditions:
    """The flight conditions of :func:`panel_loads`, broadcast and flattened to shape (m,)."""

    shape: tuple[int, ...]
    mach: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    q_hat: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray


def _check_viscous(freestream, viscous) -> tuple[ViscousSettings, bool]:
    """The friction settings (default :class:`ViscousSettings`) and whether friction is on."""
    if freestream is not None and not isinstance(freestream, Freestream):
        raise InputError("freestream", f"freestream must be a Freestream, got "
                                       f"{type(freestream).__name__}")
    viscous = ViscousSettings() if viscous is None else viscous
    if not isinstance(viscous, ViscousSettings):
        raise InputError("viscous", "viscous must be a ViscousSettings")
    return viscous, freestream is not None and viscous.enabled


def _check_components(mesh: PanelMesh, components) -> np.ndarray:
    """Component label per face for the running length (default: the mesh's shells)."""
    comp = mesh.face_component if components is None else np.asarray(components)
    if comp.shape != (mesh.n_faces,) or not np.issubdtype(comp.dtype, np.integer) or (
            comp.size and comp.min() < 0):
        raise InputError("components", f"components must be {mesh.n_faces} non-negative "
                                       f"integer labels (one per face), got {comp.dtype} "
                                       f"shape {comp.shape}")
    return comp


def _flat_conditions(mach, alpha, beta, gamma, q_hat, freestream: Freestream | None
                     ) -> _Conditions:
    """Broadcast the (checked) conditions and the freestream state (1 without friction)."""
    fs_p = 1.0 if freestream is None else freestream.pressure
    fs_t = 1.0 if freestream is None else freestream.temperature
    try:
        bcast = np.broadcast_arrays(
            *(np.asarray(x, float) for x in (mach, alpha, beta, gamma, q_hat, fs_p, fs_t))
        )
    except ValueError as exc:
        raise InputError("mach", f"conditions do not broadcast: {exc}") from exc
    flat = (np.ascontiguousarray(x).reshape(-1) for x in bcast)
    return _Conditions(bcast[0].shape, *flat)


def _integrated_panels(mesh: PanelMesh, sel: np.ndarray | None, return_cp: bool,
                       reference: Reference) -> PanelGroup:
    """The panels to evaluate: all faces when ``return_cp`` (excluded ones integrate nothing),
    else only the selected ones; with their :func:`load_weights`."""
    if return_cp or sel is None:
        return PanelGroup.fixed(mesh.normals, mesh.areas, mesh.centroids, reference,
                                include=sel)
    return PanelGroup.fixed(mesh.normals[sel], mesh.areas[sel], mesh.centroids[sel],
                            reference, faces=np.flatnonzero(sel))


def _shaped(x, shape: tuple[int, ...]) -> np.ndarray:
    """A read-only copy of ``x`` in the conditions' shape."""
    y = np.array(x).reshape(shape)
    y.flags.writeable = False
    return y


def _loads_result(sums: ChunkSums, cond: _Conditions, method: PanelMethod) -> PanelLoads:
    """Add friction to pressure, blank the conditions with a FAILED panel, rotate to wind
    axes and freeze into a :class:`PanelLoads`."""
    coeffs, coeffs_f = sums.pressure, sums.friction
    failed = sums.failed
    if coeffs_f is not None:
        coeffs += coeffs_f
    if np.any(failed):
        coeffs[failed] = np.nan
        if coeffs_f is not None:
            coeffs_f[failed] = np.nan
    af, bf, shape = cond.alpha, cond.beta, cond.shape
    c = coefficients_from_body_vectors(coeffs[:, :3], coeffs[:, 3:], af, bf)
    friction = None if coeffs_f is None else PanelCoefficients(**{
        k: _shaped(v, shape) for k, v in vars(coefficients_from_body_vectors(
            coeffs_f[:, :3], coeffs_f[:, 3:], af, bf)).items()})
    per_face = (*shape, -1)
    return PanelLoads(
        **{k: _shaped(getattr(c, k), shape) for k in ("CL", "CD", "Cm", "CX", "CY", "CZ",
                                                        "Cl", "Cn")},
        mach=_shaped(cond.mach, shape), alpha=_shaped(af, shape), beta=_shaped(bf, shape),
        gamma=_shaped(cond.gamma, shape), method=method, friction=friction,
        q_hat=_shaped(cond.q_hat, shape),
        flag_counts=readonly(sums.counts.reshape(*shape, N_FLAGS), copy=False),
        valid=_shaped(~failed, shape),
        cp=None if sums.cp is None else readonly(sums.cp.reshape(per_face), copy=False),
        method_flags=None if sums.flags is None else readonly(sums.flags.reshape(per_face),
                                                              copy=False),
    )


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
    qh = 0.0 if q_hat is None else check_range("q_hat", q_hat, -0.05, 0.05)
    viscous, viscid = _check_viscous(freestream, viscous)
    comp = _check_components(mesh, components)
    cond = _flat_conditions(mach, alpha, beta, gamma, qh, freestream if viscid else None)
    friction = None
    if viscid:
        friction = FrictionState(RunningLengths(mesh.vertices, mesh.faces, comp), cond.pressure,
                                 cond.temperature, freestream.gas_constant, viscous)
    sums = chunked_loads(_integrated_panels(mesh, sel, return_cp, reference),
                         freestream_direction(cond.alpha, cond.beta), cond.mach, cond.gamma,
                         method, reference, chunk_elements=chunk_elements, friction=friction,
                         q_hat=cond.q_hat if q_hat is not None else None, count_flags=True,
                         return_cp=return_cp)
    return _loads_result(sums, cond, method)
