"""Analytic pitch-rate derivatives of the panel loads (RateMethod.ANALYTIC, issue 14 / 15):
the thin-plate linear-theory limits and agreement with differences of ``panel_loads``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hypergap.aero import (
    PanelFlag,
    PanelGroup,
    PanelMethod,
    RateMethod,
    chunked_loads,
    freestream_direction,
    local_inclination,
    panel_loads,
)
from hypergap.aero.primitives import ellipsoid, flat_plate
from hypergap.gasdynamics import max_deflection_angle
from hypergap.mesh import Reference
from hypergap.validation import InputError

DEG = math.pi / 180.0


def _ref(chord=1.0, x0=0.0):
    return Reference(area=chord * chord, length=chord, moment_point=(x0, 0.0, 0.0))


def _rates(mesh, mach, alpha, ref, method=PanelMethod.TANGENT_WEDGE_PM,
           rates=RateMethod.ANALYTIC, step=None):
    """(CL_q, Cm_q) of ``mesh`` at one condition through the shared chunked kernel."""
    group = PanelGroup.fixed(mesh.normals, mesh.areas, mesh.centroids, ref)
    a = np.array([alpha])
    sums = chunked_loads(group, freestream_direction(a), np.array([mach]), 1.4, method, ref,
                         chunk_elements=1 << 16, rates=rates, rate_step=step)
    c = sums.rate[0]
    return -c[0] * math.sin(alpha) + c[2] * math.cos(alpha), c[4], bool(sums.failed[0])


@pytest.mark.parametrize("mach", [3.0, 4.5, 6.0, 8.0, 10.0])
def test_flat_plate_analytic_rates_match_linear_theory(mach):
    """Thin flat plate, linear (Ackeret) theory (Bisplinghoff, Ashley & Halfman,
    *Aeroelasticity*, 1955, ch. 5; Ashley & Landahl, *Aerodynamics of Wings and Bodies*, 1965):
    with q_hat = q c / (2 V), Cm_q = -2/(3 beta) about mid-chord, CL_q = 4/beta and
    Cm_q = -8/(3 beta) about the leading edge, beta = sqrt(M^2 - 1).  Through the analytic
    path: at alpha = 0 every face is PARALLEL and gets dCp/dtheta = 2/beta (the tangent-wedge
    and expansion limits); 100 strips (centroid quadrature ~ 1/(4 n^2)).  Tolerance 1 %."""
    beta = math.sqrt(mach * mach - 1.0)
    plate = flat_plate(1.0, 1e-4, 1.0, n_chord=100)
    _, cmq_mid, _ = _rates(plate, mach, 0.0, _ref(1.0, 0.5))
    clq_le, cmq_le, failed = _rates(plate, mach, 0.0, _ref(1.0, 0.0))
    assert not failed
    assert cmq_mid == pytest.approx(-2.0 / (3.0 * beta), rel=0.01)
    assert clq_le == pytest.approx(4.0 / beta, rel=0.01)
    assert cmq_le == pytest.approx(-8.0 / (3.0 * beta), rel=0.01)


SPHEROID = ellipsoid((4.0, 1.0, 0.7), subdivisions=3)


@settings(max_examples=25, deadline=None)
@given(mach=st.floats(1.5, 25.0), alpha=st.floats(-15.0, 15.0),
       x0=st.floats(-3.0, 3.0), method=st.sampled_from(list(PanelMethod)))
def test_analytic_rates_equal_central_difference_of_panel_loads(mach, alpha, x0, method):
    """Invariant: the closed-form dC/dq_hat equals a central difference of the rotating-panel
    ``panel_loads`` (whose kernels nobody changed) on a spheroid covering every branch
    (shock, detached Newtonian, expansion, vacuum, shadow), wherever no panel changes branch
    within the step (every panel keeps its flag, and none is near detachment: away from the
    switches, where the loads are not differentiable).  Step 1e-6: truncation ~1e-12,
    round-off ~1e-16 |C| / 1e-6 = 1e-10, hence 1e-7 of the scale |C_q| + |C| (C_q can cross
    0)."""
    ref = _ref(2.0, x0)
    a = alpha * DEG
    h = 1e-6
    kw = dict(reference=ref, method=method, return_cp=True)
    up = panel_loads(SPHEROID, mach, a, q_hat=h, **kw)
    dn = panel_loads(SPHEROID, mach, a, q_hat=-h, **kw)
    base = panel_loads(SPHEROID, mach, a, **kw)
    assume(np.array_equal(up.method_flags, dn.method_flags))
    assume(np.array_equal(up.method_flags, base.method_flags))
    # and no attached-shock panel within 1e-2 rad of detachment, where dCp/dtheta has a
    # square-root singularity and the difference's truncation error grows like h^2 / gap^2.5
    theta = local_inclination(SPHEROID.normals, freestream_direction(a))
    shock = base.method_flags == PanelFlag.WINDWARD_SHOCK
    assume(not np.any(theta[shock] > max_deflection_angle(mach) - 1e-2))
    clq, cmq, failed = _rates(SPHEROID, mach, a, ref, method)
    assert not failed
    for got, hi, lo, c in ((clq, up.CL, dn.CL, base.CL), (cmq, up.Cm, dn.Cm, base.Cm)):
        want = float(hi - lo) / (2 * h)
        assert abs(got - want) <= 1e-7 * (abs(want) + abs(float(c)))


def test_difference_method_is_the_one_sided_difference():
    """RateMethod.DIFFERENCE is (C(q_hat = step) - C(0)) / step of ``panel_loads`` (the same
    sums in another order: ~1e-16 |C| / step)."""
    ref = _ref(2.0, 0.5)
    step = 1e-4
    clq, cmq, _ = _rates(SPHEROID, 6.0, 3 * DEG, ref, rates=RateMethod.DIFFERENCE, step=step)
    up = panel_loads(SPHEROID, 6.0, 3 * DEG, reference=ref, q_hat=step)
    base = panel_loads(SPHEROID, 6.0, 3 * DEG, reference=ref)
    assert clq == pytest.approx(float(up.CL - base.CL) / step, rel=1e-9, abs=1e-11)
    assert cmq == pytest.approx(float(up.Cm - base.Cm) / step, rel=1e-9, abs=1e-11)


def test_rate_options_are_checked():
    ref = _ref()
    with pytest.raises(InputError, match="rate_step"):
        _rates(SPHEROID, 6.0, 0.0, ref, rates=RateMethod.DIFFERENCE, step=None)
    with pytest.raises(InputError, match="rate_step"):
        _rates(SPHEROID, 6.0, 0.0, ref, rates=RateMethod.DIFFERENCE, step=float("nan"))
    with pytest.raises(InputError, match="rate_method"):
        RateMethod.coerce("central")
    assert RateMethod.coerce("Analytic") is RateMethod.ANALYTIC
