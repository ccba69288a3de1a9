"""Fixtures of the ``hypergap aero`` tests: the textbook reference solutions (references.py)."""

import importlib.util
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def ref():
    """The module of reference solutions (oblique shock, Taylor-Maccoll)."""
    spec = importlib.util.spec_from_file_location(
        "aero_cli_references", Path(__file__).with_name("references.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
