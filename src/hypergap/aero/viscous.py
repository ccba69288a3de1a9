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

from hypergap.aero.edge_state import edge_state, gather, take
from hypergap.aero.friction import (
    TURBULENT_RECOVERY_FACTOR,
    _eckert_laminar,
    _sutherland,
    _van_driest_ii_half_angle,
    sutherland_viscosity,
)
from hypergap.aero.scratch import FRESH, current_pool, scratch_scope
from hypergap.atmosphere import (
    GAS_CONSTANT_AIR,
    SUTHERLAND_BETA,
    SUTHERLAND_S,
    AtmosphereState,
    standard_atmosphere,
)
from hypergap.validation import InputError, as_enum, check_range

__all__ = [
    "Freestream",
    "STEFAN_BOLTZMANN",
    "ViscousSettings",
    "WallTemperatureMode",
    "friction_stress",
    "radiative_wall_ratio",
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
#: Largest share of live panels in the minority regime for which the majority regime's law is
#: evaluated on all of them in place (and the minority's overwritten): gathering the majority's
#: inputs and scattering its cf back costs more than evaluating its law on up to 20-30 % more
#: panels (measured on the two cases of benchmarks/bench_viscous.py: shares 0.15-0.3 alike).
_MINORITY_IN_PLACE = 0.2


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
    u - (u^4 + k u - k) / (4 u^3 + k) is evaluated as (u^4 + k/3) / (4/3 u^3 + k/3) (seven
    arithmetic passes a step).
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
    k3 = np.multiply(k, 1.0 / 3.0, out=ws.empty(k.shape))
    for _ in range(_NEWTON_STEPS):
        np.multiply(u, u, out=a)
        a *= u  # u^3
        np.multiply(a, u, out=b)
        b += k3  # u^4 + k/3
        a *= 4.0 / 3.0
        a += k3  # 4/3 u^3 + k/3
        np.divide(b, a, out=u)
    ws.release(mark)
    return u


def _van_driest_ii_adiabatic(rm, re, mu_e, taw, sqrt_rm=None, ws=FRESH, *, g=None):
    """van Driest II at the adiabatic wall T_w = T_aw = T_e (1 + r m) (closed form).

    There b = T_aw/T_w - 1 = 0 and a^2 = r m / (1 + r m), so A = a, B = 0 and
    asin A + asin B = asin(sqrt(r m / (1 + r m))) = atan(sqrt(r m)) (White 2006, section 7-8.3;
    the same function as :func:`hypergap.aero.friction._van_driest_ii`, one atan, no atan2).
    ``sqrt_rm``: sqrt(r m) if already known; ``g``: :func:`_reynolds_factor` of ``re, mu_e``.
    """
    rm = np.asarray(rm, dtype=float)
    out = ws.empty(rm.shape)
    mark = ws.mark()
    g = _reynolds_factor(re, mu_e, ws) if g is None else g
    inv_fc = np.arctan(np.sqrt(rm) if sqrt_rm is None else sqrt_rm, out=ws.empty(rm.shape))
    inv_fc *= inv_fc
    inv_fc /= rm  # 1 / F_c
    ln = _transformed_reynolds(g, inv_fc, np.asarray(taw, dtype=float), ws)
    np.log(ln, out=ln)
    ln *= ln
    np.divide(inv_fc, ln, out=out)
    out *= 0.455
    ws.release(mark)
    return out


def _reynolds_factor(re, mu_e, ws):
    """g = 0.06 Re_x mu_e / beta_S (flat arrays; result from ``ws``): with Sutherland's law
    mu = beta_S T^1.5 / (T + S), 0.06 F_Re Re_x = g (T_w + S) / (F_c T_w^1.5)."""
    g = np.multiply(re, mu_e, out=ws.empty(np.shape(re)))
    g *= 0.06 / SUTHERLAND_BETA
    return g


def _transformed_reynolds(g, inv_fc, t, ws):
    """0.06 F_Re Re_x = g (1/F_c) (t + S) / t^1.5 at the wall temperature ``t``: the argument
    of the incompressible law's logarithm, with F_Re = mu_e / mu(t) by Sutherland's law
    (US Standard Atmosphere 1976, Eq. 51) written out (``g`` from :func:`_reynolds_factor`)."""
    out = np.add(t, SUTHERLAND_S, out=ws.empty(t.shape))
    out *= inv_fc
    out *= g
    mark = ws.mark()
    t15 = np.sqrt(t, out=ws.empty(t.shape))
    t15 *= t
    out /= t15
    ws.release(mark)
    return out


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
    idx, rows, shape, pe, me2, te, m2, gam = edge_state(mach, gamma, cp, flags, ws)
    n = idx.size
    te *= gather(freestream_t, idx, shape, rows, ws)
    # rho_e u_e = (p_e / (R T_e)) M_e sqrt(gamma R T_e) = p_e sqrt(gamma / R) sqrt(M_e^2 / T_e)
    rho_u = np.divide(me2, te, out=ws.empty(n))
    np.sqrt(rho_u, out=rho_u)
    rho_u *= pe
    rho_u *= gather(np.asarray(freestream_p) * np.sqrt(gamma / r_gas), idx, shape, rows, ws)
    mu_e = _sutherland(te, ws)
    re = np.multiply(rho_u, gather(x, idx, shape, rows=None, ws=ws), out=ws.empty(n))
    re /= mu_e
    np.maximum(re, 1e-300, out=re)
    turbulent = re >= settings.transition_reynolds
    n_turb = int(np.count_nonzero(turbulent))
    if min(n_turb, n - n_turb) <= _MINORITY_IN_PLACE * n:
        # one regime (nearly) everywhere: its law on all the panels in place (no gathering),
        # then the few others' law on them alone, overwriting
        major = n_turb >= n - n_turb
        cf = _regime_cf(major, me2, re, te, mu_e, gam, rho_u, r_gas, settings)
        regimes = (not major,) if 0 < n_turb < n else ()
    else:
        cf = ws.empty(n)
        regimes = (True, False)
    for turb in regimes:
        sub = np.flatnonzero(turbulent if turb else ~turbulent)
        mark = ws.mark()
        g_s = gam if np.ndim(gam) == 0 else take(gam, sub, ws)
        cf[sub] = _regime_cf(turb, *(take(v, sub, ws) for v in (me2, re, te, mu_e)), g_s,
                             take(rho_u, sub, ws), r_gas, settings)
        ws.release(mark)
    cf *= pe
    me2 /= m2
    cf *= me2
    if not np.isfinite(np.add.reduce(cf)):  # a NaN or inf anywhere (finite cf ~ 1e-3: no overflow)
        raise InputError("freestream", "skin friction is not finite on some panels "
                                       "(check the freestream state and running lengths)")
    tau = np.empty(shape) if out is None else out
    if n < tau.size:  # no friction on the panels left out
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
        g = _reynolds_factor(re, mu_e, ws)  # shared by the adiabatic and the wall pass

        def law(tw):
            return _turbulent_cf(rm, sqrt_rm, me2, re, te, mu_e, tw, ws, g,
                                 settings.transition_reynolds)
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
    cf = (_van_driest_ii_adiabatic(rm, re, mu_e, taw, sqrt_rm, ws, g=g) if turbulent
          else _eckert_laminar(me2, re, te, taw, mu_e, ws))
    for _ in range(_CF_PASSES):
        cf *= rho_u
        cf *= hfac
        cf /= es_taw3  # k
        tw = radiative_wall_ratio(cf, ws)
        tw *= taw
        cf = law(tw)
    return cf


def _turbulent_cf(rm, sqrt_rm, me2, re, te, mu_e, tw, ws, g=None, re_tr=0.0):
    """van Driest II cf at the wall temperature ``tw`` (flat arrays; see
    :func:`hypergap.aero.friction.van_driest_ii_transform`), laminar where relaminarized.

    cf = 0.455 / (F_c ln^2(0.06 F_Re Re_x)) with 1/F_c = 4 atan^2(h) / (r m),
    h = :func:`~hypergap.aero.friction._van_driest_ii_half_angle`; ``g``:
    :func:`_reynolds_factor` of ``re, mu_e`` if already known.  Panels below ``re_tr`` (the
    transition Reynolds number: laminar ones the caller overwrites) are not relaminarized."""
    out = ws.empty(te.shape)
    mark = ws.mark()
    g = _reynolds_factor(re, mu_e, ws) if g is None else g
    q = np.divide(te, tw, out=ws.empty(te.shape))
    inv_fc = _van_driest_ii_half_angle(sqrt_rm, q, ws)
    inv_fc *= inv_fc
    inv_fc /= rm  # 1 / (4 F_c)
    ln = _transformed_reynolds(g, inv_fc, tw, ws)
    ln *= 4.0  # 0.06 F_Re Re_x
    low = np.flatnonzero(ln < 0.06 * MIN_TURBULENT_TRANSFORMED_RE)
    np.maximum(ln, 0.06 * MIN_TURBULENT_TRANSFORMED_RE, out=ln)
    np.log(ln, out=ln)
    ln *= ln
    np.divide(inv_fc, ln, out=out)
    out *= 4.0 * 0.455
    ws.release(mark)
    if low.size:
        low = low[re[low] >= re_tr]
    if low.size:  # relaminarized panels only (rare): the laminar law on them alone
        out[low] = _eckert_laminar(me2[low], re[low], te[low], tw[low], mu_e[low])
    return out
