"""Gap-margin scheduled controllers along the toy vehicle's ascent, flown nonlinearly."""

import numpy as np
import pytest

from hypergap.analysis.fidelity import loop_plants
from hypergap.analysis.scheduling import schedule_ascent
from hypergap.dynamics import StateSet, TrimBounds
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.flightcontrol import design_lqi, simulate_ascent
from hypergap.guidance import ConstantDynamicPressurePhase, CruisePhase, plan_ascent
from hypergap.robust import ncf_margin, nu_gap, scale_controller
from hypergap.units import DEG
from hypergap.validation import TrimInfeasible

BOUNDS = TrimBounds(alpha=(-2 * DEG, 8 * DEG), delta_e=(-20 * DEG, 20 * DEG), phi=(0.0, 1.2))
DU, DY = [5 * DEG, 0.2], [5.0, DEG, 50.0, DEG, DEG]


@pytest.fixture(scope="module")
def ascent(toy):
    plan = plan_ascent(toy, (ConstantDynamicPressurePhase(95e3, 6.5, 7.2), CruisePhase(10.0)))
    idx = np.unique(np.linspace(0, plan.t.size - 1, 25).round().astype(int))
    lp = loop_plants(toy, plan.velocity[idx], plan.altitude[idx], plan.flight_path_angle[idx],
                     bounds=BOUNDS, input_scale=DU, output_scale=DY,
                     guess=np.stack([plan.alpha[idx], plan.delta_e[idx], plan.phi[idx]], -1))

    def design_at(j):
        k = idx[j]
        a, b, c, _ = linearize_arrays(toy, plan.states[k], plan.inputs[k],
                                      states=StateSet.CONTROL)
        lqi = design_lqi((a, b, c))
        return lqi, scale_controller(lqi.as_system(), DU, DY)

    return plan, idx, lp, design_at


def test_every_sample_is_certified_and_the_margins_are_the_direct_ones(toy, ascent):
    plan, idx, lp, design_at = ascent
    sch = schedule_ascent(plan.t[idx], lp.plants, design_at, safety=0.5)
    cov = sch.coverage
    assert cov.covered and cov.min_margin > 0.5 * cov.ncsm_design.min()
    # spot check one sample against b and nu computed directly (Vinnicombe 2001, Thm 3.8)
    j = len(idx) - 1
    i = cov.design_indices[cov.active[j]]
    _, k = design_at(i)
    direct = ncf_margin(lp.plants[i], k).value - nu_gap(lp.plants[i], lp.plants[j]).upper
    assert cov.certified_margin[j] == pytest.approx(direct, abs=1e-5)  # H-inf tolerances
    # a stricter safety needs at least as many controllers
    strict = schedule_ascent(plan.t[idx], lp.plants, design_at, safety=0.8)
    assert len(strict.controllers) >= len(sch.controllers)
    # flown with switching: tracks the plan (the report's requirements: < 50 m, < 5 m/s)
    sim = simulate_ascent(toy, plan, strict.switched, output_dt=1.0)
    assert sim.completed and sim.metrics.meets(50.0, 5.0)
    np.testing.assert_allclose(strict.design_times, plan.t[idx][list(
        strict.coverage.design_indices)])


def test_missing_first_plant_is_refused(ascent):
    plan, idx, lp, design_at = ascent
    with pytest.raises(TrimInfeasible, match="first ascent sample"):
        schedule_ascent(plan.t[idx], [None] + lp.plants[1:], design_at)
