"""Velocity-driven ascent plan (Liu et al. 2023, section 4.1): time history and trim schedule.

See docs/guidance.md for the derivation.  In short, along a constant-q phase h = h(V) with
dh/dV = -2 rho / (V drho/dh) and sin(gamma) = (1/V)(dh/dV) a_c (paper Eq. 28); the energy
balance V' = (T cos alpha - D)/m - g sin(gamma) with that gamma gives the largest acceleration
the engine allows (paper Eq. 30)::

    a_cmax = [(T cos alpha - D)/m] / (1 + (g/V) dh/dV)
           = [(T cos alpha - D)/m] / (1 - 2 rho g / (V^2 drho/dh)),

with T, alpha from the trim at phi = phi_max.  Along a constant-Mach phase V = M a(h), so
a_c = M (da/dh) V sin(gamma) (paper Eq. 31) and the same balance bounds the climb angle:
sin(gamma) <= [(T cos alpha - D)/m] / (g + M V da/dh).  The planner flies ``thrust_margin``
times these limits with the smooth time law of :mod:`hypergap.guidance.time_law` (path speed,
flight-path angle and its rate all zero at the junctions, the paper's continuity relations
Eqs. 32-33), trims every sample with its path rates (:func:`hypergap.dynamics.trim_sequence`:
V' = a_c, q = gamma'_c, alpha' = q' = 0, the quasi-steady trim of paper Eq. 33) and refuses
the plan, naming the Mach number and the shortfall, where the trim needs phi > phi_max, where
gamma' leaves its limits, or where there is no excess thrust at all.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.atmosphere import geopotential_altitude, standard_atmosphere
from hypergap.dynamics.envelope import trim_sequence
from hypergap.dynamics.trim import TOLERANCE, TrimBounds, TrimSolution, trim
from hypergap.guidance.dynamic_pressure import (
    altitude_for_density,
    altitude_for_dynamic_pressure,
    density_gradient,
    dynamic_pressure,
    speed_of_sound_gradient,
)
from hypergap.guidance.phases import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    Phase,
    default_phases,
)
from hypergap.guidance.time_law import time_law
from hypergap.validation import InputError, StageFailure, check_range

__all__ = ["AscentInfeasible", "AscentPlan", "PhaseSummary", "plan_ascent"]

_MAX_RETRIES = 8


class AscentInfeasible(StageFailure):
    """The requested ascent cannot be flown by the vehicle.

    A :class:`~hypergap.validation.StageFailure`, not an ``InputError``: the phases are valid,
    the vehicle just cannot fly them (too little thrust, no trim along the way).

    Attributes
    ----------
    reason : str
        What fails (the message).
    mach : float or None
        Mach number where it fails first.
    shortfall : float or None
        How much is missing, in ``shortfall_unit``.
    shortfall_unit : str
        Unit of the shortfall (``"N"`` of thrust, ``"-"`` of equivalence ratio, ``"rad/s"``).
    """

    def __init__(self, reason: str, *, mach: float | None = None,
                 shortfall: float | None = None, shortfall_unit: str = "",
                 field: str = "phases") -> None:
        super().__init__(reason, field=field)
        self.mach = mach
        self.shortfall = shortfall
        self.shortfall_unit = shortfall_unit


@dataclass(frozen=True)
class PhaseSummary:
    """Start and end of one phase (the analogue of the paper's Table 3).

    Altitudes are geometric [m] with the geopotential ones [m'] alongside (the paper's Table 3
    quotes geopotential altitudes).
    """

    name: str
    t_start: float
    t_end: float
    altitude_start: float
    altitude_end: float
    altitude_start_geopotential: float
    altitude_end_geopotential: float
    mach_start: float
    mach_end: float
    velocity_start: float
    velocity_end: float
    q_start: float
    q_end: float


@dataclass(frozen=True, eq=False)
class AscentPlan:
    """A planned ascent: commanded trajectory and trim schedule (arrays over time samples).

    Attributes
    ----------
    t : numpy.ndarray
        Time [s], strictly increasing from 0.
    velocity, altitude, altitude_geopotential : numpy.ndarray
        V [m/s], geometric h [m], geopotential H [m'].
    mach, dynamic_pressure : numpy.ndarray
        Mach [-] and q [Pa].
    flight_path_angle, flight_path_angle_rate : numpy.ndarray
        gamma [rad], gamma' [rad/s].
    acceleration : numpy.ndarray
        a_c = V' [m/s^2].
    alpha, delta_e, phi, theta, pitch_rate : numpy.ndarray
        Trim angle of attack [rad], elevon [rad], equivalence ratio [-], pitch angle [rad],
        pitch rate q = gamma' [rad/s].
    phase_index : numpy.ndarray
        Index into ``phases`` of each sample.
    phases : tuple
        The phases flown.
    summary : tuple of PhaseSummary
        Start/end states per phase (Table 3 analogue).
    phi_max, thrust_margin : float
        Limits used.
    gamma_rate_limits : tuple of float
        (min, max) gamma' [rad/s].
    """

    t: np.ndarray
    velocity: np.ndarray
    altitude: np.ndarray
    altitude_geopotential: np.ndarray
    mach: np.ndarray
    dynamic_pressure: np.ndarray
    flight_path_angle: np.ndarray
    flight_path_angle_rate: np.ndarray
    acceleration: np.ndarray
    alpha: np.ndarray
    delta_e: np.ndarray
    phi: np.ndarray
    theta: np.ndarray
    pitch_rate: np.ndarray
    phase_index: np.ndarray
    phases: tuple
    summary: tuple
    phi_max: float
    thrust_margin: float
    gamma_rate_limits: tuple[float, float]

    @property
    def duration(self) -> float:
        """Total time [s]."""
        return float(self.t[-1])

    @property
    def max_phi(self) -> float:
        """Largest trim equivalence ratio along the plan [-] (checked <= phi_max)."""
        return float(np.max(self.phi))

    @property
    def gamma_rate_range(self) -> tuple[float, float]:
        """(min, max) planned gamma' [rad/s] (checked inside ``gamma_rate_limits``)."""
        return float(np.min(self.flight_path_angle_rate)), \
            float(np.max(self.flight_path_angle_rate))

    @property
    def states(self) -> np.ndarray:
        """Reference flight-model states [h, V, alpha, theta, q], shape (N, 5)."""
        return np.stack([self.altitude, self.velocity, self.alpha, self.theta,
                         self.pitch_rate], axis=-1)

    @property
    def inputs(self) -> np.ndarray:
        """Trim inputs [delta_e, phi], shape (N, 2)."""
        return np.stack([self.delta_e, self.phi], axis=-1)

    def _interp(self, t, arrays):
        tt = np.asarray(t, dtype=float)
        return np.stack([np.interp(tt, self.t, a) for a in arrays], axis=-1)

    def state_at(self, t) -> np.ndarray:
        """Reference state [h, V, alpha, theta, q] at time(s) t (linear interpolation)."""
        return self._interp(t, (self.altitude, self.velocity, self.alpha, self.theta,
                                self.pitch_rate))

    def input_at(self, t) -> np.ndarray:
        """Trim input [delta_e, phi] at time(s) t."""
        return self._interp(t, (self.delta_e, self.phi))

    def reference_at(self, t) -> np.ndarray:
        """Commanded [V, h] at time(s) t."""
        return self._interp(t, (self.velocity, self.altitude))

    def acceleration_profile(self, phase: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(V [m/s], a_c [m/s^2]) along one phase: the acceleration profile a(V)."""
        sel = self.phase_index == phase
        return self.velocity[sel], self.acceleration[sel]


@dataclass(frozen=True)
class _Segment:
    t: np.ndarray
    v: np.ndarray
    h: np.ndarray
    gamma: np.ndarray
    acc: np.ndarray


def _speed_of_sound(h):
    return np.asarray(standard_atmosphere(h).speed_of_sound, dtype=float)


def _retry_ramps(build, t_up, t_dn, cfg):
    """Build a segment, lengthening the ramps until gamma' stays inside its limits."""
    lo, hi = cfg["limits"]
    for _ in range(_MAX_RETRIES):
        seg = build(t_up, t_dn)
        gdot = np.gradient(seg.gamma, seg.t, edge_order=2)
        normal = np.max(np.abs(seg.v * gdot))
        if gdot.max() <= hi and gdot.min() >= lo and normal <= cfg["normal"]:
            return seg, gdot
        t_up *= 1.25
        t_dn *= 1.25
    worst = int(np.argmax(np.maximum(gdot - hi, lo - gdot)))
    raise AscentInfeasible(
        f"flight-path-angle rate {gdot[worst]:.4g} rad/s leaves [{lo}, {hi}] rad/s (or the "
        f"normal-acceleration limit) at V = {seg.v[worst]:.1f} m/s even with lengthened ramps",
        shortfall=float(max(gdot[worst] - hi, lo - gdot[worst])), shortfall_unit="rad/s")


def _no_thrust(mach, excess, where, model):
    bad = excess <= 0.0
    i = int(np.argmax(bad))
    if i > 0:  # interpolate the zero crossing
        m_c = float(np.interp(0.0, [excess[i], excess[i - 1]], [mach[i], mach[i - 1]]))
    else:
        m_c = float(mach[0])
    short = float(-np.min(excess) * model.vehicle.mass)
    raise AscentInfeasible(
        f"not enough thrust at Mach {m_c:.2f} ({where}): the excess thrust T cos(alpha) - D at "
        f"phi = phi_max falls {short / 1e3:.3g} kN short of the climb",
        mach=m_c, shortfall=short, shortfall_unit="N")


def _check_domain(model, mach, h, where: str) -> None:
    """Refuse a path that leaves the coefficient model's Mach/altitude domain."""
    check = getattr(model, "check_condition", None)
    if check is None:
        return
    ok = np.asarray(check(mach, h), dtype=bool)
    if not np.all(ok):
        i = int(np.argmin(ok))
        dom = getattr(model, "domain", {})
        raise InputError("phases", f"the {where} leaves the model's domain at Mach "
                         f"{float(np.ravel(mach)[i]):.3f}, h = {float(np.ravel(h)[i]):.0f} m "
                         f"(Mach {dom.get('mach')}, altitude {dom.get('altitude')} m)")


def _start_guess(model, v: float, h: float) -> tuple[float, float, float]:
    """(alpha, delta_e, phi) of the level trim at the ascent start, as the Newton start."""
    try:
        tp = trim(model, float(v), float(h))
    except InputError:
        tp = None
    if tp is not None and tp.ok:
        return float(tp.alpha), float(tp.delta_e), float(tp.phi)
    return 0.03, 0.0, 0.5


def _trim_bounds(model) -> TrimBounds:
    """Trim box of the plan: alpha and delta_e from the model's domain, phi over the whole
    domain (not capped at 1), so that a plan needing phi > phi_max is refused as such."""
    dom = model.bounds("phi")
    return TrimBounds(phi=tuple(dom) if dom is not None else (0.0, 3.0))


def _thrust_limited_trim(model, v, h, cfg) -> TrimSolution:
    """Level trim of alpha' = q' = 0 at phi = phi_max; its excess specific force
    (T cos alpha - D)/m bounds the acceleration and climb (paper Eqs. 30-31)."""
    return trim_sequence(model, v, h, 0.0, phi=cfg["phi_max"], bounds=cfg["bounds"],
                         guess=cfg["guess"])


def _converged(tr: TrimSolution) -> np.ndarray:
    """Points whose imposed residuals vanish (a bound may be active; the domain was checked)."""
    return tr.scaled_residual <= TOLERANCE


def _constant_q(model, phase, q, v0, v1, cfg) -> tuple[_Segment, np.ndarray]:
    g = model.g
    vg = np.linspace(v0, v1, cfg["grid"])
    hg = altitude_for_density(2.0 * q / vg**2)
    rho = np.asarray(standard_atmosphere(hg).density)
    slope = -2.0 * rho / (vg * density_gradient(hg))  # dh/dV [s]
    mach = vg / _speed_of_sound(hg)
    _check_domain(model, mach, hg, f"constant-q phase (q = {q / 1e3:.4g} kPa)")
    cfg.setdefault("guess", _start_guess(model, v0, hg[0]))
    tr = _thrust_limited_trim(model, vg, hg, cfg)
    if not np.all(_converged(tr)):
        i = int(np.argmin(_converged(tr)))
        raise AscentInfeasible(f"no trim at phi = phi_max at Mach {mach[i]:.2f} "
                               f"(constant q = {q / 1e3:.4g} kPa)", mach=float(mach[i]))
    if np.any(tr.excess_acceleration <= 0.0):
        _no_thrust(mach, tr.excess_acceleration, f"constant q = {q / 1e3:.4g} kPa", model)
    a_max = tr.excess_acceleration / (1.0 + g * slope / vg)
    plat = cfg["margin"] * a_max
    if phase.acceleration is not None:
        plat = np.minimum(plat, phase.acceleration)

    def plateau(v):
        return np.interp(v, vg, plat)

    c = np.max(slope / vg * plat)

    def build(t_up, t_dn):
        law = time_law(v0, v1, plateau, t_up, t_dn, cfg["dt"])
        h = altitude_for_density(2.0 * q / law.s**2)
        rho_s = np.asarray(standard_atmosphere(h).density)
        sl = -2.0 * rho_s / (law.s * density_gradient(h))
        gam = np.arcsin(np.clip(sl * law.sdot / law.s, -1.0, 1.0))
        return _Segment(t=law.t, v=law.s, h=h, gamma=gam, acc=law.sdot)

    t_up, t_dn = _ramp_times(c, v1, cfg)
    return _retry_ramps(build, t_up, t_dn, cfg)


def _ramp_times(c, v_max, cfg):
    """Ramp durations so that the peak gamma' = (pi / 2) gamma_plateau / T stays inside
    ``ramp_fraction`` of the gamma' limits and of the normal-acceleration limit V |gamma'|."""
    lo, hi = cfg["limits"]
    f = cfg["ramp_fraction"]
    rate = cfg["normal"] / v_max
    return (0.5 * np.pi * c / (f * min(hi, rate)), 0.5 * np.pi * c / (f * min(abs(lo), rate)))


def _constant_mach(model, phase, h0, h1, cfg) -> tuple[_Segment, np.ndarray]:
    g, mach = model.g, phase.mach
    hg = np.linspace(h0, h1, cfg["grid"])
    vg = mach * _speed_of_sound(hg)
    dadh = speed_of_sound_gradient(hg)
    _check_domain(model, np.full_like(hg, mach), hg, "constant-Mach climb")
    cfg.setdefault("guess", _start_guess(model, vg[0], h0))
    tr = _thrust_limited_trim(model, vg, hg, cfg)
    if not np.all(_converged(tr)):
        raise AscentInfeasible(f"no trim at phi = phi_max at Mach {mach:.2f} "
                               f"(constant-Mach climb)", mach=mach)
    if np.any(tr.excess_acceleration <= 0.0):
        _no_thrust(np.full_like(hg, mach), tr.excess_acceleration, "constant-Mach climb",
                   model)
    sin_thr = tr.excess_acceleration / (g + mach * vg * dadh)
    plat = vg * np.minimum(cfg["margin"] * sin_thr, np.sin(phase.max_flight_path_angle))

    def plateau(h):
        return np.interp(h, hg, plat)

    def build(t_up, t_dn):
        law = time_law(h0, h1, plateau, t_up, t_dn, cfg["dt"])
        v = mach * _speed_of_sound(law.s)
        gam = np.arcsin(np.clip(law.sdot / v, -1.0, 1.0))
        acc = mach * speed_of_sound_gradient(law.s) * law.sdot
        return _Segment(t=law.t, v=v, h=law.s, gamma=gam, acc=acc)

    t_up, t_dn = _ramp_times(np.max(plat / vg), float(vg.max()), cfg)
    return _retry_ramps(build, t_up, t_dn, cfg)


def _cruise(model, phase, v, h, cfg) -> tuple[_Segment, np.ndarray]:
    _check_domain(model, v / _speed_of_sound(h), h, "cruise")
    cfg.setdefault("guess", _start_guess(model, v, h))
    n = max(int(np.ceil(phase.duration / cfg["dt"])), 2) + 1
    t = np.linspace(0.0, phase.duration, n)
    z = np.zeros(n)
    return _Segment(t=t, v=np.full(n, v), h=np.full(n, h), gamma=z, acc=z), z


def _check_start(phase, index, state):
    """Validate the phase sequence: each phase starts where the previous one ended."""
    if state is None:
        if isinstance(phase, ConstantMachPhase):
            raise InputError(f"phases[{index}]", "a constant-Mach phase cannot come first: "
                             "its start dynamic pressure is the previous phase's end value")
        if isinstance(phase, CruisePhase) and (phase.mach is None or phase.altitude is None):
            raise InputError(f"phases[{index}]", "a cruise as the first phase needs mach and "
                             "altitude")
        return
    mach, h, q = state["mach"], state["h"], state["q"]
    if isinstance(phase, ConstantDynamicPressurePhase):
        if abs(phase.mach_start - mach) > 1e-3 or abs(phase.q - q) > 5e-3 * q:
            raise InputError(f"phases[{index}]", f"constant-q phase starts at Mach "
                             f"{phase.mach_start}, q = {phase.q:.6g} Pa but the previous phase "
                             f"ends at Mach {mach:.4f}, q = {q:.6g} Pa")
    elif isinstance(phase, ConstantMachPhase):
        if abs(phase.mach - mach) > 1e-6 * mach:
            raise InputError(f"phases[{index}].mach", f"constant-Mach phase at Mach "
                             f"{phase.mach} but the previous phase ends at Mach {mach:.6g}")
        if phase.q_end >= q:
            raise InputError(f"phases[{index}].q_end", f"q_end = {phase.q_end:.6g} Pa must be "
                             f"below the start dynamic pressure {q:.6g} Pa (a climb)")
    else:
        if phase.mach is not None and abs(phase.mach - mach) > 5e-3:
            raise InputError(f"phases[{index}].mach", f"cruise Mach {phase.mach} differs from "
                             f"the previous phase's end Mach {mach:.4f}")
        if phase.altitude is not None and abs(phase.altitude - h) > 10.0:
            raise InputError(f"phases[{index}].altitude", f"cruise altitude {phase.altitude} m "
                             f"differs from the previous phase's end altitude {h:.1f} m")


@single_blas_threaded
def plan_ascent(model, phases: Sequence[Phase] | None = None, *, thrust_margin: float = 0.8,
                phi_max: float = 1.0, gamma_rate_limits: tuple[float, float] = (-0.04, 0.02),
                normal_acceleration_limit: float = 2.0, ramp_fraction: float = 0.8,
                dt: float = 0.1,
                grid_points: int = 41) -> AscentPlan:
    """Plan a velocity-driven ascent and its trim schedule.

    Parameters
    ----------
    model : FlightModel
        The flight model (:class:`hypergap.dynamics.model.FlightModel`).
    phases : sequence of phases, optional
        Default :func:`hypergap.guidance.phases.default_phases` (the paper's Table 3).
    thrust_margin : float
        Fraction in (0, 1] of the thrust-limited acceleration / climb angle that is flown.
    phi_max : float
        Largest equivalence ratio allowed [-] (paper: 1).
    gamma_rate_limits : (float, float)
        (min < 0, max > 0) flight-path-angle rate [rad/s] (paper: [-0.04, 0.02]).
    normal_acceleration_limit : float
        Largest path-normal acceleration V |gamma'| [m/s^2] of the pull-up and push-over
        ramps (default 2 m/s^2, about 0.2 g).  At hypersonic speed the paper's gamma' limits
        alone allow V gamma' ~ 5 g, which no trim can deliver.
    ramp_fraction : float
        Fraction of the gamma' limits the ramps are sized for, in (0, 1].
    dt : float
        Approximate sample spacing [s].
    grid_points : int
        Points of the per-phase grid on which the thrust limit is evaluated.

    Returns
    -------
    AscentPlan

    Raises
    ------
    AscentInfeasible
        Not enough thrust (with the Mach number and the shortfall in N), phi > phi_max needed,
        no trim, or gamma' outside its limits.
    InputError
        Inconsistent phases or options.

    References
    ----------
    Liu et al. 2023, section 4.1, Eqs. 27-33; derivation restated in docs/guidance.md.
    """
    phases = tuple(default_phases() if phases is None else phases)
    if not phases:
        raise InputError("phases", "at least one phase is needed")
    margin = check_range("thrust_margin", thrust_margin, 0.0, 1.0, lo_open=True)
    phi_max = check_range("phi_max", phi_max, 0.0, 3.0, lo_open=True)
    lo = check_range("gamma_rate_limits[0]", gamma_rate_limits[0], None, 0.0, hi_open=True,
                     unit="rad/s")
    hi = check_range("gamma_rate_limits[1]", gamma_rate_limits[1], 0.0, None, lo_open=True,
                     unit="rad/s")
    cfg = {"margin": margin, "bounds": _trim_bounds(model), "phi_max": phi_max, "limits": (lo, hi),
           "ramp_fraction": check_range("ramp_fraction", ramp_fraction, 0.0, 1.0,
                                        lo_open=True),
           "normal": check_range("normal_acceleration_limit", normal_acceleration_limit, 0.0,
                                 100.0, lo_open=True, unit="m/s^2"),
           "dt": check_range("dt", dt, 0.0, 10.0, lo_open=True, unit="s"),
           "grid": int(check_range("grid_points", grid_points, 5, 10_000))}
    state = None
    segs, gdots, idx, summary = [], [], [], []
    t_off = 0.0
    for k, ph in enumerate(phases):
        _check_start(ph, k, state)
        if isinstance(ph, ConstantDynamicPressurePhase):
            h0 = altitude_for_dynamic_pressure(ph.q, ph.mach_start)
            h1 = altitude_for_dynamic_pressure(ph.q, ph.mach_end)
            v0 = ph.mach_start * float(_speed_of_sound(h0))
            v1 = ph.mach_end * float(_speed_of_sound(h1))
            seg, gdot = _constant_q(model, ph, ph.q, v0, v1, cfg)
        elif isinstance(ph, ConstantMachPhase):
            h0 = state["h"]
            h1 = altitude_for_dynamic_pressure(ph.q_end, ph.mach)
            seg, gdot = _constant_mach(model, ph, h0, h1, cfg)
        else:
            if state is None:
                h0 = ph.altitude
                v0 = ph.mach * float(_speed_of_sound(h0))
            else:
                h0, v0 = state["h"], state["v"]
            seg, gdot = _cruise(model, ph, v0, h0, cfg)
        m_end = float(seg.v[-1] / _speed_of_sound(seg.h[-1]))
        q_end = float(dynamic_pressure(m_end, seg.h[-1]))
        m_start = float(seg.v[0] / _speed_of_sound(seg.h[0]))
        summary.append(PhaseSummary(
            name=ph.name, t_start=t_off, t_end=t_off + float(seg.t[-1]),
            altitude_start=float(seg.h[0]), altitude_end=float(seg.h[-1]),
            altitude_start_geopotential=float(geopotential_altitude(seg.h[0])),
            altitude_end_geopotential=float(geopotential_altitude(seg.h[-1])),
            mach_start=m_start, mach_end=m_end, velocity_start=float(seg.v[0]),
            velocity_end=float(seg.v[-1]), q_start=float(dynamic_pressure(m_start, seg.h[0])),
            q_end=q_end))
        sl = slice(0, None) if k == 0 else slice(1, None)
        segs.append(_Segment(t=seg.t[sl] + t_off, v=seg.v[sl], h=seg.h[sl],
                             gamma=seg.gamma[sl], acc=seg.acc[sl]))
        gdots.append(gdot[sl])
        idx.append(np.full(segs[-1].t.size, k))
        t_off += float(seg.t[-1])
        state = {"mach": m_end, "h": float(seg.h[-1]), "q": q_end, "v": float(seg.v[-1])}
    t = np.concatenate([s.t for s in segs])
    v = np.concatenate([s.v for s in segs])
    h = np.concatenate([s.h for s in segs])
    gam = np.concatenate([s.gamma for s in segs])
    acc = np.concatenate([s.acc for s in segs])
    gdot = np.concatenate(gdots)
    a_sound = _speed_of_sound(h)
    mach = v / a_sound
    # the quasi-steady trim of every sample (paper Eq. 33); failed points are restarted from
    # converged neighbours, then from the ranked lattice starts (trim_sequence)
    tr = trim_sequence(model, v, h, gam, acceleration=acc, gamma_rate=gdot,
                       bounds=cfg["bounds"], guess=cfg["guess"])
    if not np.all(_converged(tr)):
        i = int(np.argmin(_converged(tr)))
        raise AscentInfeasible(f"no trim along the plan at Mach {mach[i]:.2f}, "
                               f"h = {h[i]:.0f} m, t = {t[i]:.1f} s", mach=float(mach[i]))
    over = tr.phi - phi_max
    if np.any(over > 1e-9):
        i = int(np.argmax(over))
        raise AscentInfeasible(
            f"not enough thrust at Mach {mach[i]:.2f}: the plan needs phi = {tr.phi[i]:.4f} "
            f"> phi_max = {phi_max} at t = {t[i]:.1f} s", mach=float(mach[i]),
            shortfall=float(over[i]), shortfall_unit="-")
    return AscentPlan(
        t=t, velocity=v, altitude=h, altitude_geopotential=geopotential_altitude(h),
        mach=mach, dynamic_pressure=dynamic_pressure(mach, h),
        flight_path_angle=gam, flight_path_angle_rate=gdot, acceleration=acc,
        alpha=tr.alpha, delta_e=tr.delta_e, phi=tr.phi, theta=gam + tr.alpha,
        pitch_rate=gdot, phase_index=np.concatenate(idx), phases=phases,
        summary=tuple(summary), phi_max=phi_max, thrust_margin=margin,
        gamma_rate_limits=(lo, hi))
