"""The declared options of the polynomial fits: the held-out VAF target, the least-squares
solver and the term selection (shared by the run configuration, the CLI and
:func:`hypergap.surrogate.fitting.fit_polynomial`; no numerics, so the configuration loads
without scipy)."""

from __future__ import annotations

import enum

from hypergap.options import Kind, Option

__all__ = ["TARGET_VAF", "FitMethod", "Selection"]


#: The one declaration of the held-out VAF target (config ``surrogate.target_vaf``, the CLI's
#: ``--target-vaf``, :class:`~hypergap.surrogate.build.SurrogateSettings` and
#: :func:`fit_polynomial` take their default from it) [%].
TARGET_VAF = Option("target_vaf", Kind.FLOAT, 99.9, 50.0, 100.0, "held-out VAF target [%]")


class FitMethod(enum.Enum):
    """Solver of the linear least-squares problem."""

    LSTSQ = "lstsq"                 #: SVD-based linear least squares
    TRUST_REGION = "trust-region"   #: scipy.optimize.least_squares, method 'trf'


class Selection(enum.Enum):
    """Term selection strategy."""

    RANKED = "ranked"    #: groups in IFFD-importance order, best term first (the paper's way)
    GREEDY = "greedy"    #: best held-out improvement at each step
    ALL = "all"          #: every candidate term, no selection
