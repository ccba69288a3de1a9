"""The model file: a TOML description of a polynomial aero-propulsive model.

The surrogate stage writes it, the flight-model stage reads it, and a user can write one by hand
for a published curve fit.  The format (``format = "hypergap-model/2"``; version 1 files,
which have no rate variable, still load; a model with a local corridor correction is written
as ``"hypergap-model/3"``) is documented with a full example in
``docs/model-file.md``.  This module gathers the public names of its three parts:

* :mod:`hypergap.surrogate.modelfile_format`: :class:`ModelFile` (the content, its evaluation
  with the rate variable ``q_hat``) and the format's names and domain limits;
* :mod:`hypergap.surrogate.modelfile_read`: parsing (``tomllib`` only, never evaluated; errors
  name the line and the key);
* :mod:`hypergap.surrogate.modelfile_write`: the hand-written TOML writer (atomic, exact
  ``repr`` floats).
"""

from hypergap.surrogate.modelfile_format import (
    DOMAIN_LIMITS,
    FORMAT,
    FORMAT_CORRECTION,
    FORMATS,
    RATE_VARIABLE,
    ModelFile,
)
from hypergap.surrogate.modelfile_read import loads_model_file, read_model_file
from hypergap.surrogate.modelfile_write import dumps_model_file, write_model_file

__all__ = ["DOMAIN_LIMITS", "FORMAT", "FORMAT_CORRECTION", "FORMATS", "RATE_VARIABLE",
           "ModelFile", "read_model_file", "write_model_file", "dumps_model_file",
           "loads_model_file"]
