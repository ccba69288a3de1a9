"""Gap-margin robustness analysis over the envelope and its boundaries (paper section 5.3)."""

from hypergap.analysis.closed_loop import (
    closed_loop_matrix,
    closed_loop_poles,
    is_internally_stable,
)
from hypergap.analysis.robustness import (
    Axis,
    MarginBoundary,
    PlantMargins,
    PointStatus,
    RobustnessMap,
    TheoremCheck,
    margin_boundaries_along,
    margin_boundary,
    plant_margins,
    robustness_map,
)

__all__ = [
    "Axis",
    "MarginBoundary",
    "PlantMargins",
    "PointStatus",
    "RobustnessMap",
    "TheoremCheck",
    "closed_loop_matrix",
    "closed_loop_poles",
    "is_internally_stable",
    "margin_boundaries_along",
    "margin_boundary",
    "plant_margins",
    "robustness_map",
]
