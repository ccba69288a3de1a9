"""FullModel on the default vehicle: panel-load consistency, elevon kinematics, trim feasibility."""

from __future__ import annotations

import numpy as np
import pytest

from hypergap.aero import Freestream, panel_loads
from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, TrimBounds, TrimStatus, linearize, solve_trim
from hypergap.model import FullModel
from hypergap.propulsion import EngineFlag, scramjet_performance

DEG = np.pi / 180.0
# the paper's Table 2 trim points (Liu et al. 2023): Mach 6..10 at 25..29 km
TABLE2_MACH = np.array([6.0, 7.0, 8.0, 9.0, 10.0])
TABLE2_ALT = np.array([25e3, 26e3, 27e3, 28e3, 29e3])


@pytest.fixture(scope="module")
def model():
    return FullModel.from_config(None)


def test_constants_and_thrust_offset(model):
    k = model.vehicle_constants
    v = model.vehicle
    assert k.capture_area == v.flowpath.capture_area
    assert k.thrust_offset == pytest.approx(v.mass.cg[2] - v.flowpath.thrust_line_z)
    assert model.n_moving_panels > 0 and model.n_fixed_panels > 1000
    np.testing.assert_allclose(v.deflected_vertices(0.0)[0], v.mesh(0.0).vertices[
        v.moving_vertices], atol=1e-12)


def test_model_equals_panel_loads_on_the_deflected_mesh(model):
    v = model.vehicle
    des = np.array([-20.0, 0.0, 7.5, 20.0]) * DEG
    alphas = np.array([1.0, -2.0, 4.0, 6.0]) * DEG
    machs = np.array([4.0, 6.0, 8.0, 10.0])
    r = model.evaluate(alphas, des, machs, 0.0, 26e3)
    fs = Freestream.at_altitude(26e3)
    fs = Freestream(fs.pressure, fs.temperature, gas_constant=model.combustion.gas_constant)
    for i in range(des.size):
        pl = panel_loads(v.mesh(des[i]), machs[i], alphas[i], reference=model.reference,
                         mask=v.integration_mask, freestream=fs, viscous=model.viscous,
                         components=v.surface_parts)  # running lengths per shell of origin
        assert r.CL[i] == pytest.approx(pl.CL, rel=1e-9, abs=1e-12)
        assert r.CD[i] == pytest.approx(pl.CD, rel=1e-9, abs=1e-12)
        assert r.Cm[i] == pytest.approx(pl.Cm, rel=1e-9, abs=1e-12)
        assert r.CD_friction[i] == pytest.approx(pl.CD_friction, rel=1e-9, abs=1e-12)
        assert r.Cm_friction[i] == pytest.approx(pl.friction.Cm, rel=1e-9, abs=1e-12)


def test_friction_share_of_drag_at_mach6_25km(model):
    """Issue #15: at Mach 6 / 25 km, alpha = 2 deg, CD_friction is 10-40 % of the total CD
    (a reference-temperature hand estimate gives 17-19 % of the pressure drag at the Table 2
    trims, i.e. ~15 % of the total; the range allows the transition and wall-temperature
    choices)."""
    r = model.evaluate(2.0 * DEG, 0.0, 6.0, 0.5, 25e3, rates=True)
    share = float(r.CD_friction / r.CD)
    assert 0.10 <= share <= 0.40
    assert r.CL_q is not None and r.Cm_q is not None
    assert float(r.Cm_q) < 0.0  # pitch damping


def test_default_vehicle_trims_over_the_paper_envelope(model):
    # level flight at the Table 2 points, solved by the one trim (hypergap.dynamics) on the full
    # model without a guess (ranked lattice starts): alpha in (0, 6) deg, |delta_e| <= 20 deg,
    # phi < 1 and below the choking limit, statically unstable (dCm/dalpha > 0 about the CG) so
    # that the short period without pitch damping is a +- real pair (Liu et al. 2023,
    # section 5.1; Etkin & Reid, *Dynamics of Flight*, 3rd ed., section 6.4).
    flight = FlightModel.from_full_model(model)
    v = TABLE2_MACH * standard_atmosphere(TABLE2_ALT).speed_of_sound
    bounds = TrimBounds(alpha=(-4.0 * DEG, 15.0 * DEG), delta_e=(-30.0 * DEG, 30.0 * DEG),
                        phi=(0.0, 2.0))
    sol = solve_trim(flight, v, TABLE2_ALT, bounds=bounds)
    assert all(s is TrimStatus.OK for s in sol.status), list(sol.message)
    a, de, phi = sol.alpha, sol.delta_e, sol.phi
    assert np.all((a > 0.0) & (a < 6.0 * DEG))
    assert np.all(np.abs(de) <= 20.0 * DEG)
    r = model.evaluate(a, de, TABLE2_MACH, phi, TABLE2_ALT)
    assert np.all((phi > 0.0) & (phi < 1.0) & (phi < r.propulsion.limiting_phi.reshape(-1)))
    assert np.all((r.propulsion_flags.reshape(-1)
                   & (EngineFlag.UNSTART | EngineFlag.THERMALLY_CHOKED)) == 0)
    da = 1e-4
    cm_alpha = (model.evaluate(a + da, de, TABLE2_MACH, phi, TABLE2_ALT).Cm
                - model.evaluate(a - da, de, TABLE2_MACH, phi, TABLE2_ALT).Cm) / (2 * da)
    assert np.all(cm_alpha > 0.0)
    for i in range(TABLE2_MACH.size):
        jac = linearize(flight, sol.point(i)).A
        # the alpha-q block without pitch damping: [[Z_a, 1], [M_a, 0]]
        sp = np.linalg.eigvals(np.array([[jac[2, 2], 1.0], [jac[4, 2], 0.0]]))
        assert np.all(np.abs(sp.imag) < 1e-12)
        assert sp.real.max() > 0.0 > sp.real.min()


def test_design_point_is_shock_on_lip(model):
    # the geometry places the ramp shocks on the cowl lip at (design Mach, design alpha): the
    # engine's lip-streamline trace must capture exactly S_cap there, and spill below it
    fp = model.flowpath
    r = scramjet_performance(fp, np.array([fp.design_mach, 6.0]), fp.design_alpha, 0.5, 27e3)
    assert r.capture_ratio[0] == pytest.approx(1.0, rel=1e-9)
    assert r.capture_ratio[1] < 1.0 and r.flags[1] & EngineFlag.SPILLAGE
    # captured stream tube in the lip plane vs the geometric A1 (definitions differ slightly)
    assert r.stations.area[1, 0] == pytest.approx(fp.inlet_area, rel=0.03)
