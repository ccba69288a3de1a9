import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "guidance"))

from toy_vehicle import TOY_VEHICLE, toy_model  # noqa: E402


@pytest.fixture(scope="session")
def toy():
    return toy_model()


@pytest.fixture(scope="session")
def toy_vehicle():
    return TOY_VEHICLE
