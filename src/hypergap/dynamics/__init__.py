"""Longitudinal flight model: equations of motion, trim, linearization, envelope tables."""

from hypergap.dynamics.envelope import (
    EnvelopeLinearization,
    TrimTable,
    linearize_envelope,
    trim_envelope,
    trim_points,
    trim_sequence,
)
from hypergap.dynamics.eom import INPUT_NAMES, STATE_NAMES, Forces, derivatives, forces
from hypergap.dynamics.linearize import StateSet, linearize
from hypergap.dynamics.model import FlightModel, load_model
from hypergap.dynamics.modes import ModalAnalysis, Mode, modal_analysis, transmission_zeros
from hypergap.dynamics.trim import (
    TrimBounds,
    TrimPoint,
    TrimSolution,
    TrimStatus,
    solve_trim,
    trim,
)

__all__ = [
    "EnvelopeLinearization", "FlightModel", "Forces", "INPUT_NAMES", "ModalAnalysis", "Mode",
    "STATE_NAMES", "StateSet", "TrimBounds", "TrimPoint", "TrimSolution", "TrimStatus",
    "TrimTable", "derivatives", "forces", "linearize", "linearize_envelope", "load_model",
    "modal_analysis",
    "solve_trim", "transmission_zeros", "trim", "trim_envelope", "trim_points", "trim_sequence",
]
