"""Pitch damping of the default vehicle's full model, and its path into the flight model.

References:
- Ackeret's linearized supersonic theory: a thin surface inclined by theta carries
  Delta Cp = 4 theta / beta, beta = sqrt(M^2 - 1) (Anderson, *Modern Compressible Flow*, 3rd ed.,
  2003, ch. 9, linearized supersonic flow).  Applied strip by strip to the planform b(x) of a
  vehicle pitching at q about x_h (local incidence theta(x) = q (x - x_h) / V
  = 2 q_hat (x - x_h) / c), it gives CL_q = 8 / (beta S c) int b (x - x_h) dx and
  Cm_q = -8 / (beta S c^2) int b (x - x_h)^2 dx; for
  a rectangular plate these are the classic CL_q = 4 / beta, Cm_q = -8 / (3 beta) about the
  leading edge and Cm_q = -2 / (3 beta) about mid-chord (Miles, *The Potential Theory of
  Unsteady Supersonic Flow*, 1959; the values of issue #15).
- The rigid-body pitch equation q' = M_y / I_yy with M_y = q_bar S c (Cm + Cm_q q c / (2 V))
  (Etkin & Reid, *Dynamics of Flight*, 3rd ed., ch. 5), so dq'/dq = q_bar S c Cm_q (c / 2V) / I_yy
  at a trim.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, TrimBounds, TrimStatus, linearize, solve_trim
from hypergap.model import FullModel
from hypergap.pipeline.surrogate_stage import database_function
from hypergap.surrogate.build import SurrogateSettings, build_surrogate
from hypergap.surrogate.modelfile import dumps_model_file, loads_model_file
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.vocabulary import VARIABLES

DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def model():
    return FullModel.from_config(None)


def _strip_theory(model: FullModel, mach: float) -> tuple[float, float]:
    """Ackeret strip-theory CL_q, Cm_q of the vehicle's planform about its CG (module doc):
    the planform is the downward-facing integrated faces projected on the x-y plane."""
    mesh = model.vehicle.mesh(0.0)
    lower = np.asarray(model.vehicle.integration_mask, dtype=bool) & (mesh.normals[:, 2] < 0.0)
    proj = mesh.areas[lower] * -mesh.normals[lower, 2]            # b(x) dx per face [m^2]
    arm = mesh.centroids[lower, 0] - model.cg[0]                  # x - x_h [m], x aft
    beta = np.sqrt(mach * mach - 1.0)
    s, c = model.reference.area, model.reference.length
    return (8.0 / (beta * s * c) * float(np.sum(proj * arm)),
            -8.0 / (beta * s * c * c) * float(np.sum(proj * arm * arm)))


def test_cm_q_at_mach6_is_damping_near_strip_theory(model):
    r = model.rate_derivatives(2.0 * DEG, 0.0, 6.0)
    _, cm_est = _strip_theory(model, 6.0)
    assert bool(r.valid)
    assert float(r.Cm_q) < 0.0 and cm_est < 0.0
    # within a factor of 2: strip theory ignores the tips, the body's thickness and the
    # tangent-wedge / Prandtl-Meyer slopes dCp/dtheta at the local incidence (at Mach 6 and
    # alpha = 2 deg they exceed 2 / beta on the windward side, fall below it on the lee side)
    assert 0.5 < float(r.Cm_q) / cm_est < 2.0
    # (CL_q is not compared: strip theory's uniform slope gives +0.044, the panels -0.044; the
    # steep forebody compression surfaces ahead of the CG outweigh the aft ones,
    # docs/pitch-damping.md)


@settings(max_examples=8, deadline=None)
@given(alpha=st.floats(-2.0, 8.0), delta_e=st.floats(-20.0, 20.0), mach=st.floats(4.0, 12.0),
       phi=st.floats(0.0, 1.0), altitude=st.floats(20e3, 35e3))
def test_the_two_rate_paths_agree_and_ignore_phi_and_altitude(model, alpha, delta_e, mach, phi,
                                                              altitude):
    # evaluate(rates=True) reuses the viscous evaluation's pressure loads; rate_derivatives
    # computes them inviscid: the same numbers (the friction is not part of the rates), up to
    # the order of the sums (~1e-16 |C| / Q_HAT_STEP)
    a, d = alpha * DEG, delta_e * DEG
    full = model.evaluate(a, d, mach, phi, altitude, rates=True)
    rates = model.rate_derivatives(a, d, mach)
    assert float(full.Cm_q) == pytest.approx(float(rates.Cm_q), rel=1e-9, abs=1e-11)
    assert float(full.CL_q) == pytest.approx(float(rates.CL_q), rel=1e-9, abs=1e-11)


def test_linearized_pitch_damping_at_the_mach6_trim(model):
    flight = FlightModel.from_full_model(model)
    assert flight.rate_dependent
    h = 25e3
    atm = standard_atmosphere(h)
    v = 6.0 * float(atm.speed_of_sound)
    bounds = TrimBounds(alpha=(-4.0 * DEG, 15.0 * DEG), delta_e=(-30.0 * DEG, 30.0 * DEG),
                        phi=(0.0, 2.0))
    sol = solve_trim(flight, np.array([v]), np.array([h]), bounds=bounds)
    assert sol.status[0] is TrimStatus.OK, sol.message[0]
    tp = sol.point(0)
    rates = model.rate_derivatives(tp.alpha, tp.delta_e, 6.0)
    k = model.vehicle_constants
    qbar = 0.5 * float(atm.density) * v * v
    c2v = k.reference_length / (2.0 * v)
    sys = linearize(flight, tp)
    # tolerance 1e-6: the Jacobian's q column is analytic in dC/dq_hat (hypergap.dynamics.eom);
    # only the rounding of the sums remains
    expect_q = qbar * k.reference_area * k.reference_length * float(rates.Cm_q) * c2v \
        / k.pitch_inertia
    assert sys.A[4, 4] == pytest.approx(expect_q, rel=1e-6)
    assert sys.A[4, 4] < 0.0
    # alpha' = q - gamma', gamma' gains q_bar S CL_q (c / 2V) q / (m V)
    expect_a = 1.0 - qbar * k.reference_area * float(rates.CL_q) * c2v / (k.mass * v)
    assert sys.A[2, 4] == pytest.approx(expect_a, rel=1e-6)
    # without the damping (a rate-independent wrapper of the same model) only M_q changes
    class Plain:
        vehicle_constants = model.vehicle_constants

        def evaluate(self, *args):
            return model.evaluate(*args)

    undamped = linearize(FlightModel.from_full_model(Plain()), tp)
    assert undamped.A[4, 4] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(np.delete(sys.A, 4, axis=1), np.delete(undamped.A, 4, axis=1),
                               rtol=1e-9, atol=1e-12)


def test_surrogate_rate_fits_against_the_full_model_at_held_out_points(model):
    # the run's database function (rates=True) through the surrogate build into the model file
    # (format 2, q_hat terms), compared with FullModel.rate_derivatives at fresh points
    bounds = {"alpha": (0.0, 4.0 * DEG), "delta_e": (-10.0 * DEG, 10.0 * DEG),
              "mach": (6.0, 8.0), "phi": (0.2, 0.8), "altitude": (24e3, 28e3)}
    s = SurrogateSettings(n_samples=60, n_validation=30, screening_iterations=8, n_bootstrap=20,
                          seed=3, compare_paper=False)
    res = build_surrogate(database_function(model), bounds, s)
    mf = loads_model_file(dumps_model_file(res.model_file(model.vehicle_constants)))
    assert mf.has_rate_terms
    rows = {r.coefficient: r for r in res.table}
    assert {"CL_q", "Cm_q"} <= set(rows)
    x = latin_hypercube(25, np.array([bounds[v] for v in VARIABLES]), seed=11).points
    ref = model.rate_derivatives(x[:, 0], x[:, 1], x[:, 2])
    fit = mf.rate_derivatives(*x.T)
    # the paper's VAF (Liu et al. 2023, Eq. 21) at fresh points; CL_q and Cm_q are smooth in
    # (alpha, delta_e, Mach) over this box: measured 99.97 % and 99.9993 % (max relative error
    # 3.5 % and 0.7 %); the bounds leave a margin of about 5x in the unexplained variance
    for k, name, y, least in ((0, "CL_q", ref.CL_q, 99.8), (2, "Cm_q", ref.Cm_q, 99.99)):
        err = fit[k] - y
        vaf = 100.0 * (1.0 - np.sum(err**2) / np.sum(y**2))
        assert vaf >= least, (name, vaf)
        assert rows[name].vaf >= least, (name, rows[name].vaf)   # the held-out row agrees


def test_analytic_rates_are_the_limit_of_the_one_sided_difference(model, monkeypatch):
    """The default vehicle's analytic CL_q, Cm_q (closed-form dCp/dq_hat, the default rate
    method) against the one-sided difference of the rotating-panel loads (the reference
    method, ``rate_method="difference"``): a one-sided difference errs by h C''/2 + O(h^2)
    (Taylor), so where the loads are smooth in q_hat its deviation from the exact derivative
    shrinks tenfold from h = 1e-4 to 1e-5 (to 1 %), and at the model's h = 1e-4 it is the
    difference's truncation, below 5e-4 |Cm_q| (measured 2e-6 .. 3.5e-4).  At alpha = 2 deg,
    delta_e = 5.7 deg, Mach 5 a panel changes branch within the step (the ratio is 9.5 for
    CL_q and 22 for Cm_q): there only the bound is checked."""
    import hypergap.model.full as full_module

    a = np.array([2.0, 2.0, 0.0, 4.0, 1.0, 6.0, -1.0, 3.0]) * DEG
    d = np.array([0.0, 5.7, 10.0, -10.0, 20.0, 0.0, -5.0, 15.0]) * DEG
    m = np.array([6.0, 5.0, 8.0, 10.0, 7.0, 9.0, 5.5, 6.5])
    exact = model.rate_derivatives(a, d, m)
    assert model.rate_method.value == "analytic"
    ref = FullModel(model.vehicle, rate_method="difference")
    dev = {}
    for h in (1e-4, 1e-5):
        monkeypatch.setattr(full_module, "Q_HAT_STEP", h)
        r = ref.rate_derivatives(a, d, m)
        dev[h] = (r.CL_q - exact.CL_q, r.Cm_q - exact.Cm_q)
    smooth = np.ones(a.size, dtype=bool)
    smooth[1] = False  # the branch switch within the step (docstring)
    scale = np.abs(exact.Cm_q)
    for k in range(2):
        assert np.all(np.abs(dev[1e-4][k]) <= 5e-4 * scale)
        ratio = dev[1e-4][k][smooth] / dev[1e-5][k][smooth]
        assert np.all(np.abs(ratio - 10.0) <= 0.1)
