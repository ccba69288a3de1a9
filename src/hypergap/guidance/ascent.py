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

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.atmosphere import geopotential_altitude
from hypergap.dynamics.envelope import trim_sequence
from hypergap.guidance.dynamic_pressure import altitude_for_dynamic_pressure
from hypergap.guidance.phases import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    Phase,
    default_phases,
)
from hypergap.guidance.plan import AscentInfeasible, AscentPlan, PhaseSummary
from hypergap.guidance.segments import (
    Segment,
    constant_mach_segment,
    constant_q_segment,
    converged,
    cruise_segment,
    plan_trim_bounds,
    speed_of_sound,
)
from hypergap.validation import InputError, check_range
from hypergap.vocabulary import OperatingPoint, mach_number

__all__ = ["AscentInfeasible", "AscentPlan", "PhaseSummary", "plan_ascent"]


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
    cfg = _options(model, thrust_margin, phi_max, gamma_rate_limits, normal_acceleration_limit,
                   ramp_fraction, dt, grid_points)
    state = None
    segs, gdots, idx, summary = [], [], [], []
    t_off = 0.0
    for k, ph in enumerate(phases):
        _check_start(ph, k, state)
        seg, gdot = _phase_segment(model, ph, state, cfg)
        summary.append(_summary(ph, seg, t_off))
        sl = slice(0, None) if k == 0 else slice(1, None)
        segs.append(Segment(t=seg.t[sl] + t_off, v=seg.v[sl], h=seg.h[sl],
                            gamma=seg.gamma[sl], acc=seg.acc[sl]))
        gdots.append(gdot[sl])
        idx.append(np.full(segs[-1].t.size, k))
        t_off += float(seg.t[-1])
        state = {"mach": summary[-1].mach_end, "h": float(seg.h[-1]), "q": summary[-1].q_end,
                 "v": float(seg.v[-1])}
    t, v, h, gam, acc = (np.concatenate([getattr(s, f) for s in segs])
                         for f in ("t", "v", "h", "gamma", "acc"))
    gdot = np.concatenate(gdots)
    mach = mach_number(v, speed_of_sound(h))
    # the quasi-steady trim of every sample (paper Eq. 33); failed points are restarted from
    # converged neighbours, then from the ranked lattice starts (trim_sequence)
    tr = trim_sequence(model, v, h, gam, acceleration=acc, gamma_rate=gdot,
                       bounds=cfg["bounds"], guess=cfg["guess"])
    _check_plan_trim(tr, t, h, mach, cfg["phi_max"])
    lo, hi = cfg["limits"]
    return AscentPlan(
        t=t, velocity=v, altitude=h, altitude_geopotential=geopotential_altitude(h),
        mach=mach, dynamic_pressure=OperatingPoint(h, v).dynamic_pressure,
        flight_path_angle=gam, flight_path_angle_rate=gdot, acceleration=acc,
        alpha=tr.alpha, delta_e=tr.delta_e, phi=tr.phi, theta=gam + tr.alpha,
        pitch_rate=gdot, phase_index=np.concatenate(idx), phases=phases,
        summary=tuple(summary), phi_max=cfg["phi_max"], thrust_margin=cfg["margin"],
        gamma_rate_limits=(lo, hi))


def _options(model, thrust_margin, phi_max, gamma_rate_limits, normal_acceleration_limit,
             ramp_fraction, dt, grid_points) -> dict:
    """The validated options of :func:`plan_ascent` as the ``cfg`` of
    :mod:`hypergap.guidance.segments`."""
    margin = check_range("thrust_margin", thrust_margin, 0.0, 1.0, lo_open=True)
    phi_max = check_range("phi_max", phi_max, 0.0, 3.0, lo_open=True)
    lo = check_range("gamma_rate_limits[0]", gamma_rate_limits[0], None, 0.0, hi_open=True,
                     unit="rad/s")
    hi = check_range("gamma_rate_limits[1]", gamma_rate_limits[1], 0.0, None, lo_open=True,
                     unit="rad/s")
    return {"margin": margin, "bounds": plan_trim_bounds(model), "phi_max": phi_max,
            "limits": (lo, hi),
            "ramp_fraction": check_range("ramp_fraction", ramp_fraction, 0.0, 1.0,
                                         lo_open=True),
            "normal": check_range("normal_acceleration_limit", normal_acceleration_limit, 0.0,
                                  100.0, lo_open=True, unit="m/s^2"),
            "dt": check_range("dt", dt, 0.0, 10.0, lo_open=True, unit="s"),
            "grid": int(check_range("grid_points", grid_points, 5, 10_000))}


def _phase_segment(model, ph, state, cfg) -> tuple[Segment, np.ndarray]:
    """The segment of one phase, starting where ``state`` (the previous phase's end) is."""
    if isinstance(ph, ConstantDynamicPressurePhase):
        h0 = altitude_for_dynamic_pressure(ph.q, ph.mach_start)
        h1 = altitude_for_dynamic_pressure(ph.q, ph.mach_end)
        v0 = float(OperatingPoint.from_mach(ph.mach_start, h0).velocity)
        v1 = float(OperatingPoint.from_mach(ph.mach_end, h1).velocity)
        return constant_q_segment(model, ph, ph.q, v0, v1, cfg)
    if isinstance(ph, ConstantMachPhase):
        h1 = altitude_for_dynamic_pressure(ph.q_end, ph.mach)
        return constant_mach_segment(model, ph, state["h"], h1, cfg)
    if state is None:
        h0 = ph.altitude
        v0 = float(OperatingPoint.from_mach(ph.mach, h0).velocity)
    else:
        h0, v0 = state["h"], state["v"]
    return cruise_segment(model, ph, v0, h0, cfg)


def _summary(ph, seg: Segment, t_off: float) -> PhaseSummary:
    """The :class:`PhaseSummary` of one phase's segment starting at ``t_off`` [s]."""
    start = OperatingPoint(float(seg.h[0]), float(seg.v[0]))
    end = OperatingPoint(float(seg.h[-1]), float(seg.v[-1]))
    return PhaseSummary(
        name=ph.name, t_start=t_off, t_end=t_off + float(seg.t[-1]),
        altitude_start=float(seg.h[0]), altitude_end=float(seg.h[-1]),
        altitude_start_geopotential=float(geopotential_altitude(seg.h[0])),
        altitude_end_geopotential=float(geopotential_altitude(seg.h[-1])),
        mach_start=float(start.mach), mach_end=float(end.mach), velocity_start=float(seg.v[0]),
        velocity_end=float(seg.v[-1]), q_start=float(start.dynamic_pressure),
        q_end=float(end.dynamic_pressure))


def _check_plan_trim(tr, t, h, mach, phi_max: float) -> None:
    """Refuse a plan whose samples do not trim, or trim only with phi > phi_max."""
    if not np.all(converged(tr)):
        i = int(np.argmin(converged(tr)))
        raise AscentInfeasible(f"no trim along the plan at Mach {mach[i]:.2f}, "
                               f"h = {h[i]:.0f} m, t = {t[i]:.1f} s", mach=float(mach[i]))
    over = tr.phi - phi_max
    if np.any(over > 1e-9):
        i = int(np.argmax(over))
        raise AscentInfeasible(
            f"not enough thrust at Mach {mach[i]:.2f}: the plan needs phi = {tr.phi[i]:.4f} "
            f"> phi_max = {phi_max} at t = {t[i]:.1f} s", mach=float(mach[i]),
            shortfall=float(over[i]), shortfall_unit="-")
