"""Lazily loaded package exports (:mod:`hypergap._lazy`): the configuration loads without the
heavy libraries, and every export still resolves to what an eager ``__init__`` bound."""

import subprocess
import sys
import types

import pytest

from hypergap._lazy import lazy_exports


def test_configuration_and_cli_parser_load_without_the_heavy_libraries():
    # the up-to-date check of `hypergap run` needs only these (issue 14: a rerun < 2 s)
    code = ("import sys, hypergap.cli as c, hypergap.pipeline.run, hypergap.pipeline.requirements;"
            "c.build_parser();"
            "print(sorted(m for m in ('control', 'matplotlib', 'scipy.signal', 'dask', "
            "'manifold3d', 'meshio') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_exports_named_like_their_submodule_stay_the_exported_function():
    import hypergap.dynamics.linearize  # noqa: F401  (binds the submodule first)
    import hypergap.dynamics.trim  # noqa: F401
    from hypergap import dynamics

    assert callable(dynamics.trim) and not isinstance(dynamics.trim, types.ModuleType)
    assert callable(dynamics.linearize) and dynamics.linearize.__module__ == \
        "hypergap.dynamics.linearize"
    from hypergap.dynamics import FlightModel
    from hypergap.dynamics.model import FlightModel as Direct

    assert FlightModel is Direct
    assert {"FlightModel", "trim", "linearize"} <= set(dir(dynamics)) and \
        set(dynamics.__all__) <= set(dir(dynamics))


def test_every_declared_export_resolves():
    import hypergap.dynamics
    import hypergap.geometry
    import hypergap.surrogate

    for pkg in (hypergap.dynamics, hypergap.geometry, hypergap.surrogate):
        for name in pkg.__all__:
            assert getattr(pkg, name) is not None, (pkg.__name__, name)


def test_unknown_names_and_bad_declarations_are_refused():
    import hypergap.dynamics

    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        hypergap.dynamics.nonsense  # noqa: B018
    with pytest.raises(TypeError, match="tuple of names"):
        lazy_exports("hypergap.dynamics", {"model": "FlightModel"})
