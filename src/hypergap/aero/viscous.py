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
    sutherland_viscosity,
    van_driest_ii_transform,
)
from hypergap.aero.pressure import PanelFlag
from hypergap.atmosphere import GAS_CONSTANT_AIR, AtmosphereState, standard_atmosphere
from hypergap.validation import InputError, as_enum, check_range

__all__ = [
    "Freestream",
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


def running_lengths(vertices, faces, components, centroids, directions, subset=None
                    ) -> np.ndarray:
    """Distance along the flow from each face's component leading point to its centroid [m].

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n_v, 3)
        Mesh vertices [m].
    faces : numpy.ndarray of int, shape (n_f, 3)
        Vertex indices of all faces (every face of a component sets its leading point).
    components : numpy.ndarray of int, shape (n_f,)
        Component label of each face (non-negative integers).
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
    labels, comp = np.unique(np.asarray(components, dtype=np.int64), return_inverse=True)
    k = labels.size
    # (component, vertex) pairs: a vertex on the seam of a joined surface belongs to the faces
    # of both parts, and each part's leading point must see it (a vertex -> label map would
    # give it to one part only, and the other part's faces at the seam could then lie upstream
    # of their own "leading point", with x < 0)
    pairs = np.unique(np.repeat(comp, 3) * vertices.shape[0] + np.asarray(faces).ravel())
    pcomp, pvert = np.divmod(pairs, vertices.shape[0])
    starts = np.searchsorted(pcomp, np.arange(k))
    proj = directions @ vertices[pvert].T  # (m, n_pairs), grouped by component
    lead = np.minimum.reduceat(proj, starts, axis=1)  # (m, k)
    c = np.asarray(centroids)
    pc = directions @ c.T if c.ndim == 2 else np.einsum("mnk,mk->mn", c, directions)
    sub = comp if subset is None else comp[np.asarray(subset)]
    return pc - lead[:, sub]


def radiative_wall_ratio(k):
    """Root u in (0, 1) of u^4 + k u - k = 0: the radiative-equilibrium T_w / T_aw.

    eps sigma T_w^4 = h (T_aw - T_w) with u = T_w / T_aw and k = h / (eps sigma T_aw^3) >= 0.
    Newton iterations (:data:`_NEWTON_STEPS`) from u0 = max((k/(1+k))^(1/4), 1e-3), an upper
    bound of the root (the residual there is k (u0 - k/(1+k)) >= 0; the residual is convex and
    increasing in u, so the iterates fall monotonically to the root).
    """
    u = np.maximum(np.sqrt(np.sqrt(k / (1.0 + k))), 1e-3)
    for _ in range(_NEWTON_STEPS):
        u3 = u * u * u
        u = u - (u3 * u + k * (u - 1.0)) / (4.0 * u3 + k)
    return u


def _edge_state(mach, gamma, cp, flags):
    """Edge state of the live panels (see the module docstring, step 1).

    Returns the flat indices ``idx`` of the live panels (p_e > 0, not vacuum or failed) in
    the broadcast shape ``shape`` of the inputs, their condition rows ``idx // n`` (2-D shapes;
    else None), and on them p_e/p_inf, M_e^2, T_e/T_inf, the freestream M^2 and gamma.

    T_e from the panel's own process, without iteration: behind an attached oblique shock the
    static-temperature jump of its normal Mach component (NACA Report 1135, Eq. 94, a rational
    function); on expansion/parallel/shadowed panels isentropic from the freestream,
    (p_e/p_inf)^((gamma-1)/gamma); on Newtonian panels isentropic from the normal-shock total
    pressure, T_0 (p_e/p_0')^((gamma-1)/gamma).  M_e^2 = 2/(gamma-1) (T_0/T_e - 1).  Each law is
    evaluated on its own panels only.
    """
    pe_full = 1.0 + (0.5 * gamma) * (mach * mach) * cp
    shape = pe_full.shape
    live = (pe_full > 0.0) & (flags != PanelFlag.VACUUM) & (flags != PanelFlag.FAILED)
    idx = np.flatnonzero(live)
    pe = pe_full.ravel().take(idx)
    f = np.broadcast_to(flags, shape).ravel().take(idx)
    rows = idx // shape[1] if len(shape) == 2 else None
    m2 = _gather(mach, idx, shape, rows) ** 2
    g = _gather(gamma, idx, shape, rows)
    gm1 = g - 1.0
    t0 = 1.0 + 0.5 * gm1 * m2  # T0 / T_inf
    te = np.empty(idx.size)
    shock = f == PanelFlag.WINDWARD_SHOCK
    newt = (f == PanelFlag.DETACHED_NEWTONIAN) | (f == PanelFlag.WINDWARD_NEWTONIAN)
    iso = ~(shock | newt)

    def sel(v, mask):
        return v if np.ndim(v) == 0 else v[mask]

    if np.any(iso):
        gi = sel(g, iso)
        te[iso] = pe[iso] ** ((gi - 1.0) / gi)
    if np.any(newt):
        # total pressure behind the normal shock over p_inf (NACA Report 1135, Eq. 99)
        gn, mn, t0n = sel(g, newt), m2[newt], t0[newt]
        p0n = ((gn + 1.0) * mn / ((gn - 1.0) * mn + 2.0)) ** (gn / (gn - 1.0)) * (
            (gn + 1.0) / (2.0 * gn * mn - (gn - 1.0))) ** (1.0 / (gn - 1.0)) * t0n ** (
            gn / (gn - 1.0))
        te[newt] = (pe[newt] / p0n) ** ((gn - 1.0) / gn) * t0n
    if np.any(shock):
        gs, ms = sel(g, shock), m2[shock]
        mn2 = np.maximum(ms * ((0.25 * (gs + 1.0)) * cp.ravel().take(idx[shock])) + 1.0, 1.0)
        te[shock] = (2.0 * gs * mn2 - (gs - 1.0)) * ((gs - 1.0) * mn2 + 2.0) / (
            (gs + 1.0) ** 2 * mn2)  # M^2 sin^2(beta) -> T2/T1
    me2 = np.maximum((2.0 / gm1) * (t0 / te - 1.0), 1e-12)
    return idx, rows, shape, pe, me2, te, m2, g


def _gather(a, idx, shape, rows=None):
    """Entries ``idx`` of ``a`` broadcast to ``shape`` (flat), without materializing
    per-condition arrays of shape (m, 1) (``rows``: ``idx // shape[1]`` if already known);
    scalars pass through."""
    a = np.asarray(a)
    if a.ndim == 0:
        return a
    if a.shape == shape:
        return a.ravel().take(idx)
    if len(shape) == 2 and a.shape == (shape[0], 1):
        return a.ravel().take(idx // shape[1] if rows is None else rows)
    return np.broadcast_to(a, shape).ravel().take(idx)


def _van_driest_ii_adiabatic(rm, re, mu_e, taw):
    """van Driest II at the adiabatic wall T_w = T_aw = T_e (1 + r m) (closed form).

    There b = T_aw/T_w - 1 = 0 and a^2 = r m / (1 + r m), so A = a, B = 0 and
    asin A + asin B = asin(sqrt(r m / (1 + r m))) = atan(sqrt(r m)) (White 2006, section 7-8.3;
    the same function as :func:`hypergap.aero.friction._van_driest_ii`, one atan, no atan2).
    """
    s = np.arctan(np.sqrt(rm))
    f_c = rm / (s * s)
    ln = np.log((0.06 * re) * (mu_e / sutherland_viscosity(taw)) / f_c)
    return 0.455 / (ln * ln * f_c)


def friction_stress(mach, gamma, cp, flags, x, freestream_p, freestream_t, r_gas,
                    settings: ViscousSettings):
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
    """
    # the live panels only, as flat arrays (vacuum/failed panels carry no friction)
    idx, rows, shape, pe_c, me2_c, te_r, m2, gam = _edge_state(mach, gamma, cp, flags)
    te = te_r * _gather(freestream_t, idx, shape, rows)
    rho_u = (pe_c * _gather(freestream_p, idx, shape, rows) / (r_gas * te)) * np.sqrt(
        me2_c * gam * r_gas * te)  # rho_e u_e
    mu_e = sutherland_viscosity(te)
    re = np.maximum(rho_u * _gather(x, idx, shape) / mu_e, 1e-300)
    turbulent = re >= settings.transition_reynolds
    cf = np.empty(idx.size)
    for turb in (True, False):
        sub = np.flatnonzero(turbulent if turb else ~turbulent)
        if sub.size:
            g_s = gam if np.ndim(gam) == 0 else gam.take(sub)
            cf[sub] = _regime_cf(turb, me2_c.take(sub), re.take(sub), te.take(sub),
                                 mu_e.take(sub), g_s, rho_u.take(sub), r_gas, settings)
    tau_c = cf * pe_c * (me2_c / m2)
    if not np.all(np.isfinite(tau_c)):
        raise InputError("freestream", "skin friction is not finite on some panels "
                                       "(check the freestream state and running lengths)")
    tau = np.zeros(int(np.prod(shape)))
    tau[idx] = tau_c
    return tau.reshape(shape)


def _regime_cf(turbulent: bool, me2, re, te, mu_e, gamma, rho_u, r_gas, settings):
    """cf of panels of one regime (flat arrays): the wall temperature, then the law at it."""
    me = np.sqrt(me2)
    if turbulent:
        def law(tw):
            f_c, re_t = van_driest_ii_transform(me, re, te, tw, gamma, mu_e)
            ln = np.log(0.06 * np.maximum(re_t, MIN_TURBULENT_TRANSFORMED_RE))
            cf = 0.455 / (ln * ln * f_c)
            low = np.flatnonzero(re_t < MIN_TURBULENT_TRANSFORMED_RE)
            if low.size:  # relaminarized panels only (rare): the laminar law on them alone
                cf[low] = _eckert_laminar(me[low], re[low], te[low],
                                          np.broadcast_to(tw, te.shape)[low], mu_e[low])
            return cf
    else:
        def law(tw):
            return _eckert_laminar(me, re, te, tw, mu_e)
    if settings.wall_mode is WallTemperatureMode.FIXED:
        return law(np.full_like(te, settings.wall_temperature))
    pr = settings.prandtl
    rm = (TURBULENT_RECOVERY_FACTOR if turbulent else np.sqrt(pr)) * (0.5 * (gamma - 1.0)) * me2
    taw = te * (1.0 + rm)
    es_taw3 = (settings.emissivity * STEFAN_BOLTZMANN) * taw * taw * taw
    hfac = rho_u * (gamma * r_gas / (gamma - 1.0) / (2.0 * pr ** (2.0 / 3.0)))
    # first cf at the adiabatic wall; turbulent: closed-form van Driest II (b = 0)
    cf0 = (_van_driest_ii_adiabatic(rm, re, mu_e, taw) if turbulent
           else _eckert_laminar(me, re, te, taw, mu_e))
    tw = radiative_wall_ratio(cf0 * hfac / es_taw3) * taw
    for _ in range(_CF_PASSES - 1):
        tw = radiative_wall_ratio(law(tw) * hfac / es_taw3) * taw
    return law(tw)


def friction_coefficients(tau, normals, areas, centroids, dirs, reference) -> np.ndarray:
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
    """
    lengths = np.array([reference.lateral_length, reference.length, reference.lateral_length])
    r = np.asarray(centroids) - np.asarray(reference.moment_point)
    if dirs.ndim == 2 and normals.ndim == 2 and r.ndim == 2:
        # fixed panels, one direction per condition: t_i |t_i| = d - (d.n_i) n_i, so the sums
        # are matrix products (no (m, n, 3) temporaries)
        dn = dirs @ normals.T  # (m, n)
        norm = np.sqrt(np.maximum(1.0 - dn * dn, 0.0))
        ok = norm > 1e-12
        sc = np.where(ok, tau * (areas / reference.area) / np.where(ok, norm, 1.0), 0.0)
        ssum = sc.sum(axis=1)
        sdn = sc * dn
        force = dirs * ssum[:, None] - sdn @ normals
        mom = np.cross(sc @ r, dirs) - sdn @ np.cross(r, normals)
        return np.concatenate([force, mom / lengths], axis=-1)
    d = dirs[:, None, :] if dirs.ndim == 2 else dirs
    dn = np.sum(d * normals, axis=-1)
    tang = d - dn[..., None] * normals
    norm = np.linalg.norm(tang, axis=-1)
    ok = norm > 1e-12
    scale = np.where(ok, tau * areas / (reference.area * np.where(ok, norm, 1.0)), 0.0)
    f = tang * scale[..., None]
    mom = np.cross(r, f).sum(axis=1) / lengths
    return np.concatenate([f.sum(axis=1), mom], axis=-1)
