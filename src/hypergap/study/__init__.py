"""``hypergap study``: control-centric trade studies over the vehicle's parameters on Dask.

Layer: above :mod:`hypergap.pipeline` (whose stage functions each sample runs), below
:mod:`hypergap.cli`.  See ``docs/study.md``.
"""

from hypergap.study.config import Method, Metric, StudyConfig, load_study_config
from hypergap.study.run import StudySummary, run_study

__all__ = ["Method", "Metric", "StudyConfig", "StudySummary", "load_study_config",
           "run_study"]
