"""Integrated scramjet layout: forebody ramps, shock-on-lip cowl, stations and aft body.

Side view on the centre line (body frame, x aft from the nose, z up):

* ramp k starts at ``(x_k, z_k)`` (ramp 0 at the nose) and is inclined ``theta_k`` below x;
* at the design point (Mach M_d, angle of attack alpha_d) each ramp shock is an attached weak
  oblique shock (``hypergap.gasdynamics.oblique_shock``; NACA Report 1135, Eq. 139): ramp 0
  turns the freestream by ``theta_0 + alpha_d``, ramp k by ``theta_k - theta_{k-1}`` in the
  flow behind shock k-1.  Shock k leaves the ramp start at ``sigma_k`` below the body x axis
  (``sigma_0 = beta_0 - alpha_d``, ``sigma_k = theta_{k-1} + beta_k``);
* shock-on-lip (e.g. Heiser & Pratt, "Hypersonic Airbreathing Propulsion", AIAA 1994,
  Sec. 5.2): the cowl lip lies on the first shock at the given ``cowl_lip_x`` and the start of
  every later ramp is *derived* so that its shock passes through the lip too;
* the intake compresses from the lip-plane height h1 (ramp surface to lip) to the isolator
  height h2; isolator (constant h2), combustor (h2 -> h4) and internal nozzle (h4 -> h5)
  follow; the duct roof (keel) is flat from the lip to the nozzle exit;
* the cowl's outer surface runs straight from the lip to the cowl trailing edge, h5 below the
  roof at the nozzle exit; the aft-body expansion surface (keel) is the parabola (a second-order
  curve) leaving the roof at ``aftbody_initial_angle`` and reaching the base at
  ``aftbody_final_angle``.

Station areas are heights times the engine width W.  The capture area is W times the height,
normal to the freestream at alpha_d, of the stream tube between the nose and the lip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.gasdynamics import oblique_shock
from hypergap.geometry.config import EngineConfig
from hypergap.geometry.flowpath import FlowpathStations
from hypergap.validation import InputError

__all__ = ["EngineLayout", "design_engine"]


@dataclass(frozen=True)
class EngineLayout:
    """Derived centre-line geometry of the forebody, engine and aft body [m, rad].

    Attributes
    ----------
    length : float
        Body length L [m].
    width : float
        Engine width W [m].
    ramp_angles, ramp_start_x, ramp_start_z : tuple of float
        Ramp inclinations [rad] and start points [m] (ramp 0 starts at the nose).
    shock_angles : tuple of float
        Inclination of each design shock below the body x axis [rad].
    lip_x, lip_z : float
        Cowl lip [m].
    roof_z : float
        z of the duct roof / keel from the lip to the nozzle exit [m].
    station_x : tuple of float
        x of stations 1 ... 5 [m].
    heights : tuple of float
        Duct heights h1, h2, h3 = h2, h4, h5 [m].
    cowl_te_z : float
        z of the cowl trailing edge at the nozzle exit [m].
    aft_slope0, aft_curvature : float
        Aft-body keel ``z = roof_z + s0 s + k s^2``, s = x - x5 [-, 1/m].
    capture_height : float
        Captured freestream-tube height at the design point [m].
    """

    length: float
    width: float
    ramp_angles: tuple[float, ...]
    ramp_start_x: tuple[float, ...]
    ramp_start_z: tuple[float, ...]
    shock_angles: tuple[float, ...]
    lip_x: float
    lip_z: float
    roof_z: float
    station_x: tuple[float, ...]
    heights: tuple[float, ...]
    cowl_te_z: float
    aft_slope0: float
    aft_curvature: float
    capture_height: float

    @property
    def nozzle_exit_x(self) -> float:
        """x of the internal-nozzle exit plane (station 5) [m]."""
        return self.station_x[4]

    @property
    def base_keel_z(self) -> float:
        """z of the keel at the base [m]."""
        return float(self.keel(np.array([self.length]))[0])

    def keel(self, x) -> np.ndarray:
        """z of the lower centre line (ramps, duct roof, aft-body parabola) at ``x`` [m]."""
        x = np.asarray(x, dtype=float)
        z = np.full_like(x, self.roof_z)
        for k in range(len(self.ramp_angles) - 1, -1, -1):
            x0 = self.ramp_start_x[k]
            seg = (x < (self.ramp_start_x[k + 1] if k + 1 < len(self.ramp_start_x)
                        else self.lip_x)) & (x >= x0)
            z = np.where(seg, self.ramp_start_z[k] - np.tan(self.ramp_angles[k]) * (x - x0), z)
        z = np.where(x < 0.0, 0.0, z)
        s = x - self.nozzle_exit_x
        aft = self.roof_z + self.aft_slope0 * s + self.aft_curvature * s * s
        return np.where(s > 0.0, aft, z)

    def keel_slope(self, x) -> np.ndarray:
        """dz/dx of the keel at ``x`` [-] (one-sided at the kinks: the segment starting there)."""
        x = np.asarray(x, dtype=float)
        d = np.zeros_like(x)
        for k in range(len(self.ramp_angles)):
            end = self.ramp_start_x[k + 1] if k + 1 < len(self.ramp_start_x) else self.lip_x
            d = np.where((x >= self.ramp_start_x[k]) & (x < end),
                         -np.tan(self.ramp_angles[k]), d)
        s = x - self.nozzle_exit_x
        return np.where(s >= 0.0, self.aft_slope0 + 2 * self.aft_curvature * s, d)

    def cowl(self, x) -> np.ndarray:
        """z of the cowl's outer (lower) surface at ``x`` in [lip, nozzle exit] [m]."""
        x = np.asarray(x, dtype=float)
        t = (x - self.lip_x) / (self.nozzle_exit_x - self.lip_x)
        return self.lip_z + t * (self.cowl_te_z - self.lip_z)


def _shocks(cfg: EngineConfig):
    mach = cfg.design_mach
    sigmas = []
    prev = -cfg.design_alpha
    for k, theta in enumerate(cfg.ramp_angles):
        turn = theta - prev
        if not turn > 0.0:  # a compression ramp turns the flow into itself (else no shock)
            after = ("-engine.design_alpha_deg" if k == 0
                     else f"engine.ramp_angles_deg[{k - 1}] = {np.degrees(prev):.4g} deg")
            raise InputError(
                "engine.ramp_angles_deg",
                f"engine.ramp_angles_deg[{k}] = {np.degrees(theta):.4g} deg turns the flow by "
                f"{np.degrees(turn):.4g} deg at the design point: it must be larger than "
                f"{after} ({np.degrees(prev):.4g} deg) for a ramp shock",
            )
        res = oblique_shock(mach, turn, cfg.gamma)
        if not bool(res.attached):
            raise InputError(
                "engine.ramp_angles_deg",
                f"engine.ramp_angles_deg[{k}] = {np.degrees(theta):.4g} deg turns the flow by "
                f"{np.degrees(turn):.4g} deg at Mach {mach:.4g}: the design shock detaches",
            )
        sigmas.append(prev + float(res.beta))
        mach = float(res.mach_downstream)
        prev = theta
    return tuple(sigmas)


def _ramp_angles(cfg: EngineConfig, length: float) -> np.ndarray:
    """The ramp inclinations [rad], checked to increase, and the lip checked to lie on the body."""
    th = np.asarray(cfg.ramp_angles, dtype=float)
    if np.any(np.diff(th) <= 0.0):
        raise InputError("engine.ramp_angles_deg",
                         f"engine.ramp_angles_deg = {np.degrees(th).round(4).tolist()} must "
                         "increase from ramp to ramp")
    if cfg.cowl_lip_x >= length:
        raise InputError("engine.cowl_lip_x", f"engine.cowl_lip_x = {cfg.cowl_lip_x:.6g} m lies "
                                              f"beyond the body length {length:.6g} m")
    return th


def _shock_on_lip(th: np.ndarray, sig: tuple[float, ...], x_lip: float
                  ) -> tuple[float, list[float], list[float], float]:
    """Lip z, ramp start points and roof z [m] that put every design shock on the lip.

    The lip lies on shock 0 at ``x_lip``; ramp k starts where ramp k-1 meets the line through the
    lip at ``sigma_k`` below x (module docstring); the roof is where the last ramp reaches x_lip.
    """
    if np.any(np.diff(sig) <= 0.0):
        raise InputError("engine.ramp_angles_deg",
                         "engine.ramp_angles_deg: a ramp shock is shallower than the one before "
                         "it, the shocks cannot meet on the lip")
    z_lip = -np.tan(sig[0]) * x_lip
    xs, zs = [0.0], [0.0]
    for k in range(1, th.size):
        ts, tp = np.tan(sig[k]), np.tan(th[k - 1])
        xk = (z_lip + ts * x_lip - zs[-1] - tp * xs[-1]) / (ts - tp)
        if not (xs[-1] < xk < x_lip):
            raise InputError(
                "engine.ramp_angles_deg",
                f"engine.ramp_angles_deg: ramp {k} would have to start at x = {xk:.4g} m for "
                f"shock-on-lip, outside ({xs[-1]:.4g}, {x_lip:.4g}) m",
            )
        zs.append(float(zs[-1] - tp * (xk - xs[-1])))
        xs.append(float(xk))
    roof = zs[-1] - np.tan(th[-1]) * (x_lip - xs[-1])
    return z_lip, xs, zs, roof


def _duct_heights(cfg: EngineConfig, h1: float) -> tuple[float, float, float]:
    """Isolator, combustor-exit and nozzle-exit heights h2, h4, h5 [m], checked against the
    lip-plane height ``h1`` (the intake compresses, the combustor and nozzle do not)."""
    if not h1 > 0.0:
        raise InputError("engine.cowl_lip_x", f"engine.cowl_lip_x = {cfg.cowl_lip_x:.6g} m: the "
                                              "first shock lies above the ramp at the lip")
    h2, h4, h5 = cfg.isolator_height, cfg.combustor_exit_height, cfg.nozzle_exit_height
    if h2 >= h1:
        raise InputError("engine.isolator_height",
                         f"engine.isolator_height = {h2:.6g} m must be below the lip-plane "
                         f"height h1 = {h1:.6g} m (the intake must compress)")
    if h4 < h2:
        raise InputError("engine.combustor_exit_height",
                         f"engine.combustor_exit_height = {h4:.6g} m is smaller than the "
                         f"isolator height {h2:.6g} m")
    if h5 < h4:
        raise InputError("engine.nozzle_exit_height",
                         f"engine.nozzle_exit_height = {h5:.6g} m is smaller than the nozzle "
                         f"throat (combustor exit) height {h4:.6g} m")
    return h2, h4, h5


def _station_x(cfg: EngineConfig, length: float) -> tuple[float, float, float, float, float]:
    """x of stations 1 (lip) ... 5 (nozzle exit) [m], checked to leave an aft body."""
    x2 = cfg.cowl_lip_x + cfg.intake_length
    x3 = x2 + cfg.isolator_length
    x4 = x3 + cfg.combustor_length
    x5 = x4 + cfg.nozzle_length
    if x5 >= 0.98 * length:
        raise InputError("engine.nozzle_length",
                         f"engine: the nozzle exit at x = {x5:.6g} m (cowl lip + intake + "
                         f"isolator + combustor + nozzle lengths) leaves no aft body in the "
                         f"body length {length:.6g} m (allowed up to {0.98 * length:.6g} m)")
    return float(cfg.cowl_lip_x), float(x2), float(x3), float(x4), float(x5)


def _check_cowl_clearance(layout: EngineLayout) -> None:
    """The duct floor must stay above the cowl's outer surface at stations 2, 3 and 4."""
    roof, (_, x2, x3, x4, _) = layout.roof_z, layout.station_x
    _, h2, _, h4, _ = layout.heights
    for name, xk, hk in (("isolator_height", x2, h2), ("isolator_height", x3, h2),
                         ("combustor_exit_height", x4, h4)):
        floor = roof - hk
        outer = float(layout.cowl(xk))
        if not floor > outer:
            raise InputError(f"engine.{name}",
                             f"engine.{name}: the duct floor at x = {xk:.4g} m (z = {floor:.4g} "
                             f"m) lies below the cowl's outer surface (z = {outer:.4g} m); "
                             "raise the nozzle exit height or lower the duct height")


def _flowpath_stations(cfg: EngineConfig, layout: EngineLayout) -> FlowpathStations:
    """The 1-D flowpath description of the layout (station areas = heights x width)."""
    w = cfg.width
    h1, h2, _, h4, h5 = layout.heights
    return FlowpathStations(
        width=float(w),
        forebody_leading_point=(0.0, 0.0),
        ramp_angles=layout.ramp_angles,
        ramp_start_x=layout.ramp_start_x,
        cowl_lip=(layout.lip_x, layout.lip_z),
        design_mach=float(cfg.design_mach),
        design_alpha=float(cfg.design_alpha),
        capture_area=float(w * layout.capture_height),
        inlet_area=float(w * h1),
        isolator_area=float(w * h2),
        isolator_length=float(cfg.isolator_length),
        combustor_exit_area=float(w * h4),
        combustor_length=float(cfg.combustor_length),
        nozzle_exit_area=float(w * h5),
        nozzle_exit_x=layout.nozzle_exit_x,
        thrust_line_z=float(layout.roof_z - 0.5 * h2),
        intake_length=float(cfg.intake_length),
        nozzle_length=float(cfg.nozzle_length),
        station_x=layout.station_x,
        ramp_shock_angles=layout.shock_angles,
    )


def design_engine(cfg: EngineConfig, length: float) -> tuple[EngineLayout, FlowpathStations]:
    """Derive the engine layout and the flowpath stations from the engine parameters.

    Parameters
    ----------
    cfg : EngineConfig
        Engine parameters (SI, radians).
    length : float
        Body length L [m].

    Returns
    -------
    (EngineLayout, FlowpathStations)

    Raises
    ------
    InputError
        Ramp angles not increasing, detached design shocks, shocks that cannot all meet at the
        lip, a duct that does not compress, a nozzle exit smaller than its throat, a cowl
        thinner than the duct or an engine longer than the underside.
    """
    th = _ramp_angles(cfg, length)
    sig = _shocks(cfg)
    x_lip = cfg.cowl_lip_x
    z_lip, xs, zs, roof = _shock_on_lip(th, sig, x_lip)
    h1 = roof - z_lip
    h2, h4, h5 = _duct_heights(cfg, h1)
    stations_x = _station_x(cfg, length)
    s0 = np.tan(cfg.aftbody_initial_angle)
    kk = (np.tan(cfg.aftbody_final_angle) - s0) / (2.0 * (length - stations_x[4]))
    layout = EngineLayout(
        length=float(length), width=float(cfg.width), ramp_angles=tuple(float(t) for t in th),
        ramp_start_x=tuple(xs), ramp_start_z=tuple(zs), shock_angles=tuple(sig),
        lip_x=float(x_lip), lip_z=float(z_lip), roof_z=float(roof), station_x=stations_x,
        heights=(float(h1), float(h2), float(h2), float(h4), float(h5)),
        cowl_te_z=float(roof - h5), aft_slope0=float(s0), aft_curvature=float(kk),
        capture_height=float(x_lip * np.sin(cfg.design_alpha) - z_lip * np.cos(cfg.design_alpha)),
    )
    _check_cowl_clearance(layout)
    return layout, _flowpath_stations(cfg, layout)
