"""FullModel on a stand-in vehicle: consistency with panel_loads, vectorization, thrust moment."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.aero import Freestream, panel_loads
from hypergap.mesh import Reference
from hypergap.model.full import Q_HAT_STEP, FullModel
from hypergap.validation import InputError

DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def model(vehicle):
    return FullModel(vehicle)


def test_aero_equals_panel_loads_on_deflected_mesh(model, vehicle):
    ref = Reference(60.0, 10.0, moment_point=(5.0, 0.0, 0.0))
    alphas = np.array([-3.0, 0.0, 2.0, 5.0, 8.0]) * DEG
    des = np.array([-20.0, -5.0, 0.0, 10.0, 20.0]) * DEG
    machs = np.array([4.0, 6.0, 7.5, 9.0, 10.0])
    r = model.evaluate(alphas, des, machs, 0.0, 26e3, rates=True)  # analytic rates (default)
    rd = FullModel(vehicle, rate_method="difference").evaluate(alphas, des, machs, 0.0, 26e3,
                                                               rates=True)
    assert model.evaluate(alphas, des, machs, 0.0, 26e3).Cm_q is None
    fs = Freestream.at_altitude(26e3)
    fs = Freestream(fs.pressure, fs.temperature, gas_constant=model.combustion.gas_constant)
    h = Q_HAT_STEP  # the model's one-sided step on the inviscid (pressure) loads
    for i in range(alphas.size):
        kw = dict(reference=ref, mask=vehicle.integration_mask, freestream=fs)
        mesh = vehicle.mesh(des[i])
        pl = panel_loads(mesh, machs[i], alphas[i], **kw)
        assert r.CL[i] == pytest.approx(pl.CL, rel=1e-10, abs=1e-13)
        assert r.CD[i] == pytest.approx(pl.CD, rel=1e-10, abs=1e-13)
        assert r.Cm[i] == pytest.approx(pl.Cm, rel=1e-10, abs=1e-13)
        assert r.CD_friction[i] == pytest.approx(pl.CD_friction, rel=1e-10, abs=1e-13)
        inv = dict(reference=ref, mask=vehicle.integration_mask)
        up = panel_loads(mesh, machs[i], alphas[i], q_hat=h, **inv)
        base = panel_loads(mesh, machs[i], alphas[i], **inv)
        # the same sums in another order: differences of ~1e-16 |C| amplified by 1 / h = 1e4
        assert rd.CL_q[i] == pytest.approx((up.CL - base.CL) / h, rel=1e-8, abs=1e-10)
        assert rd.Cm_q[i] == pytest.approx((up.Cm - base.Cm) / h, rel=1e-8, abs=1e-10)
        # the analytic derivative against a central difference of panel_loads (truncation
        # ~ hc^2 ~ 1e-10 relative, round-off ~ 1e-16 / hc = 1e-11)
        hc = 1e-5
        up = panel_loads(mesh, machs[i], alphas[i], q_hat=hc, **inv)
        dn = panel_loads(mesh, machs[i], alphas[i], q_hat=-hc, **inv)
        assert r.CL_q[i] == pytest.approx((up.CL - dn.CL) / (2 * hc), rel=1e-7, abs=1e-9)
        assert r.Cm_q[i] == pytest.approx((up.Cm - dn.Cm) / (2 * hc), rel=1e-7, abs=1e-9)
    assert np.all(r.aero_valid)
    assert np.all(r.CD_friction > 0.0) and np.all(r.Cm_q < 0.0)


def test_elevon_trailing_edge_down_adds_lift_and_nose_down_moment(model):
    r = model.evaluate(2 * DEG, np.array([-10.0, 0.0, 10.0]) * DEG, 6.0, 0.0, 26e3)
    assert np.all(np.diff(r.CL) > 0)
    assert np.all(np.diff(r.Cm) < 0)  # elevon aft of the CG


def test_vectorized_equals_loop_and_broadcasting(model):
    rng = np.random.default_rng(7)
    n = 9
    a = rng.uniform(-4, 10, n) * DEG
    d = rng.uniform(-20, 20, n) * DEG
    m = rng.uniform(5, 10, n)
    p = rng.uniform(0, 1, n)
    h = rng.uniform(24e3, 30e3, n)
    r = model.evaluate(a, d, m, p, h)
    for i in range(n):
        ri = model.evaluate(a[i], d[i], m[i], p[i], h[i])
        for name in ("CL", "CD", "Cm", "CT", "thrust", "thrust_moment"):
            assert getattr(ri, name) == pytest.approx(getattr(r, name)[i], rel=1e-12, abs=1e-15)
    grid = model.evaluate(a[:, None], d[None, :3], 7.0, 0.5, 27e3)
    assert grid.CL.shape == (n, 3) and grid.coefficients.as_array().shape == (4, n, 3)


@settings(max_examples=20, deadline=None)
@given(a=st.floats(0.5, 12.0), d=st.floats(0.0, 25.0), m=st.floats(3.0, 12.0))
def test_z_symmetric_vehicle_is_odd_in_alpha_and_delta_e(vehicle, a, d, m):
    # the stand-in is symmetric about z = 0 (hinge and CG on it): CL and Cm odd, CD even
    model = FullModel(vehicle)
    r = model.evaluate(np.array([a, -a]) * DEG, np.array([d, -d]) * DEG, m, 0.0, 26e3)
    assert r.CL[0] == pytest.approx(-r.CL[1], rel=1e-9, abs=1e-12)
    assert r.Cm[0] == pytest.approx(-r.Cm[1], rel=1e-9, abs=1e-12)
    assert r.CD[0] == pytest.approx(r.CD[1], rel=1e-9, abs=1e-12)


def test_thrust_moment_not_in_cm_and_sign(model, vehicle):
    phis = np.array([0.0, 0.3, 0.6])
    r = model.evaluate(2 * DEG, 0.0, 8.0, phis, 27e3)
    # aerodynamic coefficients do not depend on the fuel; the three conditions go through
    # vectorized reductions whose summation order may differ by a few ulp between numpy
    # releases (3.5e-18 seen on numpy 2.4), so compare to 1e-12 relative, far below any effect
    for c in (r.CL, r.Cm, r.CD):
        np.testing.assert_allclose(c, c[0], rtol=1e-12, atol=1e-15)
    assert np.all(np.diff(r.thrust) > 0)
    k = model.vehicle_constants
    # thrust line at z = -0.5 m, CG at z = 0: 0.5 m below the CG, nose-up moment
    assert k.thrust_offset == pytest.approx(0.5)
    np.testing.assert_allclose(r.thrust_moment, 0.5 * r.thrust, rtol=1e-14)
    # T = q S_cap CT and M_y = q S c Cm + z_T T (Liu et al. 2023, Eq. 13)
    np.testing.assert_allclose(r.thrust, r.dynamic_pressure * k.capture_area * r.CT, rtol=1e-12)
    np.testing.assert_allclose(
        r.total_pitching_moment,
        r.dynamic_pressure * k.reference_area * k.reference_length * r.Cm + 0.5 * r.thrust,
        rtol=1e-12)
    # r x F for F = (-T, 0, 0) at (x, 0, z_line) about the CG: M_y = (z_line - z_cg)(-T)
    z_line, z_cg = vehicle.flowpath.thrust_line_z, vehicle.mass.cg[2]
    np.testing.assert_allclose(r.thrust_moment, (z_line - z_cg) * (-r.thrust), rtol=1e-14)


def test_curves_match_evaluate(model):
    al = np.linspace(-2, 8, 6) * DEG
    de = np.array([-10.0, 0.0, 10.0]) * DEG
    c = model.curves(4.0, 25.9e3, al, de, phi=0.0)
    assert c.CL.shape == (3, 6)
    r = model.evaluate(al[2], de[1], 4.0, 0.0, 25.9e3)
    assert c.CL[1, 2] == pytest.approx(r.CL, rel=1e-12)
    assert c.CT[1, 2] == pytest.approx(r.CT, rel=1e-12)


def test_invalid_inputs_name_the_field(model):
    with pytest.raises(InputError, match="delta_e"):
        model.evaluate(0.0, 1.0, 6.0, 0.3, 26e3)
    with pytest.raises(InputError, match="mach"):
        model.evaluate(0.0, 0.0, 0.8, 0.3, 26e3)
    with pytest.raises(InputError, match="alpha"):
        model.evaluate(np.ones(3), 0.0, 6.0, 0.3, 26e3)
