"""Spherical Earth and pitch damping in the equations of motion and their Jacobian.

References: the planar flight-path equation over a non-rotating sphere (Vinh, Busemann & Culp,
*Hypersonic and Planetary Entry Flight Mechanics*, 1980, ch. 2) with its exact limits (circular
orbital speed sqrt(mu / r) needs no lift; with no aerodynamic or thrust force, the Kepler
invariants V^2/2 - mu/r and r V cos(gamma) are constant); the winged-cone model of Wang &
Stengel (J. Guid. Control Dyn. 23(4), 2000) with its published CM(q) and trim.
"""

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, derivatives, linearize, load_model, trim
from hypergap.dynamics.eom import eom_jacobian
from hypergap.dynamics.model import EARTH_RADIUS, G0
from hypergap.surrogate.modelfile import ModelFile
from hypergap.surrogate.polynomial import Polynomial
from hypergap.units import FT, SLUG
from hypergap.validation import InputError
from hypergap.vocabulary import EarthModel, VehicleConstants

from .conftest import EXAMPLES, rich_model_file

V_CONE = 15060.0 * FT     # Wang & Stengel (2000): Mach 15 cruise, 110,000 ft
H_CONE = 110000.0 * FT
MU_WS = 1.39e16 * FT**3   # their mu [ft^3/s^2] and Earth radius [ft]
RE_WS = 20903500.0 * FT

P = Polynomial.from_terms
VEH = VehicleConstants(mass=50000.0, pitch_inertia=5.0e6, reference_area=300.0,
                       reference_length=20.0, capture_area=300.0, thrust_offset=0.0)


def _simple(cl_alpha=2.0):
    """CL = cl_alpha alpha, CD = 0.01, CT = 0.02 phi on S, Cm = -0.05 alpha + 0.02 delta_e."""
    coefs = {"CL": P([(cl_alpha, {"alpha": 1})]), "CD": P([(0.01, {})]),
             "Cm": P([(-0.05, {"alpha": 1}), (0.02, {"delta_e": 1})]),
             "CT": P([(0.02, {"phi": 1})])}
    dom = {"alpha": (-0.2, 0.3), "delta_e": (-0.4, 0.4), "phi": (0.0, 2.0)}
    return ModelFile("simple", VEH, coefs, domain=dom)


def test_circular_orbital_speed_needs_no_lift():
    # V = sqrt(mu / r): gravity and the centripetal term V^2 / r cancel in gamma', so level
    # flight trims at zero lift (CL(alpha) = 2 alpha -> alpha = 0) with thrust = drag.
    h = 30000.0
    model = FlightModel.from_model_file(_simple(), earth="spherical")
    r = model.earth_radius + h
    v = np.sqrt(model.gravitational_parameter / r)
    tp = trim(model, v, h)
    assert tp.ok, tp.message
    assert abs(tp.alpha) < 1e-9      # Newton tolerance of the trim solver
    assert tp.phi == pytest.approx(0.5, rel=1e-9)   # CT = CD: 0.02 phi = 0.01
    # and from the equations directly: alpha = 0, L = 0 -> gamma' = 0 to round-off
    f = derivatives(model, [h, v, 0.0, 0.0, 0.0], [0.0, 0.5])
    assert abs(f[2]) < 1e-15 * v / r * 1e3
    # the flat Earth at the same speed needs the full weight: L + T sin(alpha) = m g, i.e.
    # qbar S (2 alpha + 0.01 tan alpha) = m g (tan alpha = alpha to alpha^2 / 3 ~ 1e-6)
    flat = trim(FlightModel.from_model_file(_simple()), v, h)
    qbar = 0.5 * standard_atmosphere(h).density * v * v
    assert flat.alpha == pytest.approx(VEH.mass * G0 / (qbar * VEH.reference_area * 2.01),
                                       rel=1e-5)


def test_lift_required_below_orbital_speed_is_weight_minus_centrifugal_relief():
    # level flight: L + T sin(alpha) = m (mu / r^2 - V^2 / r), solved by hand with brentq
    h, v = 30000.0, 3000.0
    model = FlightModel.from_model_file(_simple(), earth="spherical")
    r = EARTH_RADIUS + h
    need = VEH.mass * (G0 * EARTH_RADIUS**2 / r**2 - v * v / r)
    qbar = 0.5 * standard_atmosphere(h).density * v * v
    qs = qbar * VEH.reference_area
    a = brentq(lambda a: qs * 2.0 * a + qs * 0.01 / np.cos(a) * np.sin(a) - need, -0.1, 0.3,
               xtol=1e-15)
    tp = trim(model, v, h)
    assert tp.alpha == pytest.approx(a, abs=1e-10)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, 80000.0), st.floats(200.0, 9000.0), st.floats(-1.2, 1.2),
       st.floats(-0.5, 0.5))
def test_kepler_invariants_without_forces(h, v, gamma, alpha):
    # No aerodynamic or thrust force: the specific energy V^2/2 - mu/r and the angular momentum
    # r V cos(gamma) of the two-body problem are constant (gamma' = theta' - alpha').
    zero = {k: Polynomial.zero() for k in ("CL", "CD", "Cm", "CT")}
    model = FlightModel(ModelFile("none", VEH, zero), VEH, earth="spherical")
    mu, r = model.gravitational_parameter, model.earth_radius + h
    f = derivatives(model, [h, v, alpha, gamma + alpha, 0.01], [0.0, 0.0])
    gdot = f[3] - f[2]
    energy_rate = v * f[1] + mu / r**2 * f[0]
    momentum_rate = f[0] * v * np.cos(gamma) + r * f[1] * np.cos(gamma) \
        - r * v * np.sin(gamma) * gdot
    assert abs(energy_rate) <= 1e-12 * v * mu / r**2
    assert abs(momentum_rate) <= 1e-12 * r * mu / r**2


@settings(max_examples=25, deadline=None)
@given(st.floats(20000.0, 35000.0), st.floats(1500.0, 3000.0), st.floats(-0.05, 0.1),
       st.floats(-0.1, 0.1), st.floats(-0.05, 0.05))
def test_spherical_earth_tends_to_flat_for_a_large_radius(h, v, alpha, gamma, q):
    # R_E -> infinity with mu = g R_E^2: g(h) -> g and V / r -> 0 (relative change ~ 2 h / R_E)
    mf = rich_model_file()
    flat = FlightModel.from_model_file(mf)
    big = FlightModel.from_model_file(mf, earth="spherical", earth_radius=1e12)
    x, u = [h, v, alpha, gamma + alpha, q], [0.05, 0.5]
    f0, j0 = eom_jacobian(flat, x, u)
    f1, j1 = eom_jacobian(big, x, u)
    # g(h) differs by 2 h / R_E g <= 7e-7 m/s^2 (h <= 35 km) and V / r by <= 3e-9 1/s
    np.testing.assert_allclose(f1, f0, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(j1, j0, rtol=1e-6, atol=1e-9 * np.max(np.abs(j0)))


def _rich_with_damping():
    mf = rich_model_file()
    rates = {"Cm": P([(-0.3, {}), (-2.0, {"alpha": 1}), (0.5, {"mach": -1})]),
             "CL": P([(1.2, {}), (3.0, {"alpha": 1, "mach": -1})])}
    return ModelFile(mf.name, mf.vehicle, mf.coefficients, mf.domain, rate_coefficients=rates)


@pytest.mark.parametrize("earth", list(EarthModel))
@pytest.mark.parametrize("x,u", [
    ([25000.0, 1900.0, 0.03, 0.05, 0.04], [0.05, 0.4]),
    ([30500.0, 2700.0, -0.02, 0.01, -0.08], [-0.1, 0.8]),
])
def test_jacobian_with_damping_and_earth_matches_central_differences(central_jacobian, earth,
                                                                     x, u):
    model = FlightModel.from_model_file(_rich_with_damping(), earth=earth)
    f, jac = eom_jacobian(model, x, u)
    np.testing.assert_allclose(f, derivatives(model, x, u), rtol=1e-14)
    steps = np.array([0.5, 1e-3, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6])
    fd = central_jacobian(lambda z: derivatives(model, z[:5], z[5:]), np.r_[x, u], steps)
    scale = np.max(np.abs(fd), axis=1, keepdims=True)
    # central differences are accurate to ~1e-7 relative here (step^2 truncation, round-off)
    np.testing.assert_allclose(jac / scale, fd / scale, atol=1e-6)
    # the damping is there: dq'/dq = qbar S c Cm_q (c / 2V) / I_y
    rho = standard_atmosphere(x[0]).density
    veh = model.vehicle
    mach = x[1] / standard_atmosphere(x[0]).speed_of_sound
    cm_q = -0.3 - 2.0 * x[2] + 0.5 / mach
    expect = 0.5 * rho * x[1] ** 2 * veh.reference_area * veh.reference_length * cm_q \
        * veh.reference_length / (2 * x[1]) / veh.pitch_inertia
    assert jac[4, 4] == pytest.approx(expect, rel=1e-12)


@pytest.mark.parametrize("earth", list(EarthModel))
def test_winged_cone_pitch_damping_at_trim(earth):
    # Judged: dq'/dq = qbar S c Cm_q (c / 2V) / I_yy with the published
    # CM(q) = (c/2V) q (-6.796 a^2 + 0.3015 a - 0.2289) (Shaughnessy et al. 1990; Wang &
    # Stengel 2000), from the source's US-unit constants and US 1976 density.
    model = load_model(EXAMPLES / "winged_cone.toml", earth=earth)
    tp = trim(model, V_CONE, H_CONE)
    assert tp.ok, tp.message
    a = tp.alpha
    cm_q = -6.796 * a * a + 0.3015 * a - 0.2289
    qbar = 0.5 * standard_atmosphere(H_CONE).density * V_CONE**2
    s, c, iyy = 3603.0 * FT**2, 80.0 * FT, 7.0e6 * SLUG * FT**2
    expect = qbar * s * c * cm_q * (c / (2.0 * V_CONE)) / iyy
    sys = linearize(model, tp)
    assert sys.A[4, 4] == pytest.approx(expect, rel=1e-6)
    assert sys.A[4, 4] < 0.0   # damping
    # at q = 0 the damping does not move the trim (it is proportional to q)
    np.testing.assert_allclose(derivatives(model, tp.state, tp.input)[1:], 0.0, atol=1e-9)


def test_winged_cone_published_trim_with_the_sources_earth_and_atmosphere():
    # Wang & Stengel fly a spherical Earth (mu = 1.39e16 ft^3/s^2, R_E = 20,903,500 ft) and the
    # exponential atmosphere rho = 0.00238 exp(-h / 24,000 ft) slug/ft^3; their cruise trim
    # angle is about 1.8 deg.  Closed form: qbar S (CD tan a + 0.6203 a) = m (mu/r^2 - V^2/r).
    @dataclass(frozen=True, eq=False)
    class ExponentialAtmosphere(FlightModel):
        def atmosphere(self, altitude):
            h = np.asarray(altitude, dtype=float)
            rho = 0.00238 * SLUG / FT**3 * np.exp(-h / (24000.0 * FT))
            return rho, np.asarray(standard_atmosphere(h).speed_of_sound, dtype=float)

    mf = load_model(EXAMPLES / "winged_cone.toml").coefficients
    model = ExponentialAtmosphere(mf, mf.vehicle, domain=mf.domain, earth="spherical",
                                  earth_radius=RE_WS, gravitational_parameter=MU_WS)
    tp = trim(model, V_CONE, H_CONE)
    r = RE_WS + H_CONE
    need = 9375.0 * SLUG * (MU_WS / r**2 - V_CONE**2 / r)
    qs = 0.5 * 0.00238 * SLUG / FT**3 * np.exp(-110000.0 / 24000.0) * V_CONE**2 * 3603 * FT**2

    def cd(a):
        return 0.6450 * a * a + 0.0043378 * a + 0.003772

    a = brentq(lambda a: qs * (cd(a) * np.tan(a) + 0.6203 * a) - need, 0.0, 0.3, xtol=1e-15)
    assert tp.alpha == pytest.approx(a, abs=1e-10)
    assert np.rad2deg(tp.alpha) == pytest.approx(1.8, abs=0.05)  # published: about 1.8 deg
    # with hypergap's own spherical Earth (US 1976 r0, mu = g0 r0^2) and US 1976 density the
    # angle falls from the flat 3.27 deg to about 2.1 deg (the rest is the atmosphere)
    own = trim(load_model(EXAMPLES / "winged_cone.toml", earth="spherical"), V_CONE, H_CONE)
    assert np.deg2rad(2.0) < own.alpha < np.deg2rad(2.3)


def test_earth_model_options_refused_by_name():
    mf = _simple()
    with pytest.raises(InputError, match=r"earth = 'round' is not one of \['flat', "
                                         r"'spherical'\]"):
        FlightModel.from_model_file(mf, earth="round")
    with pytest.raises(InputError, match="earth_radius"):
        FlightModel.from_model_file(mf, earth="spherical", earth_radius=float("nan"))
    with pytest.raises(InputError, match="gravitational_parameter"):
        FlightModel.from_model_file(mf, earth="spherical", gravitational_parameter=-1.0)
    m = FlightModel.from_model_file(mf, earth="spherical")
    assert m.earth is EarthModel.SPHERICAL
    assert float(m.gravity(0.0)) == pytest.approx(G0, rel=1e-15)
    assert float(m.gravity(EARTH_RADIUS)) == pytest.approx(G0 / 4, rel=1e-15)


def test_perturbed_model_keeps_the_earth_and_the_damping():
    # control.Perturbation wraps the coefficients; the Earth model and CM(q) must survive
    from hypergap.flightcontrol import Perturbation

    model = load_model(EXAMPLES / "winged_cone.toml", earth="spherical")
    pm = Perturbation(CL=1.1, CD=0.9).apply(model)
    assert pm.earth is EarthModel.SPHERICAL and pm.rate_dependent
    assert pm.gravitational_parameter == model.gravitational_parameter
    tp = trim(model, V_CONE, H_CONE)
    a0 = linearize(model, tp).A
    a1 = linearize(pm, tp).A
    assert a1[4, 4] == pytest.approx(a0[4, 4], rel=1e-12)  # Cm (and Cm_q) are not scaled
