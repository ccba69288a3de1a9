"""1-D scramjet performance from the vehicle's own flowpath (momentum thrust).

Stations (Liu et al. 2023, section 2; :mod:`hypergap.geometry.flowpath`): 0 freestream,
1 cowl-lip plane behind the forebody ramp shocks, 2 end of the isentropic intake compression,
3 end of the constant-area (adiabatic, frictionless) isolator, 4 combustor exit (stepped
constant-area heat addition, :mod:`hypergap.propulsion.combustor`), 5 internal-nozzle exit
(isentropic expansion to A5 = A_e).

Thrust (control volume = the internal flowpath between the cowl-lip plane 1 and the nozzle exit
plane 5; every other wetted surface, including the forebody ramps, the cowl exterior and the
aft-body, is integrated by the aero panel method with p - p_inf; see docs/propulsion.md)::

    F_T = m_a [(1 + phi f_st) V5 - V1] + (p5 - p_inf) A5 - (p1 - p_inf) A1

positive forward along the body x axis.  C_T = 2 F_T / (rho_inf V_inf^2 S_cap),
Isp = F_T / (m_f g0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.atmosphere import standard_atmosphere
from hypergap.geometry.flowpath import FlowpathStations
from hypergap.propulsion.combustor import combustor, limiting_phi
from hypergap.propulsion.inlet import captured_height, forebody_compression
from hypergap.propulsion.nozzle import isentropic_area_change
from hypergap.propulsion.parameters import CombustionParameters, EngineFlag
from hypergap.propulsion.stations import GasState
from hypergap.units import G0
from hypergap.validation import InputError, check_range

__all__ = ["ScramjetPerformance", "StationStates", "scramjet_performance"]

#: Mach range accepted by :func:`scramjet_performance` [-].
MACH_RANGE = (1.5, 25.0)
#: Angle-of-attack range accepted [rad] (+-30 deg).
ALPHA_LIMIT = np.pi / 6.0
#: Equivalence-ratio range accepted [-].
PHI_RANGE = (0.0, 10.0)


@dataclass(frozen=True)
class StationStates:
    """Flow states at stations 0..5 (leading axis of length 6, then the condition shape).

    Attributes
    ----------
    pressure : numpy.ndarray
        Static pressure [Pa].
    temperature : numpy.ndarray
        Static temperature [K].
    mach : numpy.ndarray
        Mach number [-] (with the station's gamma).
    velocity : numpy.ndarray
        Velocity [m/s].
    area : numpy.ndarray
        Stream-tube area [m^2]: 0 the captured freestream tube, 1 the captured tube in the lip
        plane (m_a / (rho1 V1); equals A1 only when capture and A1 are consistent), 2..5 the
        flowpath areas A2, A3, A4, A5.
    gamma : numpy.ndarray
        Ratio of specific heats of each station, shape (6,) [-].
    """

    pressure: np.ndarray
    temperature: np.ndarray
    mach: np.ndarray
    velocity: np.ndarray
    area: np.ndarray
    gamma: np.ndarray


@dataclass(frozen=True)
class ScramjetPerformance:
    """Scramjet performance at one or many flight conditions (arrays of the broadcast shape).

    Attributes
    ----------
    thrust : numpy.ndarray
        F_T along the body x axis, positive forward [N].
    mass_flow : numpy.ndarray
        Captured air mass flow m_a (with spillage) [kg/s].
    fuel_flow : numpy.ndarray
        Hydrogen mass flow m_f = phi_eff f_st m_a [kg/s].
    specific_impulse : numpy.ndarray
        Fuel specific impulse F_T / (m_f g0) [s] (0 without fuel or when unstarted).
    thrust_coefficient : numpy.ndarray
        C_T = 2 F_T / (rho V^2 S_cap) [-].
    capture_ratio : numpy.ndarray
        m_a / (rho V S_cap) [-] (1 at the shock-on-lip design point).
    limiting_phi : numpy.ndarray
        Equivalence ratio at which the combustor chokes thermally [-].
    phi_effective : numpy.ndarray
        phi actually burnt, min(phi, limiting_phi) [-].
    flags : numpy.ndarray of int
        :class:`EngineFlag` bits per condition.
    stations : StationStates
        p, T, M, V and areas at stations 0..5.
    """

    thrust: np.ndarray
    mass_flow: np.ndarray
    fuel_flow: np.ndarray
    specific_impulse: np.ndarray
    thrust_coefficient: np.ndarray
    capture_ratio: np.ndarray
    limiting_phi: np.ndarray
    phi_effective: np.ndarray
    flags: np.ndarray
    stations: StationStates

    @property
    def started(self) -> np.ndarray:
        """True where the inlet is started (no UNSTART bit) [bool]."""
        return (self.flags & EngineFlag.UNSTART) == 0

    @property
    def valid(self) -> np.ndarray:
        """True where neither UNSTART nor THERMALLY_CHOKED is set [bool]."""
        return (self.flags & (EngineFlag.UNSTART | EngineFlag.THERMALLY_CHOKED)) == 0


def _validate(mach, alpha, phi, altitude):
    m = check_range("mach", mach, *MACH_RANGE)
    a = check_range("alpha", alpha, -ALPHA_LIMIT, ALPHA_LIMIT, unit="rad")
    p = check_range("phi", phi, *PHI_RANGE)
    h = check_range("altitude", altitude, 0.0, 86000.0, unit="m")
    try:
        return np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (m, a, p, h)))
    except ValueError as exc:
        raise InputError("mach", f"mach, alpha, phi, altitude do not broadcast: {exc}") from exc


def _flags(phi_in, phi_lim, h_cap, h_geo, expansion, no_fuel) -> np.ndarray:
    """The :class:`EngineFlag` bits other than UNSTART, per condition."""
    flags = np.zeros(phi_in.shape, dtype=np.int64)
    flags |= np.where(phi_in > phi_lim * (1.0 + 1e-12), int(EngineFlag.THERMALLY_CHOKED), 0)
    flags |= np.where(h_cap < h_geo * (1.0 - 1e-9), int(EngineFlag.SPILLAGE), 0)
    flags |= np.where(expansion, int(EngineFlag.FOREBODY_EXPANSION), 0)
    flags |= np.where(no_fuel, int(EngineFlag.NO_FUEL), 0)
    return flags


def _station_arrays(states, thrust):
    """(p, T, V, M) stacked over the stations 0..5, and the mask of conditions whose flow and
    thrust are finite; the others take the freestream state at every station."""
    p_st = np.stack([s.pressure for s in states])
    t_st = np.stack([s.temperature for s in states])
    v_st = np.stack([s.velocity for s in states])
    m_st = np.stack([s.mach for s in states])
    finite = np.all(np.isfinite(p_st) & np.isfinite(t_st) & np.isfinite(v_st), axis=0)
    finite &= np.isfinite(thrust)
    if not np.all(finite):
        for arr in (p_st, t_st, v_st, m_st):
            arr[:, ~finite] = arr[0, ~finite]
    return p_st, t_st, v_st, m_st, finite


def _station_areas(flowpath: FlowpathStations, h_cap, a1_eff) -> np.ndarray:
    """Stream-tube areas of the stations 0..5 (:class:`StationStates` ``area``) [m^2]."""
    full = np.ones_like(a1_eff)
    return np.stack([h_cap * flowpath.width, a1_eff, full * flowpath.isolator_area,
                     full * flowpath.isolator_area, full * flowpath.combustor_exit_area,
                     full * flowpath.nozzle_exit_area])


def scramjet_performance(
    flowpath: FlowpathStations,
    mach,
    alpha,
    phi,
    altitude,
    params: CombustionParameters | None = None,
) -> ScramjetPerformance:
    """Thrust, mass flow, specific impulse and station states of the 1-D scramjet.

    Parameters
    ----------
    flowpath : FlowpathStations
        The vehicle's internal flowpath (geometry contract).
    mach : array_like
        Freestream Mach number [-], in [1.5, 25].
    alpha : array_like
        Angle of attack [rad], in [-pi/6, pi/6].
    phi : array_like
        Fuel equivalence ratio [-], in [0, 10].
    altitude : array_like
        Geometric altitude [m], in [0, 86000] (US Standard Atmosphere 1976).
    params : CombustionParameters, optional
        Fuel and gas model; defaults to hydrogen, eta_b = 0.9.

    Returns
    -------
    ScramjetPerformance
        Frozen, arrays of the broadcast shape of the inputs; flags per condition.

    Raises
    ------
    InputError
        For inputs outside the ranges above or that do not broadcast.

    Notes
    -----
    Thermal choking (phi > limiting_phi): the heat release is limited to the choking value
    (performance frozen at the limit, flag THERMALLY_CHOKED).  Unstart (a detached ramp shock
    or an intake contraction below the isentropic limit): thrust, C_T and Isp are 0 (flag
    UNSTART).  Methods: Heiser & Pratt, *Hypersonic Airbreathing Propulsion*, AIAA 1994,
    ch. 4-6 (stream-thrust analysis); Shapiro (1953) ch. 8 (heat and mass addition);
    NACA Report 1135 (shock and isentropic relations).
    """
    if not isinstance(flowpath, FlowpathStations):
        raise InputError("flowpath", f"flowpath must be FlowpathStations, got {type(flowpath)}")
    params = CombustionParameters() if params is None else params
    m, a, phi_in, h = _validate(mach, alpha, phi, altitude)
    shape = m.shape
    m, a, phi_in, h = (np.ravel(x).copy() for x in (m, a, phi_in, h))
    g_in, g_b, r = params.gamma_inlet, params.gamma_burner, params.gas_constant

    atm = standard_atmosphere(h)
    t0 = np.asarray(atm.temperature, dtype=float)
    p0 = np.asarray(atm.pressure, dtype=float)
    v0 = m * np.sqrt(g_in * r * t0)
    s0 = GasState(p0, t0, v0, g_in, r)
    rho0 = s0.density

    # forebody ramp shocks and capture
    fb = forebody_compression(flowpath, m, a, g_in)
    t1 = t0 * fb.temperature_ratio
    s1 = GasState(p0 * fb.pressure_ratio, t1, fb.mach * np.sqrt(g_in * r * t1), g_in, r)
    h_cap, h_geo = captured_height(flowpath, a, fb.shock_angles)
    h_cap = np.maximum(h_cap, 1e-9 * max(float(np.max(h_geo, initial=0.0)), 1e-3))
    mdot = rho0 * v0 * h_cap * flowpath.width
    a1_eff = mdot / s1.mass_flux

    # intake (isentropic), isolator (constant area, adiabatic, frictionless)
    s2, intake_choked = isentropic_area_change(s1, flowpath.isolator_area / a1_eff)
    s3 = s2
    s3b = s3.with_gas(g_b, r)

    # combustor with thermal-choking limit
    phi_lim = limiting_phi(s3b, flowpath.isolator_area, flowpath.combustor_exit_area, params)
    phi_eff = np.minimum(phi_in, phi_lim)
    s4, _ = combustor(s3b, flowpath.isolator_area, flowpath.combustor_exit_area, phi_eff, params)
    s5, _ = isentropic_area_change(s4, flowpath.nozzle_exit_area / flowpath.combustor_exit_area)

    f_fuel = phi_eff * params.fuel_air_stoichiometric
    thrust = (
        mdot * ((1.0 + f_fuel) * s5.velocity - s1.velocity)
        + (s5.pressure - p0) * flowpath.nozzle_exit_area
        - (s1.pressure - p0) * flowpath.inlet_area
    )

    no_fuel = phi_eff <= 1e-9  # below 1e-9 the fuel flow is numerically nil
    flags = _flags(phi_in, phi_lim, h_cap, h_geo, fb.expansion, no_fuel)
    p_st, t_st, v_st, m_st, finite = _station_arrays([s0, s1, s2, s3b, s4, s5], thrust)
    unstart = fb.detached | intake_choked | ~finite
    flags |= np.where(unstart, int(EngineFlag.UNSTART), 0)

    thrust = np.where(unstart, 0.0, thrust)
    fuel_flow = f_fuel * mdot
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        isp = np.where(~no_fuel & ~unstart, thrust / (fuel_flow * G0), 0.0)
    ct = 2.0 * thrust / (rho0 * v0**2 * flowpath.capture_area)
    capture_ratio = mdot / (rho0 * v0 * flowpath.capture_area)
    area = _station_areas(flowpath, h_cap, a1_eff)

    def rs(x):
        return x.reshape(x.shape[:-1] + shape)

    stations = StationStates(
        pressure=rs(p_st),
        temperature=rs(t_st),
        mach=rs(m_st),
        velocity=rs(v_st),
        area=rs(area),
        gamma=np.array([g_in, g_in, g_in, g_b, g_b, g_b]),
    )
    return ScramjetPerformance(
        thrust=rs(thrust),
        mass_flow=rs(mdot),
        fuel_flow=rs(fuel_flow),
        specific_impulse=rs(isp),
        thrust_coefficient=rs(ct),
        capture_ratio=rs(capture_ratio),
        limiting_phi=rs(np.where(unstart, 0.0, phi_lim)),
        phi_effective=rs(np.where(unstart, 0.0, phi_eff)),
        flags=rs(flags),
        stations=stations,
    )
