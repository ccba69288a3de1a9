"""Local-inclination surface pressure methods (tangent wedge, Newtonian, Prandtl-Meyer).

Each panel's pressure depends only on its inclination theta to the freestream
(sin theta = -n . v_inf for the outward normal n, positive on windward panels) and on the
freestream Mach number.  Methods (Anderson, *Hypersonic and High-Temperature Gas Dynamics*,
2nd ed., AIAA 2006, sections 3.2, 3.5 and 14.x; Moore & Williams / "Hypersonic Arbitrary-Body
Aerodynamic Computer Program" (Gentry, Smyth & Oliver, 1973), Mark III HABP):

* ``TANGENT_WEDGE_PM`` -- windward: the attached weak oblique shock at deflection theta (tangent
  wedge); past detachment (theta > theta_max(M)): modified Newtonian, Cp = Cp_max sin^2 theta
  with the Rayleigh pitot Cp_max (Lees 1955); leeward: Prandtl-Meyer expansion from the
  freestream by |theta|, vacuum (p = 0, Cp = -2/(gamma M^2)) once nu(M) + |theta| >= nu_max.
* ``MODIFIED_NEWTONIAN_PM`` -- windward modified Newtonian, leeward Prandtl-Meyer as above.
* ``MODIFIED_NEWTONIAN`` -- windward modified Newtonian, leeward shadowed (Cp = 0).

The exact relations come from :mod:`hypergap.gasdynamics`; this module only chooses between
them per panel and reports the choice in :class:`PanelFlag` values.
"""

from __future__ import annotations

import enum

import numpy as np

from hypergap import gasdynamics as gd
from hypergap.gasdynamics import partials as gd_partials
from hypergap.validation import as_enum, check_range

__all__ = [
    "PanelFlag",
    "PanelMethod",
    "panel_pressure_coefficients",
    "panel_pressure_partials",
]


class PanelMethod(enum.Enum):
    """Surface-pressure method (see the module docstring)."""

    TANGENT_WEDGE_PM = "tangent_wedge_pm"
    MODIFIED_NEWTONIAN_PM = "modified_newtonian_pm"
    MODIFIED_NEWTONIAN = "modified_newtonian"

    @classmethod
    def coerce(cls, method: PanelMethod | str) -> PanelMethod:
        """Accept a member or its string value (any case)."""
        return as_enum("method", method if isinstance(method, cls) else str(method).lower(), cls)


class PanelFlag(enum.IntEnum):
    """Which theory set a panel's pressure (values of the ``method_flags`` arrays)."""

    PARALLEL = 0  #: theta == 0: flow tangent to the panel, Cp = 0
    WINDWARD_SHOCK = 1  #: attached oblique shock (tangent wedge)
    DETACHED_NEWTONIAN = 2  #: tangent wedge past detachment: modified Newtonian
    WINDWARD_NEWTONIAN = 3  #: modified Newtonian by choice of method
    LEEWARD_EXPANSION = 4  #: Prandtl-Meyer expansion from the freestream
    VACUUM = 5  #: expansion beyond nu_max: p = 0
    SHADOWED = 6  #: Newtonian shadow (leeward, Cp = 0)
    FAILED = 7  #: the relation returned a non-finite value (reported, never hidden)


N_FLAGS = len(PanelFlag)

#: Panels per block of the partials' kernels: their ~25 temporaries of 64 KiB stay in the L2
#: cache (measured: 1.5 ms against 4.1 ms unblocked for 75,000 shock panels; blocking the
#: gathers too was slower, 9.8 against 8.0 ms for a chunk of the default vehicle).
_PARTIALS_BLOCK = 8192


def _windward_newtonian(mach, theta, gamma):
    return gd.modified_newtonian_cp(theta, mach, gamma)


def _pressure_kernel(mach, theta, gamma, method: PanelMethod):
    """Unchecked kernel: ``mach``/``gamma`` broadcast against ``theta``; returns (cp, flags).

    ``mach`` and ``gamma`` are expected small (per condition, shape (..., 1)); per-condition
    quantities (nu(M), the vacuum threshold) are computed once on them before broadcasting.
    """
    shape = np.broadcast_shapes(np.shape(mach), np.shape(theta), np.shape(gamma))
    theta = np.broadcast_to(theta, shape)
    m_full = np.broadcast_to(mach, shape)
    scalar_gamma = np.ndim(gamma) == 0
    g_full = None if scalar_gamma else np.broadcast_to(gamma, shape)
    cp = np.zeros(shape)
    flags = np.zeros(shape, dtype=np.int8)

    win = theta > 0.0
    if np.any(win):
        mw = m_full[win]
        tw = theta[win]
        gw = gamma if scalar_gamma else g_full[win]
        if method is PanelMethod.TANGENT_WEDGE_PM:
            cpw, attached = gd.oblique_shock_pressure_coefficient(mw, tw, gw)
            cpw = np.array(cpw, dtype=float, copy=True)
            det = ~np.asarray(attached, dtype=bool)
            if np.any(det):
                gd_det = gw if scalar_gamma else gw[det]
                cpw[det] = _windward_newtonian(mw[det], tw[det], gd_det)
            fw = np.where(det, PanelFlag.DETACHED_NEWTONIAN, PanelFlag.WINDWARD_SHOCK)
        else:
            cpw = _windward_newtonian(mw, tw, gw)
            fw = PanelFlag.WINDWARD_NEWTONIAN
        cp[win] = cpw
        flags[win] = fw

    lee = theta < 0.0
    if np.any(lee):
        if method is PanelMethod.MODIFIED_NEWTONIAN:
            flags[lee] = PanelFlag.SHADOWED
        else:
            gl = gamma if scalar_gamma else g_full[lee]
            cpl, vac = gd.prandtl_meyer_pressure_coefficient(m_full[lee], -theta[lee], gl)
            cp[lee] = cpl
            flags[lee] = np.where(vac, PanelFlag.VACUUM, PanelFlag.LEEWARD_EXPANSION)

    bad = ~np.isfinite(cp)
    if np.any(bad):
        flags[bad] = PanelFlag.FAILED
    return cp, flags


def check_conditions(mach, gamma):
    """Validate freestream Mach number (finite, > 1) and ratio of specific heats (finite, > 1)."""
    mach = check_range("mach", mach, 1.0, np.inf, lo_open=True, hi_open=True)
    gamma = check_range("gamma", gamma, 1.0, np.inf, lo_open=True, hi_open=True)
    return mach, gamma


def panel_pressure_coefficients(
    mach,
    theta,
    gamma=1.4,
    method: PanelMethod | str = PanelMethod.TANGENT_WEDGE_PM,
):
    """Surface pressure coefficient of panels from their local inclination.

    Parameters
    ----------
    mach : float or array_like
        Freestream Mach number (> 1), broadcast against ``theta``: shape (..., 1) for one Mach
        number per flight condition.
    theta : array_like
        Local inclination of each panel to the freestream [rad] in [-pi/2, pi/2], positive on
        windward panels (see :func:`hypergap.aero.integration.local_inclination`); shape
        (..., n_panels).
    gamma : float or array_like
        Ratio of specific heats (> 1), broadcast like ``mach``.
    method : PanelMethod or str
        Pressure method.

    Returns
    -------
    cp : numpy.ndarray
        Pressure coefficient (p - p_inf) / q_inf of each panel.
    flags : numpy.ndarray of int8
        :class:`PanelFlag` value of each panel.

    References
    ----------
    Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., AIAA 2006, ch. 3
    (Newtonian, tangent wedge, shock-expansion); Gentry, Smyth & Oliver, "The Mark IV
    Supersonic-Hypersonic Arbitrary-Body Program", AFFDL-TR-73-159, 1973.
    """
    method = PanelMethod.coerce(method)
    mach, gamma = check_conditions(mach, gamma)
    theta = check_range("theta", theta, -np.pi / 2, np.pi / 2, unit="rad")
    return _pressure_kernel(mach, theta, gamma, method)


def _pressure_partials(mach, sin_t, cos_t, gamma, method: PanelMethod, cp, flags):
    """Unchecked kernel: (dCp/dM, dCp/dtheta) of every panel at the (cp, flags) that
    :func:`_pressure_kernel` gave for the same (mach, theta, gamma), without a second solve;
    theta is given by its sine and cosine (no transcendental function per panel).

    ``mach`` and ``gamma`` are per condition (shape (..., 1), or a scalar gamma), like
    :func:`_pressure_kernel`'s.  Each branch differentiates its own law
    (:mod:`hypergap.gasdynamics.partials`); shadowed and FAILED panels get 0, vacuum panels
    dCp/dM of Cp = -2/(gamma M^2).  A PARALLEL panel (theta == 0) gets the windward law's
    limit theta -> 0+ (tangent wedge: Ackeret's 2/sqrt(M^2 - 1), which the expansion's limit
    theta -> 0- equals; Newtonian: 0).
    """
    shape = np.broadcast_shapes(np.shape(mach), np.shape(sin_t), np.shape(gamma))
    m_full = np.broadcast_to(mach, shape)
    scalar_gamma = np.ndim(gamma) == 0
    g_full = None if scalar_gamma else np.broadcast_to(gamma, shape)
    d_m = np.zeros(shape)
    d_t = np.zeros(shape)

    def put(mask, fn, *args):
        """Evaluate ``fn`` on the panels of ``mask`` (gathered), in cache-sized blocks."""
        if not np.any(mask):
            return
        flat = [a if np.ndim(a) == 0 else np.broadcast_to(a, shape)[mask] for a in args]
        n = int(np.count_nonzero(mask))
        out_m, out_t = np.empty(n), np.empty(n)
        for i0 in range(0, n, _PARTIALS_BLOCK):  # over blocks of panels, not over panels
            sl = slice(i0, i0 + _PARTIALS_BLOCK)
            out_m[sl], out_t[sl] = fn(*(a if np.ndim(a) == 0 else a[sl] for a in flat))
        d_m[mask], d_t[mask] = out_m, out_t

    g = gamma if scalar_gamma else g_full
    shock = flags == PanelFlag.WINDWARD_SHOCK
    if method is PanelMethod.TANGENT_WEDGE_PM:
        shock |= flags == PanelFlag.PARALLEL
    put(shock, gd_partials._shock_partials, m_full, sin_t, cos_t, cp, g)
    newt = (flags == PanelFlag.DETACHED_NEWTONIAN) | (flags == PanelFlag.WINDWARD_NEWTONIAN)
    if np.any(newt):  # Cp_max(M) and its slope once per condition
        cpmax = gd_partials._cp_max(mach, gamma)
        dcpmax = gd_partials._cp_max_derivative(mach, gamma)
        put(newt, gd_partials._newtonian_partials, cpmax, dcpmax, sin_t, cos_t)
    put(flags == PanelFlag.LEEWARD_EXPANSION, gd_partials._expansion_partials, m_full, cp, g)
    put(flags == PanelFlag.VACUUM, gd_partials._vacuum_partials, m_full, g)
    return d_m, d_t


def panel_pressure_partials(
    mach,
    theta,
    gamma=1.4,
    method: PanelMethod | str = PanelMethod.TANGENT_WEDGE_PM,
):
    """Surface pressure coefficients and their partial derivatives in Mach number and
    inclination (the analytic pitch-rate derivatives' kernel, docs/pitch-damping.md).

    Parameters
    ----------
    mach, theta, gamma, method
        As in :func:`panel_pressure_coefficients`.

    Returns
    -------
    cp : numpy.ndarray
        Pressure coefficient of each panel (as :func:`panel_pressure_coefficients`).
    flags : numpy.ndarray of int8
        :class:`PanelFlag` of each panel.
    dcp_dmach : numpy.ndarray
        dCp/dM at fixed theta [-] (of the panel's branch; 0 shadowed or FAILED).
    dcp_dtheta : numpy.ndarray
        dCp/dtheta at fixed M [1/rad] (0 in vacuum, shadowed or FAILED; at theta == 0 the
        windward law's limit).

    References
    ----------
    NACA Report 1135, eq. 139-148; Anderson, *Modern Compressible Flow*, 3rd ed., sec. 4.3
    and 4.14; Lees (1955) (see :mod:`hypergap.gasdynamics.partials`).
    """
    method = PanelMethod.coerce(method)
    mach, gamma = check_conditions(mach, gamma)
    theta = check_range("theta", theta, -np.pi / 2, np.pi / 2, unit="rad")
    cp, flags = _pressure_kernel(mach, theta, gamma, method)
    t = np.asarray(theta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        d_m, d_t = _pressure_partials(mach, np.sin(t), np.cos(t), gamma, method, cp, flags)
    return cp, flags, d_m, d_t
