"""Plan, LQI and closed-loop ascent on the published winged-cone fit (examples/winged_cone.toml).

Source of the model: Wang & Stengel, J. Guidance Control Dyn. 23(4), 2000 (winged-cone data of
NASA TM-102610); its domain is Mach 12-18, 25-40 km, so the ascent flown here is a short
constant-q climb at the dynamic pressure of its published Mach 15 / 33,528 m cruise.
"""

from pathlib import Path

import numpy as np
import pytest

from hypergap.dynamics import load_model
from hypergap.dynamics.eom import derivatives
from hypergap.dynamics.linearize import StateSet, linearize_arrays
from hypergap.flightcontrol import design_lqi, simulate_ascent
from hypergap.guidance import (
    AscentInfeasible,
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.vocabulary import OperatingPoint

EXAMPLE = Path(__file__).parents[2] / "examples" / "winged_cone.toml"


@pytest.fixture(scope="module")
def cone():
    return load_model(EXAMPLE)


def test_winged_cone_ascent_tracks(cone):
    q0 = OperatingPoint.from_mach(15.0, 33_528.0).dynamic_pressure
    plan = plan_ascent(cone, (ConstantDynamicPressurePhase(q0, 14.9, 15.0),
                              ConstantMachPhase(15.0, 0.99 * q0), CruisePhase(2.0)))
    assert plan.summary[0].altitude_end == pytest.approx(33_528.0, abs=0.5)
    f = derivatives(cone, plan.states, plan.inputs)
    np.testing.assert_allclose(f[:, 1], plan.acceleration, atol=1e-8)
    a, b, c, _ = linearize_arrays(cone, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    assert np.max(np.linalg.eigvals(a).real) > 0.1  # pitch-unstable airframe
    sim = simulate_ascent(cone, plan, design_lqi((a, b, c)), output_dt=0.5)
    assert sim.metrics.meets(altitude_error=50.0, velocity_error=5.0)
    assert sim.metrics.max_phi <= 1.0


def test_winged_cone_runs_out_of_throttle(cone):
    # CT = 0.02576 phi on S: at 3x the cruise dynamic pressure the drag needs phi > 1
    q0 = OperatingPoint.from_mach(15.0, 33_528.0).dynamic_pressure
    with pytest.raises(AscentInfeasible, match="thrust"):
        plan_ascent(cone, (ConstantDynamicPressurePhase(q0, 14.0, 15.0),), thrust_margin=1.0,
                    phi_max=0.3)
