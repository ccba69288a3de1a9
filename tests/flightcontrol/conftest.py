import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "guidance"))

from toy_vehicle import toy_model  # noqa: E402


@pytest.fixture(scope="session")
def toy():
    return toy_model()


@pytest.fixture(scope="session")
def toy_plant_and_plan(toy):
    """Linear plant (CONTROL states) at the start of a short constant-q ascent, and the plan."""
    from hypergap.dynamics.linearize import StateSet, linearize_arrays
    from hypergap.guidance import ConstantDynamicPressurePhase, CruisePhase, plan_ascent

    plan = plan_ascent(toy, (ConstantDynamicPressurePhase(95e3, 6.5, 6.6), CruisePhase(5.0)))
    a, b, c, _ = linearize_arrays(toy, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    return (a, b, c), plan
