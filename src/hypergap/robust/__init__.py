"""Robust-control core: normalized coprime factors, nu-gap, gap metric, NCF stability margin.

Inputs are python-control ``StateSpace``/``TransferFunction`` objects (MIMO, continuous or
discrete) or arrays (static gains).  See ``docs/robust.md`` for methods, sources and validation.
"""

from ._ss import IllPosedError
from .batch import (
    GapMatrix,
    MarginSweep,
    NuGapSweep,
    PointStatus,
    gap_matrix,
    ncf_margins,
    nu_gap_pairs,
    nu_gap_to,
)
from .coprime import CoprimeFactors, normalized_coprime_factors
from .gap import GapMetricResult, NuGapResult, chordal_distance, gap_metric, nu_gap
from .margins import NcfMargin, OptimalNcfMargin, ncf_margin, optimal_ncf_margin
from .norms import HinfNorm, hinf_norm
from .scaling import scale_controller, scale_plant, scale_plants

__all__ = [
    "CoprimeFactors",
    "GapMatrix",
    "GapMetricResult",
    "HinfNorm",
    "IllPosedError",
    "MarginSweep",
    "NcfMargin",
    "NuGapResult",
    "NuGapSweep",
    "OptimalNcfMargin",
    "PointStatus",
    "chordal_distance",
    "gap_matrix",
    "gap_metric",
    "hinf_norm",
    "ncf_margin",
    "ncf_margins",
    "normalized_coprime_factors",
    "nu_gap",
    "nu_gap_pairs",
    "nu_gap_to",
    "optimal_ncf_margin",
    "scale_controller",
    "scale_plant",
    "scale_plants",
]
