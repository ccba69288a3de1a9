"""The pieces of one ascent phase for :func:`hypergap.guidance.plan_ascent`: the thrust-limited
trim on a grid, the resulting acceleration / climb-angle limit, and the sampled segment flown
with the smooth time law (constant q, constant Mach, cruise).

Liu et al. (2023), section 4.1, Eqs. 27-33; the derivation is in the docstring of
:mod:`hypergap.guidance.ascent` and in docs/guidance.md.  ``cfg`` is the planner's validated
option dictionary (``plan_ascent``'s ``_options``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics.envelope import trim_sequence
from hypergap.dynamics.trim import TOLERANCE, TrimBounds, TrimSolution, trim
from hypergap.guidance.dynamic_pressure import (
    altitude_for_density,
    density_gradient,
    speed_of_sound_gradient,
)
from hypergap.guidance.plan import AscentInfeasible
from hypergap.guidance.time_law import time_law
from hypergap.validation import InputError
from hypergap.vocabulary import mach_number

__all__ = ["Segment", "constant_mach_segment", "constant_q_segment", "converged",
           "cruise_segment", "plan_trim_bounds", "speed_of_sound"]

_MAX_RETRIES = 8


@dataclass(frozen=True)
class Segment:
    """One phase sampled in time: t [s] from the phase start, V [m/s], h [m], gamma [rad]
    and the path acceleration a_c [m/s^2]."""

    t: np.ndarray
    v: np.ndarray
    h: np.ndarray
    gamma: np.ndarray
    acc: np.ndarray


def speed_of_sound(h):
    """US 1976 speed of sound a(h) [m/s] at geometric altitude ``h`` [m], as an array."""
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


def plan_trim_bounds(model) -> TrimBounds:
    """Trim box of the plan: alpha and delta_e from the model's domain, phi over the whole
    domain (not capped at 1), so that a plan needing phi > phi_max is refused as such."""
    dom = model.bounds("phi")
    return TrimBounds(phi=tuple(dom) if dom is not None else (0.0, 3.0))


def _thrust_limited_trim(model, v, h, cfg) -> TrimSolution:
    """Level trim of alpha' = q' = 0 at phi = phi_max; its excess specific force
    (T cos alpha - D)/m bounds the acceleration and climb (paper Eqs. 30-31)."""
    return trim_sequence(model, v, h, 0.0, phi=cfg["phi_max"], bounds=cfg["bounds"],
                         guess=cfg["guess"])


def converged(tr: TrimSolution) -> np.ndarray:
    """Points whose imposed residuals vanish (a bound may be active; the domain was checked)."""
    return tr.scaled_residual <= TOLERANCE


def constant_q_segment(model, phase, q, v0, v1, cfg) -> tuple[Segment, np.ndarray]:
    """The constant-q phase from V = ``v0`` to ``v1`` [m/s] at q [Pa] (paper Eqs. 28-30) and
    its gamma' [rad/s]."""
    g = model.g
    vg = np.linspace(v0, v1, cfg["grid"])
    hg = altitude_for_density(2.0 * q / vg**2)
    rho = np.asarray(standard_atmosphere(hg).density)
    slope = -2.0 * rho / (vg * density_gradient(hg))  # dh/dV [s]
    mach = mach_number(vg, speed_of_sound(hg))
    _check_domain(model, mach, hg, f"constant-q phase (q = {q / 1e3:.4g} kPa)")
    cfg.setdefault("guess", _start_guess(model, v0, hg[0]))
    tr = _thrust_limited_trim(model, vg, hg, cfg)
    if not np.all(converged(tr)):
        i = int(np.argmin(converged(tr)))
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
        return Segment(t=law.t, v=law.s, h=h, gamma=gam, acc=law.sdot)

    t_up, t_dn = _ramp_times(c, v1, cfg)
    return _retry_ramps(build, t_up, t_dn, cfg)


def _ramp_times(c, v_max, cfg):
    """Ramp durations so that the peak gamma' = (pi / 2) gamma_plateau / T stays inside
    ``ramp_fraction`` of the gamma' limits and of the normal-acceleration limit V |gamma'|."""
    lo, hi = cfg["limits"]
    f = cfg["ramp_fraction"]
    rate = cfg["normal"] / v_max
    return (0.5 * np.pi * c / (f * min(hi, rate)), 0.5 * np.pi * c / (f * min(abs(lo), rate)))


def constant_mach_segment(model, phase, h0, h1, cfg) -> tuple[Segment, np.ndarray]:
    """The constant-Mach climb from ``h0`` to ``h1`` [m] (paper Eq. 31) and its gamma'
    [rad/s]."""
    g, mach = model.g, phase.mach
    hg = np.linspace(h0, h1, cfg["grid"])
    vg = mach * speed_of_sound(hg)
    dadh = speed_of_sound_gradient(hg)
    _check_domain(model, np.full_like(hg, mach), hg, "constant-Mach climb")
    cfg.setdefault("guess", _start_guess(model, vg[0], h0))
    tr = _thrust_limited_trim(model, vg, hg, cfg)
    if not np.all(converged(tr)):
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
        v = mach * speed_of_sound(law.s)
        gam = np.arcsin(np.clip(law.sdot / v, -1.0, 1.0))
        acc = mach * speed_of_sound_gradient(law.s) * law.sdot
        return Segment(t=law.t, v=v, h=law.s, gamma=gam, acc=acc)

    t_up, t_dn = _ramp_times(np.max(plat / vg), float(vg.max()), cfg)
    return _retry_ramps(build, t_up, t_dn, cfg)


def cruise_segment(model, phase, v, h, cfg) -> tuple[Segment, np.ndarray]:
    """Level flight at (V [m/s], h [m]) for the phase's duration, and its zero gamma'."""
    _check_domain(model, mach_number(v, speed_of_sound(h)), h, "cruise")
    cfg.setdefault("guess", _start_guess(model, v, h))
    n = max(int(np.ceil(phase.duration / cfg["dt"])), 2) + 1
    t = np.linspace(0.0, phase.duration, n)
    z = np.zeros(n)
    return Segment(t=t, v=np.full(n, v), h=np.full(n, h), gamma=z, acc=z), z
