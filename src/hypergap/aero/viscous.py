"""Viscous (skin-friction) loads of panels from their own inviscid edge state.

Per panel and flight condition (Anderson, *Hypersonic and High-Temperature Gas Dynamics*,
2nd ed., AIAA 2006, ch. 6, the "local flat plate" approach of HABP-type codes; Gentry, Smyth &
Oliver, AFFDL-TR-73-159, 1973):

1. **Edge state.**  The total temperature T_0 = T_inf (1 + (gamma-1)/2 M^2) is kept across
   shocks and expansions; the edge static pressure is the panel's, p_e = p_inf (1 + gamma/2 M^2
   Cp); the edge total pressure is the freestream's on expansion/parallel/shadowed panels, that
   behind the panel's oblique shock on attached-shock panels (its normal Mach component
   M^2 sin^2 beta = M^2 ((gamma+1)/4 Cp + 1/M^2) follows from the tangent-wedge Cp itself:
   Cp = 4/(gamma+1) (sin^2 beta - 1/M^2)), and that behind a normal shock on Newtonian panels.
   Then M_e from p_0e/p_e (isentropic) and T_e = T_0 / (1 + (gamma-1)/2 M_e^2).  Vacuum
   panels carry no friction.
2. **Running length** x: the distance along the freestream from the most upstream vertex of
   the panel's component (a connected shell, or a caller-given grouping) to the centroid.
3. **Regime**: laminar while Re_x = rho_e u_e x / mu_e < Re_x,tr, turbulent beyond (a fixed
   transition Reynolds number; Anderson 2006, section 6.x quotes hypersonic flat-plate
   transition at Re_x of order 1e6 to 1e7 -- the default 1e6 is the conservative (early
   transition, more drag) end).  Turbulent flow is evaluated from the leading edge (no virtual
   origin shift).
4. **Wall temperature**: fixed, or radiative equilibrium eps sigma T_w^4 = q_conv with the
   Reynolds analogy St = cf / (2 Pr^(2/3)) (Colburn), q_conv = St rho_e u_e c_p (T_aw - T_w),
   T_aw = T_e (1 + r (gamma-1)/2 M_e^2), r = Pr^(1/2) laminar, 0.89 turbulent (White,
   *Viscous Fluid Flow*, 3rd ed., 2006, sections 7-3 and 7-8); solved by Newton iterations from
   T_w = T_aw (the residual is convex and increasing in T_w, so the iterates decrease
   monotonically to the root), with cf re-evaluated at the new wall temperature.
5. **Force**: tau_w = cf rho_e u_e^2 / 2 along the panel-tangent component of the local flow
   direction, tau/q_inf = cf (p_e / p_inf) (M_e / M_inf)^2.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from hypergap.aero.friction import (
    TURBULENT_RECOVERY_FACTOR,
    _eckert_laminar,
    _sutherland,
    _van_driest_ii_fc,
    sutherland_viscosity,
)
from hypergap.aero.pressure import PanelFlag
from hypergap.aero.running_length import running_lengths
from hypergap.aero.scratch import FRESH, current_pool, scratch_scope
from hypergap.atmosphere import GAS_CONSTANT_AIR, AtmosphereState, standard_atmosphere
from hypergap.validation import InputError, as_enum, check_range

__all__ = [
    "Freestream",
    "FrictionGeometry",
    "STEFAN_BOLTZMANN",
    "ViscousSettings",
    "WallTemperatureMode",
    "friction_coefficients",
    "friction_stress",
    "radiative_wall_ratio",
    "running_lengths",
]

#: Stefan-Boltzmann constant [W/(m^2 K^4)] (CODATA 2018, exact in the SI).
STEFAN_BOLTZMANN = 5.670374419e-8
#: Newton iterations of the radiative-equilibrium wall temperature: from the upper bound
#: u0 = (k/(1+k))^(1/4) of the root of u^4 + k u - k = 0, three steps leave a relative error
#: below 1e-6 for every k in [1e-6, 1e6] (checked in tests/aero/test_aero_viscous.py).
_NEWTON_STEPS = 3
#: Evaluations of cf setting the heat-transfer coefficient of the wall-temperature solve.
_CF_PASSES = 1
#: Lowest transformed (equivalent incompressible) Reynolds number F_Re Re_x of a turbulent
#: panel.  Below it the panel is laminar: the incompressible law 0.455 / ln^2(0.06 Re) is a
#: fit from Re ~ 1e5 up (White 2006, ch. 6; see :func:`flat_plate_skin_friction`) and
#: singular at Re = 1/0.06, and a boundary layer expanded that far (M_e >> M_inf, T_e of a
#: few kelvin, on the lee of a deflected elevon) relaminarizes (Narasimha & Sreenivasan
#: 1979, "Relaminarization of fluid flows", Adv. Appl. Mech. 19).  Ordinary panels past
#: transition have F_Re Re_x > 1e4, so the bound only acts on such near-vacuum panels
#: (tests/aero/test_aero_viscous.py).
MIN_TURBULENT_TRANSFORMED_RE = 1e4


class WallTemperatureMode(enum.Enum):
    """How the wall temperature is set."""

    FIXED = "fixed"
    RADIATIVE_EQUILIBRIUM = "radiative_equilibrium"


@dataclass(frozen=True)
class Freestream:
    """Static freestream state for viscous loads (the Mach number comes with the conditions).

    Parameters
    ----------
    pressure : float or array_like
        Static pressure p_inf [Pa] (> 0), broadcast against the flight conditions.
    temperature : float or array_like
        Static temperature T_inf [K] (> 0), broadcast likewise.
    gas_constant : float
        Specific gas constant R [J/(kg K)] (default air, US 1976).
    """

    pressure: float | np.ndarray
    temperature: float | np.ndarray
    gas_constant: float = GAS_CONSTANT_AIR

    def __post_init__(self) -> None:
        for name, unit in (("pressure", "Pa"), ("temperature", "K")):
            v = check_range(name, getattr(self, name), 0.0, np.inf, lo_open=True,
                            hi_open=True, unit=unit)
            object.__setattr__(self, name, v)
        object.__setattr__(self, "gas_constant", check_range(
            "gas_constant", self.gas_constant, 0.0, np.inf, lo_open=True, hi_open=True))

    @classmethod
    def from_atmosphere(cls, state: AtmosphereState) -> Freestream:
        """The freestream of a :class:`hypergap.atmosphere.AtmosphereState`."""
        return cls(pressure=state.pressure, temperature=state.temperature)

    @classmethod
    def at_altitude(cls, altitude) -> Freestream:
        """US Standard Atmosphere 1976 at geometric altitude(s) [m]."""
        return cls.from_atmosphere(standard_atmosphere(altitude))

    @property
    def density(self):
        """rho = p / (R T) [kg/m^3]."""
        return np.asarray(self.pressure) / (self.gas_constant * np.asarray(self.temperature))

    @property
    def viscosity(self):
        """Sutherland viscosity mu(T_inf) [Pa s]."""
        return sutherland_viscosity(self.temperature)


@dataclass(frozen=True)
class ViscousSettings:
    """Skin-friction model options (the vehicle file's ``[viscous]`` table).

    Parameters
    ----------
    enabled : bool
        Add skin friction (``False``: inviscid).
    transition_reynolds : float
        Transition Reynolds number Re_x,tr [-] in [1e4, inf]; ``inf`` keeps every panel
        laminar (default 1e6, see the module docstring).
    wall_mode : WallTemperatureMode or str
        ``"radiative_equilibrium"`` (default) or ``"fixed"``.
    wall_temperature : float
        Wall temperature of the fixed mode [K] (> 0).
    emissivity : float
        Surface emissivity of the radiative-equilibrium mode, in (0, 1] (default 0.8).
    prandtl : float
        Prandtl number of air (default 0.71).
    """

    enabled: bool = True
    transition_reynolds: float = 1e6
    wall_mode: WallTemperatureMode | str = WallTemperatureMode.RADIATIVE_EQUILIBRIUM
    wall_temperature: float = 1000.0
    emissivity: float = 0.8
    prandtl: float = 0.71

    def __post_init__(self) -> None:
        object.__setattr__(self, "enabled", bool(self.enabled))
        object.__setattr__(self, "transition_reynolds", check_range(
            "transition_reynolds", self.transition_reynolds, 1e4, np.inf))
        object.__setattr__(self, "wall_mode",
                           as_enum("wall_mode", self.wall_mode, WallTemperatureMode))
        object.__setattr__(self, "wall_temperature", check_range(
            "wall_temperature", self.wall_temperature, 0.0, np.inf, lo_open=True,
            hi_open=True, unit="K"))
        object.__setattr__(self, "emissivity", check_range(
            "emissivity", self.emissivity, 0.0, 1.0, lo_open=True))
        object.__setattr__(self, "prandtl", check_range(
            "prandtl", self.prandtl, 0.0, np.inf, lo_open=True, hi_open=True))


def radiative_wall_ratio(k, ws=FRESH):
    """Root u in (0, 1) of u^4 + k u - k = 0: the radiative-equilibrium T_w / T_aw.

    eps sigma T_w^4 = h (T_aw - T_w) with u = T_w / T_aw and k = h / (eps sigma T_aw^3) >= 0.
    Newton iterations (:data:`_NEWTON_STEPS`) from u0 = max((k/(1+k))^(1/4), 1e-3), an upper
    bound of the root (the residual there is k (u0 - k/(1+k)) >= 0; the residual is convex and
    increasing in u, so the iterates fall monotonically to the root).  The Newton step
    u - (u^4 + k u - k) / (4 u^3 + k) is evaluated as (3 u^4 + k) / (4 u^3 + k).
    ``ws``: where the result and temporaries come from (:mod:`hypergap.aero.scratch`).
    """
    k = np.asarray(k, dtype=float)
    u = np.add(k, 1.0, out=ws.empty(k.shape))
    np.divide(k, u, out=u)
    np.sqrt(u, out=u)
    np.sqrt(u, out=u)
    np.maximum(u, 1e-3, out=u)
    mark = ws.mark()
    a, b = ws.empty(k.shape), ws.empty(k.shape)
    for _ in range(_NEWTON_STEPS):
        np.multiply(u, u, out=a)
        a *= u  # u^3
        np.multiply(a, u, out=b)
        b *= 3.0
        b += k  # 3 u^4 + k
        a *= 4.0
        a += k  # 4 u^3 + k
        np.divide(b, a, out=u)
    ws.release(mark)
    return u


#: Pressure process class of each PanelFlag for the edge temperature (see _edge_state):
#: 0 isentropic from the freestream, 1 behind the attached oblique shock, 2 Newtonian,
#: 3 no friction (vacuum, failed).
_FLAG_CLASS = np.zeros(len(PanelFlag), dtype=np.int8)
_FLAG_CLASS[PanelFlag.WINDWARD_SHOCK] = 1
_FLAG_CLASS[[PanelFlag.DETACHED_NEWTONIAN, PanelFlag.WINDWARD_NEWTONIAN]] = 2
_FLAG_CLASS[[PanelFlag.VACUUM, PanelFlag.FAILED]] = 3


def _edge_state(mach, gamma, cp, flags, ws=FRESH):
    """Edge state of the live panels (see the module docstring, step 1).

    Returns the flat indices ``idx`` of the live panels (p_e > 0, not vacuum or failed) in
    the broadcast shape ``shape`` of the inputs, grouped by pressure process (isentropic,
    shock, Newtonian), their condition rows ``idx // n`` (2-D shapes; else None), and on them
    p_e/p_inf, M_e^2, T_e/T_inf, the freestream M^2 and gamma.

    T_e from the panel's own process, without iteration: behind an attached oblique shock the
    static-temperature jump of its normal Mach component (NACA Report 1135, Eq. 94, a rational
    function); on expansion/parallel/shadowed panels isentropic from the freestream,
    (p_e/p_inf)^((gamma-1)/gamma); on Newtonian panels isentropic from the normal-shock total
    pressure, T_0 (p_e/p_0')^((gamma-1)/gamma).  M_e^2 = 2/(gamma-1) (T_0/T_e - 1).  Each law is
    evaluated on its own panels only (contiguous runs of the grouped panels); what depends on
    the condition alone (T_0, p_0') once per condition; the power laws as exp(e ln x).
    """
    mm = mach * mach
    shape = np.broadcast_shapes(cp.shape, np.shape(mm), np.shape(gamma), np.shape(flags))
    kind = _FLAG_CLASS.take(np.broadcast_to(flags, shape).ravel())
    parts = [np.flatnonzero(kind == c) for c in (0, 1, 2)]
    idx = np.concatenate(parts)
    rows = idx // shape[1] if len(shape) == 2 else None
    cpl = _take(np.broadcast_to(cp, shape).ravel(), idx, ws)
    pe = np.multiply(cpl, _gather((0.5 * gamma) * mm, idx, shape, rows, ws), out=ws.empty(idx.size))
    pe += 1.0
    if not np.all(pe > 0.0):  # p_e <= 0 without the vacuum flag (round-off): no friction there
        keep = pe > 0.0
        bounds = np.cumsum([0] + [p.size for p in parts])
        parts = [p[keep[b0:b1]] for p, b0, b1 in zip(parts, bounds[:-1], bounds[1:])]
        idx, cpl, pe = idx[keep], cpl[keep], pe[keep]
        rows = None if rows is None else rows[keep]
    n = idx.size
    n_iso, n_shock = parts[0].size, parts[1].size
    iso, shock, newt = slice(0, n_iso), slice(n_iso, n_iso + n_shock), slice(n_iso + n_shock, n)
    m2 = _gather(mm, idx, shape, rows, ws)
    g = _gather(gamma, idx, shape, rows, ws)
    t0 = _per_condition(_total_temperature_ratio, shape, idx, rows, ws, mm, gamma)  # T0/T_inf
    te = ws.empty(n)

    def sel(v, part):
        return v if np.ndim(v) == 0 else v[part]

    if n_iso:
        np.log(pe[iso], out=te[iso])
        te[iso] *= _isentropic_exponent(sel(g, iso))
        np.exp(te[iso], out=te[iso])
    if n_iso + n_shock < n:
        p0n = _per_condition(_pitot_total_pressure_ratio, shape, idx[newt],
                             None if rows is None else rows[newt], FRESH, mm, gamma)
        te[newt] = _power(pe[newt] / p0n, _isentropic_exponent(sel(g, newt))) * t0[newt]
    if n_shock:
        mark = ws.mark()
        gs = sel(g, shock)
        mn2 = np.multiply(m2[shock] if np.ndim(m2) else m2, cpl[shock],
                          out=ws.empty(n_shock))
        mn2 *= 0.25 * (gs + 1.0)
        mn2 += 1.0
        np.maximum(mn2, 1.0, out=mn2)  # M^2 sin^2(beta)
        t2 = np.multiply(mn2, 2.0 * gs, out=te[shock])
        t2 -= gs - 1.0
        t3 = np.multiply(mn2, gs - 1.0, out=ws.empty(n_shock))
        t3 += 2.0
        t2 *= t3
        mn2 *= (gs + 1.0) ** 2
        t2 /= mn2  # T2/T1
        ws.release(mark)
    me2 = np.divide(t0, te, out=t0)
    me2 -= 1.0
    me2 *= 2.0 / (g - 1.0)
    np.maximum(me2, 1e-12, out=me2)
    return idx, rows, shape, pe, me2, te, m2, g


def _total_temperature_ratio(m2, gamma):
    """T_0 / T = 1 + (gamma-1)/2 M^2."""
    return 1.0 + 0.5 * (gamma - 1.0) * m2


def _isentropic_exponent(gamma):
    """(gamma - 1) / gamma: T ratio = p ratio ^ this."""
    return (gamma - 1.0) / gamma


def _pitot_total_pressure_ratio(m2, gamma):
    """Total pressure behind a normal shock over the upstream static one, p_0' / p (NACA
    Report 1135, Eq. 99, times the upstream p_0 / p)."""
    gm1 = gamma - 1.0
    t0 = _total_temperature_ratio(m2, gamma)
    return ((gamma + 1.0) * m2 / (gm1 * m2 + 2.0)) ** (gamma / gm1) * (
        (gamma + 1.0) / (2.0 * gamma * m2 - gm1)) ** (1.0 / gm1) * t0 ** (gamma / gm1)


def _power(x, e):
    """x ** e for x > 0 as exp(e ln x), in place on ``x`` (a temporary)."""
    np.log(x, out=x)
    x *= e
    return np.exp(x, out=x)


def _per_condition(fn, shape, idx, rows, ws, *args):
    """``fn(*args)`` on the panels ``idx``: evaluated once per condition and gathered when the
    arguments are per condition (scalars or shape (m, 1)), else on the gathered panels."""
    if any(np.shape(a) == shape for a in args if np.ndim(a)):
        return fn(*(_gather(a, idx, shape, rows) for a in args))
    v = fn(*args)
    return _gather(v, idx, shape, rows, ws) if np.ndim(v) else np.full(idx.size, float(v))


def _take(a, idx, ws=FRESH):
    """``a.take(idx)`` of a 1-D array into an array from ``ws``."""
    return a.take(idx, out=ws.empty(idx.size, a.dtype), mode="wrap")  # idx valid: no checks


def _gather(a, idx, shape, rows=None, ws=FRESH):
    """Entries ``idx`` of ``a`` broadcast to ``shape`` (flat), without materializing
    per-condition arrays of shape (m, 1) (``rows``: ``idx // shape[1]`` if already known);
    scalars pass through."""
    a = np.asarray(a)
    if a.ndim == 0:
        return a
    if a.shape == shape:
        return _take(a.ravel(), idx, ws)
    if len(shape) == 2 and a.shape == (shape[0], 1):
        return _take(a.ravel(), idx // shape[1] if rows is None else rows, ws)
    return _take(np.broadcast_to(a, shape).ravel(), idx, ws)


def _van_driest_ii_adiabatic(rm, re, mu_e, taw, sqrt_rm=None, ws=FRESH):
    """van Driest II at the adiabatic wall T_w = T_aw = T_e (1 + r m) (closed form).

    There b = T_aw/T_w - 1 = 0 and a^2 = r m / (1 + r m), so A = a, B = 0 and
    asin A + asin B = asin(sqrt(r m / (1 + r m))) = atan(sqrt(r m)) (White 2006, section 7-8.3;
    the same function as :func:`hypergap.aero.friction._van_driest_ii`, one atan, no atan2).
    ``sqrt_rm``: sqrt(r m) if already known.
    """
    rm = np.asarray(rm, dtype=float)
    out = ws.empty(rm.shape)
    mark = ws.mark()
    f_c = np.arctan(np.sqrt(rm) if sqrt_rm is None else sqrt_rm, out=ws.empty(rm.shape))
    f_c *= f_c
    np.divide(rm, f_c, out=f_c)
    ln = np.multiply(re, 0.06, out=out)
    ratio = _sutherland(np.asarray(taw, dtype=float), ws)
    ln *= np.divide(mu_e, ratio, out=ratio)  # mu_e / mu(T_aw)
    ln /= f_c
    np.log(ln, out=ln)
    ln *= ln
    ln *= f_c
    ws.release(mark)
    return np.divide(0.455, ln, out=ln)


def friction_stress(mach, gamma, cp, flags, x, freestream_p, freestream_t, r_gas,
                    settings: ViscousSettings, *, out=None):
    """Wall shear stress over the dynamic pressure of ``mach``, tau_w / (rho u^2 / 2).

    Unchecked kernel (arrays already validated and broadcastable).

    Parameters
    ----------
    mach : numpy.ndarray, shape (m, 1) or (m, n)
        Mach number of the flow the panel sees (the freestream's, or local under rotation).
    gamma : float or numpy.ndarray, shape (m, 1)
        Ratio of specific heats.
    cp : numpy.ndarray, shape (m, n)
        Pressure coefficients on the dynamic pressure of ``mach``.
    flags : numpy.ndarray of int8, shape (m, n)
        :class:`PanelFlag` of each panel.
    x : numpy.ndarray, shape (m, n)
        Running lengths [m] (> 0).
    freestream_p, freestream_t : numpy.ndarray, shape (m, 1)
        Freestream static pressure [Pa] and temperature [K].
    r_gas : float
        Gas constant [J/(kg K)].
    settings : ViscousSettings
    out : numpy.ndarray, shape (m, n), optional
        Where to write the result (default: a new array).

    Returns
    -------
    numpy.ndarray, shape (m, n)
        tau_w / (rho u^2 / 2) = cf (p_e / p) (M_e / M)^2.

    Notes
    -----
    Radiative equilibrium: cf at the adiabatic wall T_aw sets the heat-transfer coefficient
    h = St rho_e u_e c_p; with u = T_w / T_aw and k = h / (eps sigma T_aw^3) the balance
    eps sigma T_w^4 = h (T_aw - T_w) reads u^4 + k u - k = 0, solved by Newton iterations from
    u0 = (k / (1 + k))^(1/4) -- an upper bound of the root (the residual there is
    k (u0 - k/(1+k)) >= 0), so the iterates on this convex, increasing residual fall
    monotonically to it; cf is then evaluated at T_w (one fixed-point pass on the weak cf(T_w)
    dependence; ``tests/aero/test_aero_viscous.py`` bounds its effect on the friction drag).

    The temporaries come from this thread's :mod:`hypergap.aero.scratch` pool (kept over the
    chunks of one evaluation, so no fresh pages per chunk).
    """
    with scratch_scope() as ws:
        mark = ws.mark()
        try:
            return _friction_stress(mach, gamma, cp, flags, x, freestream_p, freestream_t,
                                    r_gas, settings, ws, out)
        finally:
            ws.release(mark)


def _friction_stress(mach, gamma, cp, flags, x, freestream_p, freestream_t, r_gas, settings,
                     ws, out):
    # the live panels only, as flat arrays (vacuum/failed panels carry no friction)
    idx, rows, shape, pe, me2, te, m2, gam = _edge_state(mach, gamma, cp, flags, ws)
    n = idx.size
    te *= _gather(freestream_t, idx, shape, rows, ws)
    # rho_e u_e = (p_e / (R T_e)) M_e sqrt(gamma R T_e) = p_e sqrt(gamma / R) sqrt(M_e^2 / T_e)
    rho_u = np.divide(me2, te, out=ws.empty(n))
    np.sqrt(rho_u, out=rho_u)
    rho_u *= pe
    rho_u *= _gather(np.asarray(freestream_p) * np.sqrt(gamma / r_gas), idx, shape, rows, ws)
    mu_e = _sutherland(te, ws)
    re = np.multiply(rho_u, _gather(x, idx, shape, rows=None, ws=ws), out=ws.empty(n))
    re /= mu_e
    np.maximum(re, 1e-300, out=re)
    turbulent = re >= settings.transition_reynolds
    n_turb = int(np.count_nonzero(turbulent))
    if n_turb in (0, n):  # one regime: no gathering
        cf = _regime_cf(n_turb > 0, me2, re, te, mu_e, gam, rho_u, r_gas, settings)
    else:
        cf = ws.empty(n)
        for turb in (True, False):
            sub = np.flatnonzero(turbulent if turb else ~turbulent)
            mark = ws.mark()
            g_s = gam if np.ndim(gam) == 0 else _take(gam, sub, ws)
            cf[sub] = _regime_cf(turb, *(_take(v, sub, ws) for v in (me2, re, te, mu_e)), g_s,
                                 _take(rho_u, sub, ws), r_gas, settings)
            ws.release(mark)
    cf *= pe
    me2 /= m2
    cf *= me2
    if not np.isfinite(np.add.reduce(cf)):  # a NaN or inf anywhere (finite cf ~ 1e-3: no overflow)
        raise InputError("freestream", "skin friction is not finite on some panels "
                                       "(check the freestream state and running lengths)")
    tau = np.empty(shape) if out is None else out
    tau.fill(0.0)
    tau.reshape(-1)[idx] = cf
    return tau


def _regime_cf(turbulent: bool, me2, re, te, mu_e, gamma, rho_u, r_gas, settings):
    """cf of panels of one regime (flat arrays): the wall temperature, then the law at it.

    Arrays from this thread's scratch pool when one is open (:func:`friction_stress`)."""
    ws = current_pool()
    n = me2.size
    pr = settings.prandtl
    rm = np.multiply(me2, (TURBULENT_RECOVERY_FACTOR if turbulent else np.sqrt(pr)) * (
        0.5 * (gamma - 1.0)), out=ws.empty(n))
    if turbulent:
        sqrt_rm = np.sqrt(rm, out=ws.empty(n))

        def law(tw):
            return _turbulent_cf(rm, sqrt_rm, me2, re, te, mu_e, tw, ws)
    else:
        def law(tw):
            return _eckert_laminar(me2, re, te, tw, mu_e, ws)
    if settings.wall_mode is WallTemperatureMode.FIXED:
        tw = ws.empty(n)
        tw.fill(settings.wall_temperature)
        return law(tw)
    taw = np.add(rm, 1.0, out=ws.empty(n))
    taw *= te
    # k = h / (eps sigma T_aw^3), h = St rho_e u_e c_p, St = cf / (2 Pr^(2/3))
    hfac = (gamma * r_gas / (gamma - 1.0) / (2.0 * pr ** (2.0 / 3.0))) / (
        settings.emissivity * STEFAN_BOLTZMANN)
    es_taw3 = np.multiply(taw, taw, out=ws.empty(n))
    es_taw3 *= taw
    # first cf at the adiabatic wall; turbulent: closed-form van Driest II (b = 0)
    cf = (_van_driest_ii_adiabatic(rm, re, mu_e, taw, sqrt_rm, ws) if turbulent
          else _eckert_laminar(me2, re, te, taw, mu_e, ws))
    for _ in range(_CF_PASSES):
        cf *= rho_u
        cf *= hfac
        cf /= es_taw3  # k
        tw = radiative_wall_ratio(cf, ws)
        tw *= taw
        cf = law(tw)
    return cf


def _turbulent_cf(rm, sqrt_rm, me2, re, te, mu_e, tw, ws):
    """van Driest II cf at the wall temperature ``tw`` (flat arrays; see
    :func:`hypergap.aero.friction.van_driest_ii_transform`), laminar where relaminarized."""
    f_c = _van_driest_ii_fc(rm, sqrt_rm, np.divide(te, tw, out=ws.empty(te.shape)), ws)
    re_t = _sutherland(tw, ws)
    np.divide(mu_e, re_t, out=re_t)
    re_t *= re
    re_t /= f_c  # F_Re Re_x
    low = np.flatnonzero(re_t < MIN_TURBULENT_TRANSFORMED_RE)
    ln = np.maximum(re_t, MIN_TURBULENT_TRANSFORMED_RE, out=re_t)
    ln *= 0.06
    np.log(ln, out=ln)
    ln *= ln
    ln *= f_c
    cf = np.divide(0.455, ln, out=ln)
    if low.size:  # relaminarized panels only (rare): the laminar law on them alone
        cf[low] = _eckert_laminar(me2[low], re[low], te[low], tw[low], mu_e[low])
    return cf


@dataclass(frozen=True)
class FrictionGeometry:
    """Geometry terms of :func:`friction_coefficients` for fixed panels (set once per panel
    set): the moment arms r - r_ref (n, 3), [n, r x n] (n, 6) and A / S (n,)."""

    arm: np.ndarray
    normal_moment: np.ndarray
    area_ratio: np.ndarray

    @classmethod
    def of(cls, normals, areas, centroids, reference) -> FrictionGeometry:
        """The terms of panels (normals (n, 3), areas (n,), centroids (n, 3)) about the
        reference point."""
        r = np.asarray(centroids, dtype=float) - np.asarray(reference.moment_point)
        nm = np.ascontiguousarray(np.concatenate([normals, np.cross(r, normals)], axis=1))
        return cls(r, nm, np.asarray(areas) / reference.area)


def friction_coefficients(tau, normals, areas, centroids, dirs, reference, *,
                          geometry: FrictionGeometry | None = None, cosines=None) -> np.ndarray:
    """Friction force and moment coefficients [C_F, C_M] per condition, shape (m, 6).

    The friction force of a panel is tau A along its tangent flow direction
    t = (d - (d.n) n) / |d - (d.n) n| (none on panels normal to the flow); force and moment
    columns as in :func:`hypergap.aero.integration.load_weights` (moments about the reference point,
    body frame, divided by (b, c, b)).

    Parameters
    ----------
    tau : numpy.ndarray, shape (m, n)
        tau_w / q_inf of each panel.
    normals, centroids : numpy.ndarray, shape (n, 3) or (m, n, 3)
        Outward unit normals and centroids [m].
    areas : numpy.ndarray, shape (n,) or (m, n)
        Panel areas [m^2].
    dirs : numpy.ndarray, shape (m, 3) or (m, n, 3)
        Unit flow direction each panel sees.
    reference : Reference
    geometry : FrictionGeometry, optional
        The precomputed terms of fixed panels (``FrictionGeometry.of`` these panels).
    cosines : numpy.ndarray, shape (m, n), optional
        ``dirs @ normals.T`` if already computed (fixed panels; overwritten here).

    Notes
    -----
    With one direction d per condition, t_i |t_i| = d - (d.n_i) n_i and |t_i| =
    sqrt(1 - (d.n_i)^2), so with s_i = tau_i A_i / (S |t_i|) the sums are
    F = d sum s_i - sum s_i (d.n_i) n_i and M = (sum s_i r_i) x d - sum s_i (d.n_i) (r_i x n_i):
    products over the panels, no (m, n, 3) temporaries for fixed panels.
    """
    lengths = np.array([reference.lateral_length, reference.length, reference.lateral_length])
    if dirs.ndim == 2 and normals.ndim == 2 and np.ndim(centroids) == 2:
        geo = FrictionGeometry.of(normals, areas, centroids, reference) if geometry is None \
            else geometry
        dn = dirs @ normals.T if cosines is None else cosines  # (m, n)
        sc = _tangent_scale(tau, dn, geo.area_ratio)
        ssum = sc.sum(axis=1)
        sums = np.multiply(sc, dn, out=dn) @ geo.normal_moment  # sum s (d.n) [n, r x n]
        force = dirs * ssum[:, None] - sums[:, :3]
        mom = np.cross(sc @ geo.arm, dirs) - sums[:, 3:]
        return np.concatenate([force, mom / lengths], axis=-1)
    r = np.asarray(centroids) - np.asarray(reference.moment_point)
    a_s = np.asarray(areas) / reference.area
    if dirs.ndim == 2:  # per-condition geometry (moving panels), one direction per condition
        dn = np.einsum("mnk,mk->mn", normals, dirs)
        sc = _tangent_scale(tau, dn, a_s)
        sdn = np.multiply(sc, dn, out=dn)
        force = dirs * sc.sum(axis=1)[:, None] - np.einsum("mn,mnk->mk", sdn, normals)
        mom = np.cross(np.einsum("mn,mnk->mk", sc, r), dirs) - np.einsum(
            "mn,mnk->mk", sdn, np.cross(r, normals))
        return np.concatenate([force, mom / lengths], axis=-1)
    dn = np.sum(dirs * normals, axis=-1)
    tang = dirs - dn[..., None] * normals
    norm = np.linalg.norm(tang, axis=-1)
    ok = norm > 1e-12
    scale = np.where(ok, tau * a_s / np.where(ok, norm, 1.0), 0.0)
    f = tang * scale[..., None]
    mom = np.cross(r, f).sum(axis=1) / lengths
    return np.concatenate([f.sum(axis=1), mom], axis=-1)


def _tangent_scale(tau, dn, a_s):
    """tau A/S / |t| with |t| = sqrt(1 - (d.n)^2) (unit d, n), 0 where |t| <= 1e-12."""
    t = np.multiply(dn, dn)
    np.subtract(1.0, t, out=t)
    np.maximum(t, 0.0, out=t)
    np.sqrt(t, out=t)
    normal = np.flatnonzero(t <= 1e-12)
    if normal.size:
        t.reshape(-1)[normal] = 1.0
    sc = np.multiply(tau, a_s)
    sc /= t
    if normal.size:
        sc.reshape(-1)[normal] = 0.0
    return sc
