"""The bring-your-own-model example: the winged-cone curve fit of Wang & Stengel (2000)."""

import numpy as np
import pytest
from scipy.optimize import brentq

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import StateSet, derivatives, linearize, modal_analysis, trim
from hypergap.units import FT, SLUG

# Published cruise condition (Wang & Stengel, J. Guid. Control Dyn. 23(4), 2000):
# Mach 15, h = 110,000 ft, V = 15,060 ft/s, gamma = 0.
V_TRIM = 15060.0 * FT
H_TRIM = 110000.0 * FT


def closed_form_trim(h, v, g=9.80665):
    """Level trim of the source's equations, solved by hand (independent of hypergap.trim).

    Thrust = drag gives beta = CD / (0.02576 cos a); the normal balance
    qbar S (CD tan a + 0.6203 a) = m g is one equation in a (thrust referred to S); Cm = 0 gives
    delta_e = -(5.3261e-6 + (0.036617 - 0.0292) a - 0.035 a^2) / 0.0292.
    """
    rho = standard_atmosphere(h).density
    qbar = 0.5 * rho * v * v
    s_ref = 3603.0 * FT**2
    weight = 9375.0 * SLUG * g

    def cd(a):
        return 0.6450 * a * a + 0.0043378 * a + 0.003772

    a = brentq(lambda a: qbar * s_ref * (cd(a) * np.tan(a) + 0.6203 * a) - weight, 0.0, 0.3,
               xtol=1e-15)
    beta = cd(a) / (0.02576 * np.cos(a))
    de = a - (-0.035 * a * a + 0.036617 * a + 5.3261e-6) / 0.0292
    return a, de, beta


def test_example_file_converted_to_si(winged_cone):
    veh = winged_cone.vehicle
    assert veh.mass == pytest.approx(9375.0 * SLUG)
    assert veh.reference_area == pytest.approx(3603.0 * FT**2)
    assert veh.capture_area == veh.reference_area
    assert veh.reference_length == pytest.approx(24.384)


def test_example_trims_at_the_published_condition(winged_cone):
    tp = trim(winged_cone, V_TRIM, H_TRIM)
    assert tp.ok, tp.message
    assert tp.mach == pytest.approx(15.0, abs=0.05)
    a, de, beta = closed_form_trim(H_TRIM, V_TRIM)
    assert tp.alpha == pytest.approx(a, abs=1e-10)
    assert tp.delta_e == pytest.approx(de, abs=1e-10)
    assert tp.phi == pytest.approx(beta, abs=1e-10)
    np.testing.assert_allclose(derivatives(winged_cone, tp.state, tp.input)[1:], 0, atol=1e-9)


def test_example_trim_with_spherical_earth_gravity(winged_cone):
    # The source flies a spherical Earth: at gamma = 0 its flight-path equation has the
    # gravity term (mu / r^2 - V^2 / r) / V, i.e. a flat-Earth g_eff = mu/r^2 - V^2/r with
    # mu = 1.39e16 ft^3/s^2 and R_E = 20,903,500 ft (Wang & Stengel 2000). Trimming with
    # that g reproduces the hand solution with the same g, and lowers alpha towards the
    # published cruise alpha.
    from hypergap.dynamics import FlightModel

    r = (20903500.0 + 110000.0) * FT
    g_eff = 1.39e16 * FT**3 / r**2 - V_TRIM**2 / r
    model = FlightModel(winged_cone.coefficients, winged_cone.vehicle, g=g_eff)
    tp = trim(model, V_TRIM, H_TRIM)
    a, de, beta = closed_form_trim(H_TRIM, V_TRIM, g=g_eff)
    assert tp.alpha == pytest.approx(a, abs=1e-10)
    assert tp.phi == pytest.approx(beta, abs=1e-10)
    assert np.deg2rad(1.5) < tp.alpha < trim(winged_cone, V_TRIM, H_TRIM).alpha
    # the spherical-Earth equations with the same mu and R_E give the same level trim
    sph = FlightModel(winged_cone.coefficients, winged_cone.vehicle, earth="spherical",
                      earth_radius=20903500.0 * FT, gravitational_parameter=1.39e16 * FT**3)
    tps = trim(sph, V_TRIM, H_TRIM)
    assert tps.alpha == pytest.approx(a, abs=1e-10)
    assert tps.delta_e == pytest.approx(de, abs=1e-10)


def test_example_linearizes(winged_cone):
    tp = trim(winged_cone, V_TRIM, H_TRIM)
    sys = linearize(winged_cone, tp, states=StateSet.CONTROL)
    assert sys.nstates == 5 and sys.ninputs == 2 and sys.noutputs == 2
    ma = modal_analysis(sys)
    # pitch-unstable airframe (Cm_alpha > 0 at trim; the published pitch damping CM(q) does
    # not stabilize a static instability): one RHP pole
    assert ma.rhp_poles.size == 1 and ma.short_period.unstable
