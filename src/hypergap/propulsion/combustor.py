"""Combustor: constant-area heat and fuel-mass addition (generalized Rayleigh flow).

Each heat-addition step conserves, per unit area of a constant-area duct (Shapiro, *The Dynamics
and Thermodynamics of Compressible Fluid Flow*, 1953, ch. 8, generalized 1-D flow; with no mass
addition it is Rayleigh flow, Anderson, *Modern Compressible Flow*, 3rd ed., section 3.8)::

    mass      G4 = G3 (1 + dm)                    (G = rho V, dm = fuel / air mass flow)
    momentum  p4 + G4 V4 = p3 + G3 V3 = I         (fuel injected with no axial momentum)
    energy    (1 + dm) h04 = h03 + q              (q = eta_b f H per kg of air; fuel enthalpy 0)

With p4 = I - G4 V4 and T4 = p4 V4 / (G4 R) the energy equation is a quadratic in V4,
(k - 1/2) V4^2 - (k I / G4) V4 + h04 = 0 with k = gamma/(gamma - 1), solved in closed form
(supersonic root).  Its discriminant vanishes exactly when M4 = 1: thermal choking, which also
gives the limiting equivalence ratio in closed form for a single step.

The stepped ("ladder tube", Liu et al. 2023 section 2) combustor splits the fuel into
``combustor_steps`` equal parts, each burnt at constant area followed by an isentropic area step,
from A3 to A4.
"""

from __future__ import annotations

import numpy as np

from hypergap.propulsion.nozzle import isentropic_area_change
from hypergap.propulsion.parameters import CombustionParameters
from hypergap.propulsion.stations import GasState

__all__ = ["combustor", "heat_addition", "limiting_phi"]


def heat_addition(
    state: GasState, mass_addition, heat, *, return_margin: bool = False
):
    """One constant-area heat- and mass-addition step (supersonic branch).

    Parameters
    ----------
    state : GasState
        Entry state (supersonic) [Pa, K, m/s].
    mass_addition : array_like
        Added mass flow per unit entry mass flow, dm [-].
    heat : array_like
        Heat released per unit entry mass flow, q [J/kg].

    Returns
    -------
    exit : GasState
        Exit state; where choked it is the sonic state of the largest heat addition the duct
        accepts with the same dm (discriminant clipped at 0).
    choked : numpy.ndarray of bool
        True where the requested heat would drive the flow past M = 1 (thermal choking).
    margin : numpy.ndarray
        Only with ``return_margin``: the discriminant over its value without heat, b^2
        (positive below choking, 0 at M = 1, negative beyond) [-].

    Notes
    -----
    Closed form of the conservation laws in the module docstring (Shapiro 1953, ch. 8).
    """
    dm = np.asarray(mass_addition, dtype=float)
    g_in = state.mass_flux
    impulse = state.impulse_flux
    g_out = g_in * (1.0 + dm)
    h0_out = (state.total_enthalpy + np.asarray(heat, dtype=float)) / (1.0 + dm)
    k = state.gamma / (state.gamma - 1.0)
    b = k * impulse / g_out
    disc = b**2 - 2.0 * (2.0 * k - 1.0) * h0_out
    choked = disc < 0.0
    v = (b + np.sqrt(np.maximum(disc, 0.0))) / (2.0 * k - 1.0)
    p = impulse - g_out * v
    t = p * v / (g_out * state.gas_constant)
    out = GasState(p, t, v, state.gamma, state.gas_constant)
    if return_margin:
        return out, choked, disc / b**2
    return out, choked


def _fuel_split(phi, params: CombustionParameters) -> tuple[np.ndarray, np.ndarray]:
    """Fuel mass and heat per kg of air of one of the equal steps."""
    n = params.combustor_steps
    f = np.asarray(phi, dtype=float) * params.fuel_air_stoichiometric / n
    return f, params.combustion_efficiency * params.heating_value * f


def combustor(
    entry: GasState, entry_area: float, exit_area: float, phi, params: CombustionParameters,
    *, return_margin: bool = False,
):
    """Stepped constant-area combustor from area A3 to A4.

    Parameters
    ----------
    entry : GasState
        Combustor entry state (station 3), in burner gas properties.
    entry_area, exit_area : float
        A3 and A4 [m^2] (A4 >= A3).
    phi : array_like
        Equivalence ratio [-].
    params : CombustionParameters
        Fuel and model parameters.

    Returns
    -------
    exit : GasState
        Station-4 state.
    choked : numpy.ndarray of bool
        True where any step chokes thermally.
    margin : numpy.ndarray
        Only with ``return_margin``: smallest choking margin of the steps (see
        :func:`heat_addition`) [-].
    """
    n = params.combustor_steps
    areas = np.linspace(entry_area, exit_area, n + 1)
    f_step, q_step = _fuel_split(phi, params)
    state = entry
    choked = np.zeros(np.shape(entry.pressure), dtype=bool)
    burnt = np.zeros_like(f_step)  # fuel already added per kg of air
    margin = np.full(np.broadcast(choked, f_step).shape, np.inf)
    for i in range(n):
        # per unit of the mass flow entering this step
        state, c, mg = heat_addition(state, f_step / (1.0 + burnt), q_step / (1.0 + burnt),
                                     return_margin=True)
        choked = choked | c
        margin = np.minimum(margin, mg)
        burnt = burnt + f_step
        if areas[i + 1] != areas[i]:
            state, _ = isentropic_area_change(state, areas[i + 1] / areas[i])
    if return_margin:
        return state, choked, margin
    return state, choked


def _single_step_limit(entry: GasState, params: CombustionParameters) -> np.ndarray:
    """phi at which ONE constant-area step burning all the fuel at the entry state chokes [-]
    (closed form, see :func:`limiting_phi`); not clipped."""
    k = entry.gamma / (entry.gamma - 1.0)
    big_k = (k * entry.impulse_flux / entry.mass_flux) ** 2 / (2.0 * (2.0 * k - 1.0))
    h0 = entry.total_enthalpy
    f = params.fuel_air_stoichiometric
    eh = params.combustion_efficiency * params.heating_value
    a = eh * f**2
    b = f * (eh + h0)
    c = h0 - big_k
    return (-b + np.sqrt(np.maximum(b**2 - 4.0 * a * c, 0.0))) / (2.0 * a)


def limiting_phi(
    entry: GasState, entry_area: float, exit_area: float, params: CombustionParameters,
    phi_max: float = 50.0,
) -> np.ndarray:
    """Equivalence ratio at which the combustor chokes thermally (M = 1 in a step).

    Parameters
    ----------
    entry : GasState
        Combustor entry state (station 3), supersonic, burner gas properties.
    entry_area, exit_area : float
        A3 and A4 [m^2].
    params : CombustionParameters
        Fuel and model parameters.
    phi_max : float
        Upper end of the search; returned where even ``phi_max`` does not choke [-].

    Returns
    -------
    numpy.ndarray
        phi_lim [-]; 0 where the entry is not supersonic.

    Notes
    -----
    For one step the discriminant condition is a quadratic in phi (closed form):
    eta H f^2 phi^2 + f (eta H + h03) phi + h03 - K = 0, K = (k I / G3)^2 / (2 (2k - 1)).
    For several steps the smallest step margin (discriminant / b^2) is continuous and
    decreasing in phi; its root lies in [phi_1, n phi_1] (phi_1 the single-step limit, n the
    steps: the first step alone chokes at n phi_1) and is found by the Illinois method
    (vectorized); the returned value is the bracket's lower end (not choked) to 1e-12
    relative.
    """
    phi_one = _single_step_limit(entry, params)
    n = params.combustor_steps
    if n == 1:
        return np.clip(phi_one, 0.0, phi_max)

    # Illinois (modified regula falsi) on the smallest choking margin, which is continuous and
    # decreasing in phi (Dowell & Jarratt, BIT 11, 1971), from the bracket [phi_1, n phi_1]:
    # the first step burns phi / n at the entry state, so it chokes exactly at n phi_1 (the
    # closed-form single-step limit), and all the fuel burnt at the entry area, phi_1, chokes
    # no later than the stepped combustor (checked: where the margin at phi_1 is not positive
    # the bracket starts at 0)
    def margin(phi):
        return combustor(entry, entry_area, exit_area, phi, params, return_margin=True)[2]

    shape = np.broadcast_shapes(np.shape(entry.pressure), np.shape(phi_one))
    one = np.clip(np.nan_to_num(np.broadcast_to(phi_one, shape), nan=0.0), 0.0, phi_max)
    ends = np.stack([one, np.minimum(n * one * (1.0 + 1e-9), phi_max)])
    f_ends = margin(ends)
    lo_ok = f_ends[0] > 0.0
    lo = np.where(lo_ok, ends[0], 0.0)
    f_lo = np.where(lo_ok, f_ends[0], margin(np.zeros(shape)) if not np.all(lo_ok) else 1.0)
    hi_cut = f_ends[1] <= 0.0
    hi = np.where(hi_cut, ends[1], phi_max)
    f_hi = np.where(hi_cut, f_ends[1], margin(np.full(shape, phi_max))
                    if not np.all(hi_cut) else -1.0)
    never = f_hi > 0.0
    side = np.zeros(shape, dtype=int)
    x = lo
    for _ in range(100):
        active = (hi - lo) > 1e-12 * np.maximum(hi, 1.0)
        if not np.any(active & ~never):
            break
        denom = np.where(f_lo - f_hi == 0.0, 1.0, f_lo - f_hi)
        x = np.clip((lo * (-f_hi) + hi * f_lo) / denom, lo, hi)
        x = np.where(f_lo - f_hi == 0.0, 0.5 * (lo + hi), x)
        fx = margin(x)
        right = fx > 0.0  # root right of x: move lo
        lo, f_lo_new = np.where(right, x, lo), np.where(right, fx, f_lo)
        hi, f_hi_new = np.where(right, hi, x), np.where(right, f_hi, fx)
        # Illinois: halve the stale end's value when the same end is kept twice
        f_hi_new = np.where(right & (side == 1), 0.5 * f_hi_new, f_hi_new)
        f_lo_new = np.where(~right & (side == -1), 0.5 * f_lo_new, f_lo_new)
        side = np.where(right, 1, -1)
        f_lo, f_hi = f_lo_new, f_hi_new
        stop = fx == 0.0
        lo, hi = np.where(stop, x, lo), np.where(stop, x, hi)
    out = np.where(never, phi_max, lo)
    return np.where(entry.mach > 1.0, out, 0.0)
