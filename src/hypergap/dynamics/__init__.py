"""Longitudinal flight model: equations of motion, trim, linearization, envelope tables."""

from hypergap._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "envelope": ("EnvelopeLinearization", "TrimTable", "linearize_envelope", "trim_envelope",
        "trim_points", "trim_sequence"),
    "eom": ("INPUT_NAMES", "STATE_NAMES", "Forces", "derivatives", "forces"),
    "linearize": ("StateSet", "linearize"),
    "model": ("FlightModel", "load_model"),
    "modes": ("ModalAnalysis", "Mode", "modal_analysis", "transmission_zeros"),
    "trim": ("TrimBounds", "TrimPoint", "TrimSolution", "TrimStatus", "solve_trim", "trim"),
})
