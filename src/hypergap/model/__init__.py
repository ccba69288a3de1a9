"""The full aero-propulsive model (the paper's original model) built from one vehicle geometry.

The vehicle constants and coefficient sets it returns are the shared types of
:mod:`hypergap.vocabulary` (import them from there).
"""

from hypergap.model.full import (
    FullModel,
    FullModelResult,
    ModelCurves,
    RateDerivatives,
    RateMethod,
)

__all__ = [
    "FullModel",
    "FullModelResult",
    "ModelCurves",
    "RateDerivatives",
    "RateMethod",
]
