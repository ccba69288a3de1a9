"""panel_loads: frames and signs, symmetry, invariants, vectorization, masks, validation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap import gasdynamics as gd
from hypergap.aero import (
    PanelFlag,
    PanelMethod,
    coefficients_from_body_vectors,
    freestream_direction,
    integrate_loads,
    local_inclination,
    panel_loads,
    panel_pressure_coefficients,
)
from hypergap.aero.primitives import ellipsoid, flat_plate, wedge_prism
from hypergap.mesh import PanelMesh, Reference
from hypergap.validation import InputError

DEG = np.pi / 180.0
BODY = ellipsoid((4.0, 1.0, 0.6), 3)  # symmetric about all three coordinate planes
REF = Reference(area=8.0, length=8.0, moment_point=(-1.0, 0.0, 0.0), span=2.0)


def rot_xz(phi):
    """Rotation in the x-z plane taking the direction (cos a, sin a) to (cos(a+phi), ...)."""
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def test_freestream_direction_and_inclination_signs():
    # docs/architecture.md (Frames and signs): the freestream flows along (cos a, 0, sin a),
    # aft and up into the belly
    np.testing.assert_allclose(
        freestream_direction(10 * DEG), [np.cos(0.1745329), 0, 0.1736482], atol=1e-7
    )
    np.testing.assert_allclose(freestream_direction(0.0, 5 * DEG)[1], -np.sin(5 * DEG))
    belly, back = np.array([[0, 0, -1.0]]), np.array([[0, 0, 1.0]])
    v = freestream_direction(10 * DEG)
    assert local_inclination(belly, v)[0] == pytest.approx(10 * DEG)  # windward
    assert local_inclination(back, v)[0] == pytest.approx(-10 * DEG)  # leeward


def test_flat_plate_lift_is_up_and_pitch_down_about_leading_edge():
    plate = flat_plate(1.0, 1e-4, 1.0)
    r = panel_loads(plate, 5.0, 4 * DEG, reference=Reference(1.0, 1.0, (0, 0, 0)))
    assert r.CL > 0 and r.CD > 0 and r.CZ > 0 and r.Cm < 0
    # lift acting ahead of the moment point pitches nose up (+y moment in this frame)
    r2 = panel_loads(plate, 5.0, 4 * DEG, reference=Reference(1.0, 1.0, (2.0, 0, 0)))
    assert r2.Cm > 0
    assert r2.Cm - r.Cm == pytest.approx(2.0 * r.CZ, rel=1e-12)  # transfer: dCm = dx CZ / c


def test_fin_in_sideslip_gives_weathercock_yaw_and_negative_roll():
    # a vertical fin (plate in the x-z plane) aft of and above the moment point; sideslip
    # beta > 0 (flow from starboard): side force to port, nose yaws into the wind (Cn > 0),
    # and the fin above the moment point rolls the right wing up (Cl < 0)
    plate = flat_plate(1.0, 1e-4, 1.0)
    v = plate.vertices[:, [0, 2, 1]] + np.array([1.0, 0.0, 0.5])  # swap y and z
    fin = PanelMesh(v, plate.faces, orient="outward")
    r = panel_loads(fin, 4.0, 0.0, beta=5 * DEG, reference=Reference(1.0, 1.0, (0, 0, 0), 1.0))
    assert r.CY < 0 and r.Cn > 0 and r.Cl < 0
    assert r.Cn == pytest.approx(-1.5 * r.CY, rel=1e-3)  # arm = fin mid-chord x = 1.5


def test_symmetric_body_at_zero_incidence():
    # an up-down and left-right symmetric body at alpha = beta = 0 has no lift, side force,
    # pitching, rolling or yawing moment (cancellation to round-off)
    r = panel_loads(BODY, np.array([2.0, 6.0, 15.0]), 0.0, reference=REF)
    for c in (r.CL, r.Cm, r.CY, r.Cl, r.Cn, r.CZ):
        np.testing.assert_allclose(c, 0.0, atol=1e-14)
    assert np.all(r.CD > 0)


@settings(max_examples=20, deadline=None)
@given(mach=st.floats(1.2, 25.0), alpha=st.floats(0.0, 40.0))
def test_lift_and_moment_antisymmetric_in_alpha(mach, alpha):
    a = np.array([alpha, -alpha]) * DEG
    r = panel_loads(BODY, mach, a, reference=REF)
    assert r.CL[0] == pytest.approx(-r.CL[1], abs=1e-13)
    assert r.Cm[0] == pytest.approx(-r.Cm[1], abs=1e-13)
    assert r.CD[0] == pytest.approx(r.CD[1], rel=1e-12, abs=1e-15)


@settings(max_examples=20, deadline=None)
@given(
    mach=st.floats(1.5, 20.0),
    alpha=st.floats(-20.0, 20.0),
    phi=st.floats(-15.0, 15.0),
    shift=st.tuples(*[st.floats(-5.0, 5.0)] * 3),
)
def test_rotating_and_translating_body_and_flow_together(mach, alpha, phi, shift):
    # pitching the body nose up by phi and the flow by the same angle leaves wind-axis
    # coefficients unchanged; translating body and moment point together changes nothing
    body = wedge_prism(2.0, 8 * DEG, 1.0)
    ref = Reference(2.0, 2.0, (0.7, 0.0, 0.05))
    r0 = panel_loads(body, mach, alpha * DEG, reference=ref)
    rot = rot_xz(phi * DEG)  # the rotated body sees the flow at alpha + phi as before
    moved = PanelMesh(body.vertices @ rot.T + np.asarray(shift), body.faces)
    mp = rot @ np.asarray(ref.moment_point) + np.asarray(shift)
    r1 = panel_loads(moved, mach, (alpha + phi) * DEG, reference=Reference(2.0, 2.0, tuple(mp)))
    for name in ("CL", "CD", "Cm", "CY", "Cl", "Cn"):
        assert getattr(r1, name) == pytest.approx(getattr(r0, name), rel=1e-9, abs=1e-12), name


def test_uniform_pressure_on_closed_body_gives_no_force():
    # integrating p - p_inf: a uniform Cp over a closed surface gives zero force and moment
    cp = np.full(BODY.n_faces, 0.7)
    f, m = integrate_loads(cp, BODY.normals, BODY.areas, BODY.centroids, REF)
    np.testing.assert_allclose(f, 0.0, atol=1e-15)
    np.testing.assert_allclose(m, 0.0, atol=1e-15)


def test_vectorized_broadcast_chunking_and_cp_output():
    mach = np.array([[2.0], [5.0], [9.0]])
    alpha = np.array([[-5.0, 0.0, 3.0, 12.0]]) * DEG
    r = panel_loads(BODY, mach, alpha, reference=REF, return_cp=True)
    assert r.CL.shape == (3, 4) and r.cp.shape == (3, 4, BODY.n_faces)
    assert r.method_flags.dtype == np.int8 and r.flag_counts.shape == (3, 4, len(PanelFlag))
    assert np.all(r.flag_counts.sum(axis=-1) == BODY.n_faces) and np.all(r.valid)
    with pytest.raises(ValueError):  # frozen result: read-only arrays
        r.CL[0, 0] = 1.0
    with pytest.raises(ValueError):
        r.cp[0, 0, 0] = 1.0
    tiny = panel_loads(BODY, mach, alpha, reference=REF, chunk_elements=1)
    big = panel_loads(BODY, mach, alpha, reference=REF, chunk_elements=10**8)
    for name in ("CL", "CD", "Cm", "CX", "CY", "CZ", "Cl", "Cn"):
        np.testing.assert_allclose(getattr(tiny, name), getattr(r, name), rtol=1e-13, atol=1e-16)
        np.testing.assert_allclose(getattr(big, name), getattr(r, name), rtol=1e-13, atol=1e-16)
    one = panel_loads(BODY, 5.0, 3.0 * DEG, reference=REF, return_cp=True)
    assert one.CL.shape == () and float(one.CL) == pytest.approx(r.CL[1, 2], rel=1e-13)
    np.testing.assert_allclose(one.cp, r.cp[1, 2], rtol=1e-13)
    # cp and flags agree with the low-level kernel on the mesh inclinations
    theta = local_inclination(BODY.normals, freestream_direction(3.0 * DEG))
    cp, flags = panel_pressure_coefficients(5.0, theta)
    np.testing.assert_allclose(one.cp, cp, rtol=1e-14)
    np.testing.assert_array_equal(one.method_flags, flags)


def test_mask_excludes_faces_from_the_integration():
    w = wedge_prism(1.0, 10 * DEG, 1.0)
    base = w.normals[:, 0] > 0.99
    full = panel_loads(w, 4.0, 2 * DEG, reference=Reference(1.0, 1.0), return_cp=True)
    fore = panel_loads(w, 4.0, 2 * DEG, reference=Reference(1.0, 1.0), mask=~base)
    fore_cp = panel_loads(
        w, 4.0, 2 * DEG, reference=Reference(1.0, 1.0), mask=~base, return_cp=True
    )
    f, _ = integrate_loads(
        full.cp[~base], w.normals[~base], w.areas[~base], w.centroids[~base], Reference(1.0, 1.0)
    )
    assert fore.CX == pytest.approx(f[0], rel=1e-13) and fore.CZ == pytest.approx(f[2], rel=1e-13)
    assert fore_cp.CD == pytest.approx(fore.CD, rel=1e-13)
    assert fore_cp.cp.shape == (w.n_faces,)  # excluded faces still reported
    assert fore.flag_counts.sum() == np.count_nonzero(~base)
    assert full.CD > fore.CD  # base suction (Cp < 0 on an aft-facing face) is a drag
    with pytest.raises(InputError, match="mask"):
        panel_loads(w, 4.0, 0.0, reference=Reference(1.0, 1.0), mask=np.ones(3, bool))
    with pytest.raises(InputError, match="excludes every face"):
        panel_loads(w, 4.0, 0.0, reference=Reference(1.0, 1.0), mask=np.zeros(w.n_faces, bool))


def test_methods_and_flags():
    theta = np.array([-85.0, -10.0, 0.0, 10.0, 60.0]) * DEG
    mach = np.array([[3.0], [8.0]])
    cp, fl = panel_pressure_coefficients(mach, theta, method="tangent_wedge_pm")
    assert cp.shape == (2, 5)
    # M = 3: nu = 49.76 deg, nu_max = 130.45 deg (NACA 1135): an 85 deg turn reaches vacuum
    np.testing.assert_array_equal(
        fl[0],
        [
            PanelFlag.VACUUM,
            PanelFlag.LEEWARD_EXPANSION,
            PanelFlag.PARALLEL,
            PanelFlag.WINDWARD_SHOCK,
            PanelFlag.DETACHED_NEWTONIAN,
        ],
    )
    assert cp[0, 0] == pytest.approx(-2.0 / (1.4 * 9.0))  # vacuum: p = 0
    assert cp[0, 2] == 0.0
    cpn, fln = panel_pressure_coefficients(mach, theta, method=PanelMethod.MODIFIED_NEWTONIAN)
    assert np.all(cpn[:, :3] == 0.0) and np.all(fln[:, :2] == PanelFlag.SHADOWED)
    assert np.all(fln[:, 3:] == PanelFlag.WINDWARD_NEWTONIAN)
    cp_max = gd.pitot_pressure_coefficient(mach, 1.4)
    np.testing.assert_allclose(cpn[:, 3:], cp_max * np.sin(theta[3:]) ** 2, rtol=1e-13)
    cpp, flp = panel_pressure_coefficients(mach, theta, method=PanelMethod.MODIFIED_NEWTONIAN_PM)
    np.testing.assert_allclose(cpp[:, :2], cp[:, :2], rtol=1e-14)
    np.testing.assert_allclose(cpp[:, 3:], cpn[:, 3:], rtol=1e-14)


def test_per_condition_normals_for_moving_panels():
    # the full model passes per-condition geometry (deflected elevons): batched inputs give
    # the same result as one call per condition
    rng = np.random.default_rng(1)
    normals = BODY.normals[None] @ np.stack([rot_xz(a) for a in (0.0, 0.1, -0.2)]).transpose(
        0, 2, 1
    )
    v = freestream_direction(np.array([0.0, 5.0, 10.0]) * DEG)
    theta = local_inclination(normals, v)
    cp = rng.normal(size=theta.shape)
    f, m = integrate_loads(cp, normals, BODY.areas, BODY.centroids, REF)
    for i in range(3):
        np.testing.assert_allclose(theta[i], local_inclination(normals[i], v[i]), atol=1e-15)
        fi, mi = integrate_loads(cp[i], normals[i], BODY.areas, BODY.centroids, REF)
        np.testing.assert_allclose(f[i], fi, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(m[i], mi, rtol=1e-12, atol=1e-15)


def test_refinement_of_a_smooth_body_changes_coefficients_little():
    # mesh convergence: 20480 vs 81920 faces on an ellipsoid at M = 6, alpha = 5 deg
    ref = Reference(8.0, 8.0, (-4.0, 0.0, 0.0))
    coarse = panel_loads(ellipsoid((4, 1, 0.6), 5), 6.0, 5 * DEG, reference=ref)
    fine = panel_loads(ellipsoid((4, 1, 0.6), 6), 6.0, 5 * DEG, reference=ref)
    for name in ("CL", "CD", "Cm"):
        c, f = float(getattr(coarse, name)), float(getattr(fine, name))
        assert abs(c - f) / abs(f) < 5e-3, name


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mach=1.0), "mach"),
        (dict(mach=np.array([2.0, np.nan])), "mach"),
        (dict(alpha=2.0), "alpha"),
        (dict(gamma=1.0), "gamma"),
        (dict(beta=-2.0), "beta"),
        (dict(method="panel"), "method"),
    ],
)
def test_bad_inputs_name_the_field(kwargs, match):
    args = dict(mach=3.0, alpha=0.0)
    args.update(kwargs)
    mach, alpha = args.pop("mach"), args.pop("alpha")
    with pytest.raises(InputError, match=match):
        panel_loads(BODY, mach, alpha, reference=REF, **args)


def test_reference_validation():
    with pytest.raises(InputError, match="area"):
        Reference(0.0, 1.0)
    with pytest.raises(InputError, match="length"):
        Reference(1.0, -1.0)
    with pytest.raises(InputError, match="span"):
        Reference(1.0, 1.0, span=0.0)
    with pytest.raises(InputError, match="moment_point"):
        Reference(1.0, 1.0, (0.0, 1.0))
    assert Reference(1.0, 2.0).lateral_length == 2.0


def test_numerical_failure_is_flagged_per_condition(monkeypatch):
    # a relation that returns NaN for some panel must not hide in the sums: the condition is
    # marked invalid, its coefficients NaN and the panel flagged FAILED; others are untouched
    from hypergap.aero import pressure

    real = pressure.gd.oblique_shock_pressure_coefficient

    def broken(mach, theta, gamma):
        cp, att = real(mach, theta, gamma)
        cp = np.array(cp, dtype=float)
        cp[np.asarray(mach) > 7.0] = np.nan
        return cp, att

    monkeypatch.setattr(pressure.gd, "oblique_shock_pressure_coefficient", broken)
    r = panel_loads(BODY, np.array([3.0, 8.0]), 5 * DEG, reference=REF, return_cp=True)
    assert r.valid.tolist() == [True, False]
    assert np.isfinite(r.CL[0]) and np.isnan(r.CL[1])
    assert r.flag_counts[0, PanelFlag.FAILED] == 0 and r.flag_counts[1, PanelFlag.FAILED] > 0
    assert np.all(r.method_flags[1][np.isnan(r.cp[1])] == PanelFlag.FAILED)


def test_gamma_per_condition_matches_scalar_calls():
    # gamma broadcasts with the conditions; each entry equals a call with that scalar gamma
    mach = np.array([3.0, 6.0, 12.0])
    gamma = np.array([1.2, 1.3, 1.4])
    alpha = np.array([4.0, 10.0, 25.0]) * DEG
    for method in PanelMethod:
        r = panel_loads(BODY, mach, alpha, gamma=gamma, reference=REF, method=method)
        for i in range(3):
            ri = panel_loads(BODY, mach[i], alpha[i], gamma=gamma[i], reference=REF, method=method)
            for name in ("CL", "CD", "Cm"):
                assert getattr(r, name)[i] == pytest.approx(float(getattr(ri, name)), rel=1e-13)
        assert not np.isclose(r.CL[0], panel_loads(BODY, 3.0, 4 * DEG, reference=REF).CL)


def test_low_level_composition_equals_panel_loads():
    # the per-condition path of the full model (moving panels) composes the same pieces
    mach, alpha = np.array([4.0, 8.0]), np.array([2.0, 9.0]) * DEG
    r = panel_loads(BODY, mach, alpha, reference=REF)
    v = freestream_direction(alpha)
    normals = np.broadcast_to(BODY.normals, (2, *BODY.normals.shape))
    cp, _ = panel_pressure_coefficients(mach[:, None], local_inclination(normals, v))
    f, m = integrate_loads(cp, normals, BODY.areas, BODY.centroids, REF)
    c = coefficients_from_body_vectors(f, m, alpha)
    for name in ("CL", "CD", "Cm", "CX", "CY", "CZ", "Cl", "Cn"):
        np.testing.assert_allclose(getattr(c, name), getattr(r, name), rtol=1e-12, atol=1e-15)
