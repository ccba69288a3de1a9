"""Compatibility re-export: the vehicle constants and coefficient set now live in
:mod:`hypergap.vocabulary` (one definition, below every stage that uses them).

Import from :mod:`hypergap.vocabulary`; this module remains only so that code written against
the old location keeps importing while the branches in flight land (docs/architecture.md,
"Vocabulary").  It defines nothing of its own.
"""

from hypergap.vocabulary import (
    COEFFICIENT_NAMES,
    VARIABLES,
    AeroCoefficients,
    VehicleConstants,
)

__all__ = ["AeroCoefficients", "COEFFICIENT_NAMES", "VARIABLES", "VehicleConstants"]
