"""LQI tracking controller and the nonlinear closed-loop ascent simulation.

Liu et al. (2023), section 4.2; see docs/control.md.
"""

from hypergap.flightcontrol.design import (
    design_lqi_at_trim,
    design_lqi_on_plan,
    plan_plant,
    trim_or_raise,
    trimmed_plant,
)
from hypergap.flightcontrol.gap_schedule import PathCoverage, SwitchedLQI, cover_path
from hypergap.flightcontrol.lqi import (
    CONTROL_STATES,
    DEFAULT_Q,
    DEFAULT_R,
    LQIController,
    augmented_system,
    bryson_weights,
    design_lqi,
    plant_matrices,
)
from hypergap.flightcontrol.metrics import TrackingMetrics, tracking_met
from hypergap.flightcontrol.schedule import (
    ScheduledLQI,
    design_lqi_schedule,
    schedule_from_lpv_grid,
)
from hypergap.flightcontrol.simulate import (
    ActuatorLimits,
    AscentSimulation,
    Perturbation,
    simulate_ascent,
)

__all__ = [
    "CONTROL_STATES",
    "DEFAULT_Q",
    "DEFAULT_R",
    "ActuatorLimits",
    "AscentSimulation",
    "LQIController",
    "PathCoverage",
    "Perturbation",
    "ScheduledLQI",
    "SwitchedLQI",
    "TrackingMetrics",
    "augmented_system",
    "bryson_weights",
    "cover_path",
    "design_lqi",
    "design_lqi_at_trim",
    "design_lqi_on_plan",
    "design_lqi_schedule",
    "plan_plant",
    "schedule_from_lpv_grid",
    "plant_matrices",
    "simulate_ascent",
    "tracking_met",
    "trim_or_raise",
    "trimmed_plant",
]
