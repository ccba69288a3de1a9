"""The full aero-propulsive model (the paper's original model) built from one vehicle geometry."""

from hypergap.model.full import FullModel, FullModelResult, ModelCurves
from hypergap.vocabulary import (
    COEFFICIENT_NAMES,
    VARIABLES,
    AeroCoefficients,
    VehicleConstants,
)

__all__ = [
    "COEFFICIENT_NAMES",
    "VARIABLES",
    "AeroCoefficients",
    "FullModel",
    "FullModelResult",
    "ModelCurves",
    "VehicleConstants",
]
