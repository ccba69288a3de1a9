"""Scramjet flowpath description handed from the geometry to the propulsion model.

The engine's outer surfaces (forebody ramps, cowl underside, aft-body expansion surface) belong
to the aerodynamic mesh; its internal flowpath is described here by station areas and angles.
Station numbering follows the paper (Liu et al. 2023, section 2):

* 0  freestream;
* 1  inlet / cowl-lip plane, after the forebody ramp shocks (area ``inlet_area`` = A1);
* 2  end of the intake compression, entry of the constant-area isolator (``isolator_area`` = A2);
* 3  isolator exit = combustor entry (A3 = A2);
* 4  combustor exit (``combustor_exit_area`` = A4);
* 5  internal nozzle exit plane (``nozzle_exit_area`` = A5 = A_e).

Points are in the body/mesh frame of docs/architecture.md, Frames and signs (x aft from the
nose, z up) [m];
angles are measured from the body x axis [rad], positive for a surface that turns the flow
downward-into-the-body, i.e. a compression ramp on the underside has a positive angle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.validation import InputError, check_range

__all__ = ["FlowpathStations"]


@dataclass(frozen=True)
class FlowpathStations:
    """Internal flowpath of the integrated scramjet (the geometry -> propulsion contract).

    Attributes
    ----------
    width : float
        Engine (flowpath) width, constant along the engine [m].
    forebody_leading_point : tuple of float
        (x, z) where the first compression ramp begins on the underside [m].
    ramp_angles : tuple of float
        Absolute inclination of each forebody ramp to the body x axis, increasing [rad].
        Ramp k deflects the flow by ``ramp_angles[k] - ramp_angles[k-1]`` (the first one by
        ``ramp_angles[0]`` plus the angle of attack).
    ramp_start_x : tuple of float
        x of the start of each ramp [m]; ``ramp_start_x[0]`` is the forebody leading point's x.
    cowl_lip : tuple of float
        (x, z) of the cowl lip [m].
    design_mach : float
        Mach number at which the ramp shocks meet on the cowl lip (shock-on-lip) at
        ``design_alpha`` [-].
    design_alpha : float
        Angle of attack of the shock-on-lip design [rad].
    capture_area : float
        Reference capture area S_cap = width x (height of the freestream tube captured at the
        design point) [m^2]; C_T is referred to it.
    inlet_area : float
        A1, the flow area in the cowl-lip plane [m^2].
    isolator_area : float
        A2 = A3, the constant isolator area [m^2].
    isolator_length : float
        Isolator length [m].
    combustor_exit_area : float
        A4, combustor exit area (>= A2; a diverging combustor when larger) [m^2].
    combustor_length : float
        Combustor length [m].
    nozzle_exit_area : float
        A5 = A_e, the internal-nozzle exit area (>= A4) [m^2].
    nozzle_exit_x : float
        x of the internal-nozzle exit plane [m].
    thrust_line_z : float
        z of the thrust line (the engine axis along which the thrust acts, parallel to body x)
        in the mesh frame [m]; the model computes z_T relative to the centre of gravity.
    intake_length : float
        Length from the cowl lip to the isolator entry (station 2) [m] (0: not given).
    nozzle_length : float
        Internal-nozzle length, station 4 to 5 [m] (0: not given).
    station_x : tuple of float
        x of stations 1 ... 5 [m] (empty: not given).
    ramp_shock_angles : tuple of float
        Inclination below the body x axis of each ramp shock at the design point [rad]
        (all pass through the cowl lip; empty: not given).
    """

    width: float
    forebody_leading_point: tuple[float, float]
    ramp_angles: tuple[float, ...]
    ramp_start_x: tuple[float, ...]
    cowl_lip: tuple[float, float]
    design_mach: float
    design_alpha: float
    capture_area: float
    inlet_area: float
    isolator_area: float
    isolator_length: float
    combustor_exit_area: float
    combustor_length: float
    nozzle_exit_area: float
    nozzle_exit_x: float
    thrust_line_z: float
    intake_length: float = 0.0
    nozzle_length: float = 0.0
    station_x: tuple[float, ...] = ()
    ramp_shock_angles: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for name in (
            "width",
            "capture_area",
            "inlet_area",
            "isolator_area",
            "isolator_length",
            "combustor_exit_area",
            "combustor_length",
            "nozzle_exit_area",
        ):
            check_range(f"flowpath.{name}", getattr(self, name), 0.0, None, lo_open=True)
        check_range("flowpath.design_mach", self.design_mach, 1.0, None, lo_open=True)
        angles = np.asarray(self.ramp_angles, dtype=float)
        if angles.ndim != 1 or angles.size == 0:
            raise InputError("flowpath.ramp_angles", "flowpath.ramp_angles needs >= 1 angle")
        if len(self.ramp_start_x) != angles.size:
            raise InputError(
                "flowpath.ramp_start_x",
                f"flowpath.ramp_start_x has {len(self.ramp_start_x)} entries for "
                f"{angles.size} ramp angles",
            )
        check_range("flowpath.ramp_angles", angles, 0.0, np.pi / 4, lo_open=True, unit="rad")
        if np.any(np.diff(angles) <= 0):
            raise InputError(
                "flowpath.ramp_angles",
                f"flowpath.ramp_angles = {tuple(angles)} must increase from ramp to ramp",
            )
        if self.isolator_area > self.inlet_area:
            raise InputError(
                "flowpath.isolator_area",
                f"flowpath.isolator_area = {self.isolator_area:.6g} m^2 exceeds the inlet area "
                f"{self.inlet_area:.6g} m^2: the intake must compress",
            )
        if self.combustor_exit_area < self.isolator_area:
            raise InputError(
                "flowpath.combustor_exit_area",
                f"flowpath.combustor_exit_area = {self.combustor_exit_area:.6g} m^2 is smaller "
                f"than the isolator area {self.isolator_area:.6g} m^2",
            )
        if self.nozzle_exit_area < self.combustor_exit_area:
            raise InputError(
                "flowpath.nozzle_exit_area",
                f"flowpath.nozzle_exit_area = {self.nozzle_exit_area:.6g} m^2 is smaller than "
                f"the nozzle throat (combustor exit) {self.combustor_exit_area:.6g} m^2",
            )
