"""Packages whose public names load on first use (PEP 562 module ``__getattr__``).

``import hypergap.dynamics.model`` runs ``hypergap/dynamics/__init__.py`` first; when that file
imports every submodule, a light one cannot be imported without the heavy ones (python-control,
which loads scipy.signal and matplotlib.pyplot, costs about 2 s).  A package that declares its
exports with :func:`lazy_exports` imports a submodule only when one of its names is used, so
``from hypergap.dynamics import FlightModel`` and ``hypergap.dynamics.FlightModel`` work as
before while ``hypergap.config`` and the up-to-date check of ``hypergap run`` stay light.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Mapping

__all__ = ["lazy_exports"]

_WHERE = "_lazy_exports"


class _LazyPackage(types.ModuleType):
    """A package module whose exports (``__dict__[_WHERE]``: name -> submodule) load on use."""

    def __getattr__(self, name: str) -> object:  # called only for a name not yet bound
        where = self.__dict__[_WHERE]
        if name in where:
            value = getattr(importlib.import_module(where[name]), name)
            self.__dict__[name] = value
            return value
        try:
            return importlib.import_module(f"{self.__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{self.__name__}.{name}":
                raise
        raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")

    def __setattr__(self, name: str, value: object) -> None:
        # Importing the submodule ``package.trim`` binds the package attribute ``trim`` to the
        # module; when ``trim`` is also an export (the function of that submodule), keep the
        # export, as the eager ``from package.trim import trim`` of an ``__init__`` would.
        where = self.__dict__.get(_WHERE, {})
        if (name in where and isinstance(value, types.ModuleType)
                and value.__name__ == f"{self.__name__}.{name}" == where[name]):
            value = getattr(value, name)
        super().__setattr__(name, value)

    def __dir__(self) -> list[str]:
        return sorted(set(self.__dict__[_WHERE]) | set(self.__dict__))


def lazy_exports(package: str, exports: Mapping[str, tuple[str, ...]]) -> list[str]:
    """Make ``package`` load its exports on first use; returns its ``__all__``.

    Parameters
    ----------
    package : str
        The package's ``__name__`` (call this from its ``__init__``).
    exports : mapping of str to tuple of str
        Submodule (relative to the package) -> the public names it defines.

    Returns
    -------
    list of str
        The exported names, sorted (the package's ``__all__``).

    Notes
    -----
    A name is imported from its submodule on first use and then kept in the package's
    namespace; ``package.submodule`` imports the submodule on attribute access.  A submodule
    named like one of its exports (``hypergap.dynamics.trim`` defines ``trim``) leaves the
    export bound to the package name, as an eager import would.
    """
    if any(isinstance(names, str) for names in exports.values()):
        raise TypeError(f"{package}: each submodule's exports must be a tuple of names")
    module = sys.modules[package]
    module.__dict__[_WHERE] = {name: f"{package}.{sub}" for sub, names in exports.items()
                               for name in names}
    module.__class__ = _LazyPackage
    return sorted(module.__dict__[_WHERE])
