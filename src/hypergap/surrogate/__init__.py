"""Surrogate modeling: Latin hypercube sampling, IFFD screening, polynomial fits, model files.

The paper's section 2.3 (Liu et al., Appl. Sci. 2023, 13, 5189): an optimized Latin hypercube
(:func:`latin_hypercube`), IFFD screening (:func:`iffd_screening`), polynomial fits with
IFFD-guided term selection (:func:`fit_polynomial`) verified on held-out points
(:func:`fit_metrics`), end to end in :func:`build_surrogate`; the result is a model file
(:class:`ModelFile`, :func:`read_model_file`, :func:`write_model_file`).
"""

from hypergap._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "build": ("SurrogateResult", "SurrogateSettings", "TableRow", "build_surrogate"),
    "candidates": ("DEFAULT_CANDIDATES", "PAPER_EQ20", "PAPER_EQ20_ADDITIVE_H", "CandidateSet"),
    "database": ("SampleDatabase", "build_database"),
    "fit_options": ("FitMethod", "Selection"),
    "fitting": ("PolynomialFit", "fit_polynomial"),
    "metrics": ("FitMetrics", "fit_metrics"),
    "modelfile": ("ModelFile", "read_model_file", "write_model_file"),
    "polynomial": ("Polynomial", "Term"),
    "sampling": ("LatinHypercube", "audze_eglais", "latin_hypercube"),
    "screening": ("ScreeningResult", "iffd_screening"),
})
