"""Panel loads against exact shock-expansion theory, oblique shocks and Newtonian theory.

Textbook sources (values quoted in each test):
* Anderson, *Fundamentals of Aerodynamics*, McGraw-Hill: Example 9.11 (flat plate, M = 3,
  alpha = 5 deg, shock-expansion theory) and Problem 9.14 (diamond-wedge airfoil, half angle
  10 deg, alpha = 15 deg, M = 3, shock-expansion theory).
* NACA Report 1135 (Ames Research Staff, 1953): oblique-shock chart/tables and the Rayleigh
  pitot formula (normal-shock table p02/p1).
* Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., AIAA 2006, sec. 3.2-3.3:
  Newtonian sphere C_D = Cp_max / 2.
"""

import numpy as np
import pytest

from hypergap import gasdynamics as gd
from hypergap.aero import PanelFlag, PanelMethod, panel_loads
from hypergap.aero.primitives import diamond_prism, ellipsoid, flat_plate, wedge_prism
from hypergap.mesh import Reference

DEG = np.pi / 180.0
G = 1.4


def p_ratio(cp, mach, gamma=G):
    """p / p_inf from Cp = (p - p_inf) / q_inf, q_inf = gamma p_inf M^2 / 2."""
    return 1.0 + 0.5 * gamma * mach**2 * cp


def face_groups(mesh, *normals):
    """Indices of faces whose normal is closest to each given direction."""
    out = []
    for n in normals:
        n = np.asarray(n, float) / np.linalg.norm(n)
        out.append(np.flatnonzero(mesh.normals @ n > 1 - 1e-9))
    return out


# ------------------------------------------------------------------ flat plate, Anderson Ex. 9.11
def test_flat_plate_matches_anderson_example_9_11():
    # Anderson, Fundamentals of Aerodynamics, Example 9.11: infinitely thin flat plate at
    # alpha = 5 deg in a Mach 3 stream: p2/p1 = 36.73/55 (Prandtl-Meyer, tables: nu = 54.76 deg,
    # M2 = 3.27), p3/p1 = 1.458 (oblique shock; beta = 23.1 deg read off the theta-beta-M chart,
    # Mn1 = 1.18 in the normal-shock table), c_l = 0.125, c_d = 0.011.
    # The chart/table reading carries an error of its own: exact beta = 23.13 deg, Mn1 = 1.1786
    # give p3/p1 = 1.4540 (0.004 below 1.458); hence the p3 tolerance 5e-3 and, for c_l,
    # 0.004 / (gamma M^2 / 2) = 6e-4 plus 5e-4 for the three printed digits.
    mach, alpha = 3.0, 5.0 * DEG
    plate = flat_plate(chord=1.0, thickness=1e-8, span=1.0)
    ref = Reference(area=1.0, length=1.0, moment_point=(0.0, 0.0, 0.0))
    res = panel_loads(plate, mach, alpha, reference=ref, return_cp=True)
    lower, upper = face_groups(plate, (0, 0, -1), (0, 0, 1))
    np.testing.assert_allclose(p_ratio(res.cp[upper], mach), 36.73 / 55.0, atol=1e-3)
    np.testing.assert_allclose(p_ratio(res.cp[lower], mach), 1.458, atol=5e-3)
    assert res.CL == pytest.approx(0.125, abs=1.1e-3)
    assert res.CD == pytest.approx(0.011, abs=5e-4)
    assert set(res.method_flags[lower]) == {PanelFlag.WINDWARD_SHOCK}
    assert set(res.method_flags[upper]) == {PanelFlag.LEEWARD_EXPANSION}
    # leading-edge face (theta = 85 deg > theta_max): Newtonian; base: 85 deg turn at M = 3
    # exceeds nu_max - nu(3) = 130.45 - 49.76 deg: vacuum
    le, te = face_groups(plate, (-1, 0, 0), (1, 0, 0))
    assert set(res.method_flags[le]) == {PanelFlag.DETACHED_NEWTONIAN}
    assert set(res.method_flags[te]) == {PanelFlag.VACUUM}


def test_flat_plate_equals_exact_shock_expansion():
    # Exact shock-expansion theory for a flat plate (Anderson, Fundamentals, sec. 9.7):
    # c_l = (Cp_lower - Cp_upper) cos(alpha), c_d = (Cp_lower - Cp_upper) sin(alpha) with
    # Cp_lower from the oblique shock and Cp_upper from the Prandtl-Meyer expansion.  The 3-D
    # plate has t/c = 1e-8: its edge faces change c_d by < 2e-6 relative (Cp_max t/c / c_d).
    plate = flat_plate(chord=1.0, thickness=1e-8, span=1.0)
    ref = Reference(area=1.0, length=1.0)
    mach = np.array([2.0, 3.0, 6.0, 10.0])
    alpha = np.array([2.0, 5.0, 10.0, 20.0]) * DEG
    res = panel_loads(plate, mach, alpha, reference=ref)
    cp_low = gd.oblique_shock(mach, alpha, G).pressure_coefficient
    cp_up = gd.prandtl_meyer_expansion(mach, alpha, G).pressure_coefficient
    np.testing.assert_allclose(res.CL, (cp_low - cp_up) * np.cos(alpha), rtol=1e-5)
    np.testing.assert_allclose(res.CD, (cp_low - cp_up) * np.sin(alpha), rtol=1e-5)
    # uniform pressures act at mid-chord: Cm about the leading edge = -CN / 2 (nose down)
    np.testing.assert_allclose(res.Cm, -0.5 * res.CZ, rtol=1e-5)
    assert np.all(res.Cm < 0) and np.all(res.CL > 0)


# ------------------------------------------------------------------ wedge, NACA Report 1135
def test_wedge_faces_match_naca_1135():
    # NACA Report 1135: M1 = 2, theta = 10 deg: beta = 39.314 deg, p2/p1 = 1.7066.
    mach, half = 2.0, 10.0 * DEG
    w = wedge_prism(chord=1.0, half_angle=half, span=1.0)
    h = np.tan(half)
    ref = Reference(area=2.0 * h * 1.0, length=1.0)  # base area
    res = panel_loads(w, mach, 0.0, reference=ref, return_cp=True)
    base = face_groups(w, (1, 0, 0))[0]
    ramps = np.flatnonzero(np.abs(w.normals[:, 2]) > 0.1)
    np.testing.assert_allclose(p_ratio(res.cp[ramps], mach), 1.7066, atol=5e-5)
    assert set(res.method_flags[ramps]) == {PanelFlag.WINDWARD_SHOCK}
    # forebody drag on the base area equals the ramp Cp (projected area = base area)
    fore = panel_loads(w, mach, 0.0, reference=ref, mask=~np.isin(np.arange(w.n_faces), base))
    assert fore.CD == pytest.approx((1.7066 - 1.0) / (0.5 * G * mach**2), abs=5e-5 / 2.8)
    assert abs(fore.CL) < 1e-14 and abs(fore.Cm) < 1e-14


def test_detached_wedge_uses_modified_newtonian_with_pitot_cp_max():
    # NACA Report 1135: theta_max(M = 3) = 34.07 deg; the normal-shock table gives the pitot
    # pressure p02/p1 = 12.06 at M = 3, so Cp_max = (12.06 - 1) / (0.7 * 9) (Lees' modified
    # Newtonian, Anderson Hypersonic sec. 3.3) and Cp = Cp_max sin^2(35 deg) on the faces.
    mach, half = 3.0, 35.0 * DEG
    w = wedge_prism(chord=1.0, half_angle=half, span=1.0)
    res = panel_loads(w, mach, 0.0, reference=Reference(1.0, 1.0), return_cp=True)
    ramps = np.flatnonzero(np.abs(w.normals[:, 2]) > 0.1)
    cp_max = (12.06 - 1.0) / (0.5 * G * mach**2)
    np.testing.assert_allclose(res.cp[ramps], cp_max * np.sin(half) ** 2, rtol=1e-3)
    assert set(res.method_flags[ramps]) == {PanelFlag.DETACHED_NEWTONIAN}
    # just below detachment the tangent wedge (shock) is kept
    w2 = wedge_prism(chord=1.0, half_angle=34.0 * DEG, span=1.0)
    r2 = panel_loads(w2, mach, 0.0, reference=Reference(1.0, 1.0), return_cp=True)
    ramps2 = np.flatnonzero(np.abs(w2.normals[:, 2]) > 0.1)
    assert set(r2.method_flags[ramps2]) == {PanelFlag.WINDWARD_SHOCK}


# ------------------------------------------------------------------ diamond, Anderson Prob. 9.14
# Anderson, Fundamentals of Aerodynamics, Problem 9.14: diamond-wedge airfoil, half angle
# 10 deg, alpha = 15 deg, M = 3, by shock-expansion theory.  Regions: 2 upper front (5 deg
# expansion), 3 upper rear (further 20 deg), 4 lower front (25 deg shock), 5 lower rear (20 deg
# expansion from region 4).  Worked solution (tables and chart): p3/p1 = 36.73/407.83,
# p4/p1 = 4.881 (beta = 44 deg read off the chart), p5/p1 = 1.516, c_l = 0.418, c_d = 0.169.
# Local inclination treats region 5 (5 deg windward to the freestream) by the tangent wedge
# from the freestream instead: the known difference on the aft faces.
MACH_D, ALPHA_D, HALF_D = 3.0, 15.0 * DEG, 10.0 * DEG


def _diamond_faces(mesh):
    x = mesh.centroids[:, 0]
    nz = mesh.normals[:, 2]
    side = np.abs(mesh.normals[:, 1]) > 0.5
    return {
        "2": np.flatnonzero(~side & (nz > 0) & (x < 0.5)),
        "3": np.flatnonzero(~side & (nz > 0) & (x > 0.5)),
        "4": np.flatnonzero(~side & (nz < 0) & (x < 0.5)),
        "5": np.flatnonzero(~side & (nz < 0) & (x > 0.5)),
    }


def _diamond_coefficients(p2, p3, p4, p5, mach=MACH_D):
    # Anderson's force bookkeeping for Problem 9.14: faces of length l = c / (2 cos 10 deg),
    # inclined 25 deg (front lower / rear upper) and 5 deg (front upper / rear lower)
    k = 2.0 / (G * mach**2) / (2.0 * np.cos(10 * DEG))
    cl = k * ((p4 - p3) * np.cos(25 * DEG) + (p5 - p2) * np.cos(5 * DEG))
    cd = k * ((p4 - p3) * np.sin(25 * DEG) + (p5 - p2) * np.sin(5 * DEG))
    return cl, cd


def _hand_worked():
    m = MACH_D
    shock4 = gd.oblique_shock(m, 25 * DEG, G)
    return {
        "2": gd.prandtl_meyer_expansion(m, 5 * DEG, G).pressure_ratio,
        "3": gd.prandtl_meyer_expansion(m, 25 * DEG, G).pressure_ratio,
        "4": shock4.pressure_ratio,
        "5_li": gd.oblique_shock(m, 5 * DEG, G).pressure_ratio,
        "5_se": shock4.pressure_ratio
        * gd.prandtl_meyer_expansion(shock4.mach_downstream, 20 * DEG, G).pressure_ratio,
    }


def test_diamond_faces_match_hand_worked_local_inclination():
    mesh = diamond_prism(chord=1.0, half_angle=HALF_D, span=1.0)
    res = panel_loads(mesh, MACH_D, ALPHA_D, reference=Reference(1.0, 1.0), return_cp=True)
    faces = _diamond_faces(mesh)
    hand = _hand_worked()
    pr = {k: p_ratio(res.cp[v], MACH_D) for k, v in faces.items()}
    for k, want in (("2", hand["2"]), ("3", hand["3"]), ("4", hand["4"]), ("5", hand["5_li"])):
        np.testing.assert_allclose(pr[k], want, rtol=1e-12)
    # isentropic faces against Anderson's tables (4 digits): p0/p = 55.0 at M = 3 (App. A, as
    # in Example 9.11; the printed solution divides by 54.76 there, the nu value, by mistake)
    np.testing.assert_allclose(pr["2"], 36.73 / 55.0, atol=1e-3)
    np.testing.assert_allclose(pr["3"], 36.73 / 407.83, atol=1e-3)


def test_diamond_loads_equal_local_inclination_by_hand():
    mesh = diamond_prism(chord=1.0, half_angle=HALF_D, span=1.0)
    res = panel_loads(mesh, MACH_D, ALPHA_D, reference=Reference(1.0, 1.0))
    h = _hand_worked()
    cl, cd = _diamond_coefficients(h["2"], h["3"], h["4"], h["5_li"])
    assert res.CL == pytest.approx(cl, rel=1e-12)
    assert res.CD == pytest.approx(cd, rel=1e-12)


def test_exact_shock_expansion_reproduces_anderson_problem_9_14():
    # the exact relations against the worked solution; the solution reads beta = 44 deg off
    # the chart (exact 44.14 deg) and Mn1 = 2.08 in the table, so its p4/p1 = 4.881 is 0.9 %
    # low (exact 4.925) and c_l, c_d inherit ~1.2 %: tolerance 1.5 %
    h = _hand_worked()
    assert h["4"] == pytest.approx(4.881, rel=1.5e-2)
    assert h["5_se"] == pytest.approx(1.516, rel=2e-2)
    cl, cd = _diamond_coefficients(h["2"], h["3"], h["4"], h["5_se"])
    assert cl == pytest.approx(0.418, rel=1.5e-2)
    assert cd == pytest.approx(0.169, rel=1.5e-2)


def test_diamond_local_inclination_vs_shock_expansion_difference():
    # the three faces reached from the freestream by one wave agree exactly with
    # shock-expansion theory; the whole difference is region 5, quantified in docs/aero.md
    mesh = diamond_prism(chord=1.0, half_angle=HALF_D, span=1.0)
    res = panel_loads(mesh, MACH_D, ALPHA_D, reference=Reference(1.0, 1.0))
    h = _hand_worked()
    cl_se, cd_se = _diamond_coefficients(h["2"], h["3"], h["4"], h["5_se"])
    k = 2.0 / (G * MACH_D**2) / (2.0 * np.cos(10 * DEG))
    dp5 = h["5_li"] - h["5_se"]
    assert res.CL - cl_se == pytest.approx(k * dp5 * np.cos(5 * DEG), rel=1e-9)
    assert res.CD - cd_se == pytest.approx(k * dp5 * np.sin(5 * DEG), rel=1e-9)
    # measured: p5 1.4540 (tangent wedge) vs 1.5407 (shock-expansion): CL -1.64 %, CD -0.36 %
    assert (res.CL - cl_se) / cl_se == pytest.approx(-0.0164, abs=5e-4)
    assert (res.CD - cd_se) / cd_se == pytest.approx(-0.0036, abs=5e-4)


# ------------------------------------------------------------------ Newtonian sphere
def test_sphere_modified_newtonian_drag():
    # Anderson, Hypersonic and High-Temperature Gas Dynamics, sec. 3.3: Newtonian sphere
    # C_D = Cp_max / 2 on the frontal area (shadowed lee side); Cp_max = Rayleigh pitot value.
    mach = 10.0
    sphere = ellipsoid((1.0, 1.0, 1.0), 5)
    res = panel_loads(
        sphere, mach, 0.0, reference=Reference(np.pi, 2.0), method=PanelMethod.MODIFIED_NEWTONIAN
    )
    cp_max = gd.pitot_pressure_coefficient(mach, G)
    # the inscribed polyhedron (20480 faces) has 1.3e-4 less frontal area than the sphere
    assert res.CD == pytest.approx(cp_max / 2.0, rel=4e-4)
    assert abs(res.CL) < 1e-14
