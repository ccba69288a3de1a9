"""Velocity-driven ascent guidance: constant dynamic pressure, constant Mach, cruise.

Liu et al. (2023), section 4.1; see docs/guidance.md.
"""

from hypergap.guidance.ascent import plan_ascent
from hypergap.guidance.dynamic_pressure import (
    altitude_for_density,
    altitude_for_dynamic_pressure,
)
from hypergap.guidance.heating import HeatingHistory, stagnation_heating, sutton_graves_heat_flux
from hypergap.guidance.phases import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    default_phases,
)
from hypergap.guidance.plan import AscentInfeasible, AscentPlan, PhaseSummary

__all__ = [
    "AscentInfeasible",
    "AscentPlan",
    "ConstantDynamicPressurePhase",
    "ConstantMachPhase",
    "CruisePhase",
    "HeatingHistory",
    "PhaseSummary",
    "altitude_for_density",
    "altitude_for_dynamic_pressure",
    "default_phases",
    "plan_ascent",
    "stagnation_heating",
    "sutton_graves_heat_flux",
]
