"""The ascent figures render from a short simulated toy ascent; the plan figure draws geometric
altitude and labels its limit lines (issue 14)."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[1] / "guidance"))

from toy_vehicle import toy_model  # noqa: E402

from hypergap.dynamics.linearize import StateSet, linearize_arrays  # noqa: E402
from hypergap.flightcontrol import ActuatorLimits, design_lqi, simulate_ascent  # noqa: E402
from hypergap.guidance import (  # noqa: E402
    ConstantDynamicPressurePhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.report.ascent_plots import (  # noqa: E402
    ascent_figure,
    ascent_plan_figure,
    ascent_plan_plot,
)
from hypergap.report.figures import image_format, plt  # noqa: E402


def _plan():
    return plan_ascent(toy_model(), (ConstantDynamicPressurePhase(95e3, 6.5, 6.52),
                                     CruisePhase(1.0)))


def test_ascent_figures_render():
    m = toy_model()
    plan = _plan()
    a, b, c, _ = linearize_arrays(m, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    sim = simulate_ascent(m, plan, design_lqi((a, b, c)), output_dt=0.5)
    for data in (ascent_figure(sim, plan, actuator=ActuatorLimits()), ascent_plan_figure(plan)):
        image_format(data)  # PNG or SVG, whichever is lighter; raises otherwise
        assert 10_000 < len(data) < 1_500_000


def test_ascent_plan_draws_geometric_altitude_and_labelled_limits():
    plan = _plan()
    fig = ascent_plan_plot(plan)
    path_ax = fig.axes[0]
    assert "geometric" in path_ax.get_ylabel()
    y = np.concatenate([ln.get_ydata() for ln in path_ax.get_lines()])
    # geometric h, not geopotential H: they differ by h^2 / R_E (~90 m at 30 km, USSA 1976)
    np.testing.assert_allclose(np.sort(y), np.sort(plan.altitude / 1e3), rtol=0, atol=1e-9)
    labels = {t.get_text() for ax in fig.axes if ax.get_legend()
              for t in ax.get_legend().get_texts()}
    assert {"γ' limits", "φ max"} <= labels
    plt.close(fig)
