"""Viscous panel loads and pitch-rate derivatives of panel_loads."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypergap.aero import (
    Freestream,
    ViscousSettings,
    flat_plate_skin_friction,
    panel_loads,
)
from hypergap.aero.primitives import flat_plate
from hypergap.mesh import Reference
from hypergap.validation import InputError

FS = Freestream(pressure=2549.2, temperature=221.552)  # US 1976 at 25 km (Table I)
LAMINAR_FIXED = ViscousSettings(transition_reynolds=np.inf, wall_mode="fixed",
                                wall_temperature=600.0)


def _plate(chord=1.0, n_chord=400):
    return flat_plate(chord, 1e-5 * chord, chord, n_chord=n_chord)  # similar shapes


def _ref(chord=1.0, x0=0.0):
    return Reference(area=chord * chord, length=chord, moment_point=(x0, 0.0, 0.0))


@pytest.mark.parametrize("mach", [3.0, 6.0, 10.0])
def test_laminar_flat_plate_drag_is_the_integral_of_eckert(mach):
    """A flat plate at alpha = 0 sees the freestream on both faces: the mean laminar cf over a
    chord c is 2 cf(c) (cf ~ x^-1/2), so CD_f = 2 faces * 2 cf(Re_c) (Eckert/Blasius;
    Anderson 2006, section 6.9).  Centroid quadrature of x^-1/2 on 400 strips errs by
    0.26 sqrt(h/c) = 1.3 % on the first strip, hence 2 %."""
    chord = 1.0
    loads = panel_loads(_plate(chord), mach, 0.0, reference=_ref(chord), freestream=FS,
                        viscous=LAMINAR_FIXED)
    v = mach * math.sqrt(1.4 * FS.gas_constant * FS.temperature)
    re_c = FS.density * v * chord / FS.viscosity
    cf_c = flat_plate_skin_friction(mach, re_c, FS.temperature, 600.0)
    assert float(loads.CD_friction) == pytest.approx(4.0 * cf_c, rel=0.02)
    assert float(loads.CD) == pytest.approx(float(loads.CD_friction) + float(
        panel_loads(_plate(chord), mach, 0.0, reference=_ref(chord)).CD), rel=1e-12)
    assert abs(float(loads.friction.CL)) < 1e-12  # symmetric faces: no friction lift


def test_running_length_scaling():
    """Laminar cf ~ (rho u x / mu)^-1/2 at a fixed wall temperature, so a plate twice as long
    has a mean cf smaller by sqrt(2) exactly (same mesh shape, same quadrature error)."""
    a = panel_loads(_plate(1.0, 50), 6.0, 0.0, reference=_ref(1.0), freestream=FS,
                    viscous=LAMINAR_FIXED)
    b = panel_loads(_plate(2.0, 50), 6.0, 0.0, reference=_ref(2.0), freestream=FS,
                    viscous=LAMINAR_FIXED)
    assert float(b.CD_friction) == pytest.approx(float(a.CD_friction) / math.sqrt(2.0),
                                                 rel=1e-9)


def test_turbulent_transition_and_wall_temperature_trends():
    """Earlier transition adds drag (turbulent cf > laminar at the same Re_x); a radiating wall
    lies between the adiabatic and a cold wall (laminar: colder wall, more friction)."""
    plate, ref = _plate(10.0, 100), _ref(10.0)

    def cdf(**kw):
        return float(panel_loads(plate, 6.0, 0.0, reference=ref, freestream=FS,
                                 viscous=ViscousSettings(**kw)).CD_friction)

    lam = cdf(transition_reynolds=np.inf, wall_mode="fixed", wall_temperature=600.0)
    tur = cdf(transition_reynolds=1e5, wall_mode="fixed", wall_temperature=600.0)
    assert tur > 2.0 * lam
    taw = FS.temperature * (1.0 + math.sqrt(0.71) * 0.2 * 36.0)
    hot = cdf(transition_reynolds=np.inf, wall_mode="fixed", wall_temperature=taw)
    cold = cdf(transition_reynolds=np.inf, wall_mode="fixed", wall_temperature=250.0)
    rad = cdf(transition_reynolds=np.inf, emissivity=0.8)
    rad_dim = cdf(transition_reynolds=np.inf, emissivity=0.1)
    assert hot < rad_dim < rad < cold


def test_inviscid_without_freestream_or_when_disabled():
    plate, ref = _plate(1.0, 20), _ref(1.0)
    inv = panel_loads(plate, 6.0, 0.03, reference=ref)
    off = panel_loads(plate, 6.0, 0.03, reference=ref, freestream=FS,
                      viscous=ViscousSettings(enabled=False))
    assert inv.friction is None and off.friction is None
    assert float(inv.CD_friction) == 0.0
    assert float(off.CD) == float(inv.CD)


def test_friction_vectorized_over_conditions_matches_loop():
    plate, ref = _plate(1.0, 20), _ref(1.0, 0.5)
    machs = np.array([3.0, 6.0, 9.0])
    alphas = np.array([-0.05, 0.02, 0.1])
    fs = Freestream(pressure=np.array([5000.0, 2549.2, 1000.0]),
                    temperature=np.array([216.65, 221.552, 226.0]))
    vec = panel_loads(plate, machs, alphas, reference=ref, freestream=fs, q_hat=0.01,
                      chunk_elements=7)
    for i in range(3):
        one = panel_loads(plate, machs[i], alphas[i], reference=ref, q_hat=0.01,
                          freestream=Freestream(fs.pressure[i], fs.temperature[i]))
        assert vec.CD[i] == pytest.approx(float(one.CD), rel=1e-12)
        assert vec.Cm[i] == pytest.approx(float(one.Cm), rel=1e-12, abs=1e-15)
        assert vec.CD_friction[i] == pytest.approx(float(one.CD_friction), rel=1e-12)


@pytest.mark.parametrize("mach", [3.0, 4.5, 6.0, 8.0, 10.0])
def test_flat_plate_rate_derivatives_match_linear_theory(mach):
    """Thin flat plate, linear (Ackeret) theory (Bisplinghoff, Ashley & Halfman,
    *Aeroelasticity*, 1955, ch. 5; Ashley & Landahl, *Aerodynamics of Wings and Bodies*, 1965):
    with q_hat = q c / (2 V), Cm_q = -2/(3 beta) about mid-chord, CL_q = 4/beta and
    Cm_q = -8/(3 beta) about the leading edge, beta = sqrt(M^2 - 1).

    The tangent-wedge and Prandtl-Meyer laws both have dCp/dtheta = 2/beta at theta = 0
    exactly, so a central difference at small q_hat (1e-4: local inclinations <= 2e-4 rad,
    curvature terms cancel by symmetry) reproduces linear theory; 100 chordwise strips resolve
    the moment (centroid quadrature error ~ 1/(4 n^2)).  Tolerance 1 % (the issue's)."""
    beta = math.sqrt(mach * mach - 1.0)
    plate = flat_plate(1.0, 1e-4, 1.0, n_chord=100)
    h = 1e-4

    def rates(x0):
        ref = _ref(1.0, x0)
        up = panel_loads(plate, mach, 0.0, reference=ref, q_hat=h)
        dn = panel_loads(plate, mach, 0.0, reference=ref, q_hat=-h)
        return float(up.CL - dn.CL) / (2 * h), float(up.Cm - dn.Cm) / (2 * h)

    _, cmq_mid = rates(0.5)
    clq_le, cmq_le = rates(0.0)
    assert cmq_mid == pytest.approx(-2.0 / (3.0 * beta), rel=0.01)
    assert clq_le == pytest.approx(4.0 / beta, rel=0.01)
    assert cmq_le == pytest.approx(-8.0 / (3.0 * beta), rel=0.01)


def test_pitch_up_rotation_sign():
    """q_hat > 0 (nose up): the aft plate sees the flow turned up into its lower face
    (positive lift aft of the leading edge) and the moment about mid-chord is nose down."""
    plate = flat_plate(1.0, 1e-4, 1.0, n_chord=20)
    le = panel_loads(plate, 6.0, 0.0, reference=_ref(1.0, 0.0), q_hat=0.01)
    mid = panel_loads(plate, 6.0, 0.0, reference=_ref(1.0, 0.5), q_hat=0.01)
    assert float(le.CL) > 0.0 and float(mid.Cm) < 0.0 and float(le.Cm) < 0.0
    assert float(le.q_hat) == 0.01


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"q_hat": float("nan")}, "q_hat"),
        ({"q_hat": 0.2}, "q_hat"),
        ({"freestream": (2549.2, 221.5)}, "freestream"),
        ({"freestream": FS, "viscous": "laminar"}, "viscous"),
        ({"freestream": FS, "components": np.zeros(3, dtype=int)}, "components"),
    ],
)
def test_bad_panel_loads_arguments(kwargs, field):
    with pytest.raises(InputError) as err:
        panel_loads(_plate(1.0, 4), 6.0, 0.0, reference=_ref(), **kwargs)
    assert err.value.field == field


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: Freestream(pressure=-1.0, temperature=220.0), "pressure"),
        (lambda: Freestream(pressure=1e3, temperature=float("inf")), "temperature"),
        (lambda: ViscousSettings(emissivity=0.0), "emissivity"),
        (lambda: ViscousSettings(transition_reynolds=float("nan")), "transition_reynolds"),
        (lambda: ViscousSettings(wall_mode="adiabatic"), "wall_mode"),
        (lambda: ViscousSettings(wall_temperature=-5.0), "wall_temperature"),
    ],
)
def test_bad_settings_are_named(make, field):
    with pytest.raises(InputError) as err:
        make()
    assert err.value.field == field
    assert field in str(err.value)


def test_radiative_wall_ratio_solves_the_balance():
    """u^4 + k u - k = 0 (eps sigma Tw^4 = h (Taw - Tw)) to 1e-6 for k in [1e-6, 1e6], against
    scipy's bracketing root finder (Brent 1973) on (0, 1]."""
    from scipy.optimize import brentq

    from hypergap.aero.viscous import radiative_wall_ratio

    ks = np.logspace(-6, 6, 61)
    u = radiative_wall_ratio(ks)
    ref = np.array([brentq(lambda v, k=k: v**4 + k * v - k, 0.0, 1.0, xtol=1e-15) for k in ks])
    np.testing.assert_allclose(u, ref, rtol=1e-6)


def test_one_fixed_point_pass_for_the_wall_temperature(monkeypatch):
    """cf at the adiabatic wall sets h for the radiating-wall solve (one pass): against the
    converged fixed point (8 passes), the friction drag of a 10 m plate at Mach 6-10 differs by
    under 3 % (the weak cf(Tw) dependence; measured 1-2 % on the default vehicle)."""
    import hypergap.aero.viscous as visc

    plate, ref = _plate(10.0, 100), _ref(10.0)
    machs = np.array([6.0, 8.0, 10.0])
    one = panel_loads(plate, machs, 0.02, reference=ref, freestream=FS).CD_friction
    monkeypatch.setattr(visc, "_CF_PASSES", 8)
    conv = panel_loads(plate, machs, 0.02, reference=ref, freestream=FS).CD_friction
    np.testing.assert_allclose(one, conv, rtol=0.03)


def test_adiabatic_wall_closed_form_equals_van_driest_ii():
    """At T_w = T_aw (b = 0) van Driest II reduces to F_c = r m / atan^2(sqrt(r m)) (White,
    *Viscous Fluid Flow*, 3rd ed., 2006, section 7-8.3, with asin(sqrt(x/(1+x))) = atan(sqrt x));
    the kernel's first wall-temperature pass uses that closed form.  Tolerance 1e-12 relative:
    the two are the same function evaluated along different rounding paths."""
    from hypergap.aero.friction import (
        TURBULENT_RECOVERY_FACTOR,
        _van_driest_ii,
        sutherland_viscosity,
    )
    from hypergap.aero.viscous import _van_driest_ii_adiabatic

    rng = np.random.default_rng(3)
    me = rng.uniform(0.5, 12.0, 500)
    re = 10.0 ** rng.uniform(4.0, 9.0, 500)
    te = rng.uniform(150.0, 2000.0, 500)
    rm = TURBULENT_RECOVERY_FACTOR * 0.2 * me * me
    taw = te * (1.0 + rm)
    mu = sutherland_viscosity(te)
    ref = _van_driest_ii(me, re, te, taw, 1.4, mu)
    np.testing.assert_allclose(_van_driest_ii_adiabatic(rm, re, mu, taw), ref, rtol=1e-12)


def test_strongly_expanded_turbulent_panels_relaminarize():
    # A database point of the default vehicle (alpha 4.75 deg, delta_e 15.6 deg, Mach 9.92,
    # 20.76 km): the lee of the deflected elevons expands to M_e ~ 56, T_e ~ 7 K.  There the
    # van Driest II transformed Reynolds number F_Re Re_x falls to ~17, where the incompressible
    # law 0.455/ln^2(0.06 Re) is singular: before the bound MIN_TURBULENT_TRANSFORMED_RE this
    # point had CD_friction = 25.8 (and CL = -10.9), wrecking the surrogate fit.  A physical
    # bound: friction cannot exceed a few times the attached turbulent value of ~0.002.
    from hypergap.model.full import FullModel

    full = FullModel.from_config(None)
    args = [np.array([v]) for v in (0.0829031394, 0.2721622802, 9.915625, 20756.25)]
    part = full.aero_coefficients(args[0], args[1], args[2], args[3])
    assert 0.0 < float(part.CD_friction[0]) < 0.005
    assert abs(float(part.CL[0])) < 0.2


def test_transformed_reynolds_bound_leaves_ordinary_panels_turbulent():
    # F_Re Re_x >= 1e4 for every turbulent panel of the default vehicle at the Table 2 trim
    # Mach 6 / 25 km, alpha 2 deg (White's transformed plate, section 7-8.3): the bound only
    # acts on near-vacuum panels
    from hypergap.aero import viscous
    from hypergap.aero.friction import van_driest_ii_transform
    from hypergap.model.full import FullModel

    seen = []
    law = viscous._regime_cf

    def spy(turbulent, me2, re, te, mu_e, gamma, rho_u, r_gas, settings):
        # the majority regime's law runs on all panels (the others are overwritten after):
        # the turbulent panels are those past transition
        past = re >= settings.transition_reynolds
        if turbulent and past.any():
            tw = np.full_like(te[past], 1000.0)  # any wall temperature of the radiative range
            g = gamma if np.ndim(gamma) == 0 else gamma[past]
            seen.append(van_driest_ii_transform(np.sqrt(me2[past]), re[past], te[past], tw, g,
                                                mu_e[past])[1])
        return law(turbulent, me2, re, te, mu_e, gamma, rho_u, r_gas, settings)

    viscous._regime_cf = spy
    try:
        FullModel.from_config(None).aero_coefficients(
            np.deg2rad([2.0]), np.array([0.0]), np.array([6.0]), np.array([25000.0]))
    finally:
        viscous._regime_cf = law
    assert seen and min(float(np.min(s)) for s in seen) > viscous.MIN_TURBULENT_TRANSFORMED_RE


def _ellipsoid_case(level: int, seed: int, altitudes: tuple[float, float]):
    """A closed ellipsoid (4 x 1 x 0.6 m) and 9 random conditions (Mach 2-12, alpha -10 to
    20 deg, US 1976 altitudes in ``altitudes``): laminar and turbulent panels mixed."""
    from hypergap.aero.primitives import ellipsoid

    mesh = ellipsoid((4.0, 1.0, 0.6), level)
    rng = np.random.default_rng(seed)
    mach = rng.uniform(2.0, 12.0, 9)
    alpha = np.radians(rng.uniform(-10.0, 20.0, 9))
    fs = Freestream.at_altitude(rng.uniform(*altitudes, 9))
    return mesh, mach, alpha, fs, Reference(area=8.0, length=8.0, moment_point=(1.0, 0.0, 0.1))


def test_friction_does_not_depend_on_the_chunking():
    # Each flight condition is independent, so the chunk size (1 condition, a few, all at
    # once) cannot change the loads; the kernel's scratch pool (hypergap.aero.scratch) hands
    # the same buffers to chunks of different live-panel counts, laminar and turbulent mixes.
    mesh, mach, alpha, fs, ref = _ellipsoid_case(2, 5, (15e3, 45e3))
    runs = [panel_loads(mesh, mach, alpha, reference=ref, freestream=fs, chunk_elements=c)
            for c in (1, 3 * mesh.n_faces + 5, 1 << 20)]
    for other in runs[1:]:
        for k in ("CD", "CL", "Cm"):
            np.testing.assert_allclose(getattr(other.friction, k), getattr(runs[0].friction, k),
                                       rtol=1e-12, atol=1e-16)


def test_friction_force_sums_agree_across_geometry_layouts():
    # friction_coefficients has three layouts: fixed panels (products with precomputed
    # geometry), per-condition panels (einsum) and per-panel flow directions (explicit
    # tangent vectors t = d - (d.n) n): the same sums F = sum tau A t/|t|, M = sum r x F
    # (Anderson, Fundamentals of Aerodynamics, 6th ed., section 1.5), equal to round-off.
    from hypergap.aero.friction_sums import FrictionGeometry, friction_coefficients

    rng = np.random.default_rng(7)
    m, n = 4, 50
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    normals[0] = (0.0, 0.0, 1.0)  # normal to the flow of condition 0: no friction force
    areas, centroids = rng.uniform(0.1, 1.0, n), rng.normal(size=(n, 3))
    dirs = np.array([[0.0, 0.0, 1.0], *rng.normal(size=(m - 1, 3))])
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    tau = rng.uniform(1e-4, 3e-3, (m, n))
    ref = Reference(area=2.0, length=1.5, moment_point=(0.2, 0.0, -0.1), span=3.0)
    fixed = friction_coefficients(tau, normals, areas, centroids, dirs, ref)
    pre = friction_coefficients(tau, normals, areas, centroids, dirs, ref,
                                geometry=FrictionGeometry.of(normals, areas, centroids, ref))
    per_cond = friction_coefficients(tau, np.broadcast_to(normals, (m, n, 3)),
                                     np.broadcast_to(areas, (m, n)),
                                     np.broadcast_to(centroids, (m, n, 3)), dirs, ref)
    per_panel = friction_coefficients(tau, normals, areas, centroids,
                                      np.broadcast_to(dirs[:, None, :], (m, n, 3)), ref)
    for other in (pre, per_cond, per_panel):
        np.testing.assert_allclose(other, fixed, rtol=1e-12, atol=1e-15)
    assert np.abs(fixed).max() > 1e-3  # not trivially zero


@pytest.mark.parametrize("wall_mode", ["radiative_equilibrium", "fixed"])
def test_majority_regime_in_place_equals_each_regime_gathered(monkeypatch, wall_mode):
    """Evaluating the majority regime's law on every live panel and overwriting the minority
    gives the loads of evaluating each regime on its own panels: an ellipsoid at 9 conditions
    with 5-40 % laminar panels, forced through both paths."""
    import hypergap.aero.viscous as visc

    mesh, mach, alpha, fs, ref = _ellipsoid_case(3, 11, (20e3, 40e3))
    vs = ViscousSettings(wall_mode=wall_mode)
    runs = []
    for share in (0.0, 1.0):  # always gathered / always in place
        monkeypatch.setattr(visc, "_MINORITY_IN_PLACE", share)
        runs.append(panel_loads(mesh, mach, alpha, reference=ref, freestream=fs, viscous=vs,
                                chunk_elements=3 * mesh.n_faces))
    lam = []
    law = visc._regime_cf

    def count(turbulent, me2, *args):
        lam.append(0 if turbulent else me2.size)
        return law(turbulent, me2, *args)

    monkeypatch.setattr(visc, "_MINORITY_IN_PLACE", 0.0)
    monkeypatch.setattr(visc, "_regime_cf", count)
    panel_loads(mesh, mach, alpha, reference=ref, freestream=fs, viscous=vs)
    assert sum(lam) > 0  # both regimes present
    for k in ("CD", "CL", "Cm"):
        np.testing.assert_allclose(getattr(runs[1].friction, k), getattr(runs[0].friction, k),
                                   rtol=1e-12, atol=1e-16)
