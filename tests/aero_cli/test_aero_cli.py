"""``hypergap aero``: independent geometries written with trimesh, against analytic values.

References (see references.py): NACA Report 1135 oblique-shock relations for the 2-D wedge;
Taylor-Maccoll conical flow (Anderson, Modern Compressible Flow, Sec. 10.4) for the cone;
the Newtonian limit 2 sin^2(theta) (Anderson, Hypersonic and High-Temperature Gas Dynamics,
Sec. 3.2).
"""

from __future__ import annotations

import csv
import json
import math

import meshio
import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hypergap.aero import panel_loads
from hypergap.aero.importers import Frame, body_frame_factors, read_surface
from hypergap.cli import main
from hypergap.mesh import PanelMesh, Reference


def wedge_prism(theta, length=2.0, span=1.0):
    """A single-ramp wedge: flat top z = 0, ramp from the leading edge down to z = -L tan(theta),
    vertical base at x = L; sides y = +-span/2 parallel to the flow (x aft, z up)."""
    sec = [(0.0, 0.0), (length, 0.0), (length, -length * math.tan(theta))]
    v = [(x, y, z) for y in (-span / 2, span / 2) for x, z in sec]
    f = [(0, 1, 2), (3, 5, 4), (0, 3, 4), (0, 4, 1), (1, 4, 5), (1, 5, 2), (2, 5, 3), (2, 3, 0)]
    m = trimesh.Trimesh(vertices=v, faces=f, process=True)
    m.fix_normals()  # trimesh decides the outward winding, not hypergap
    assert m.is_watertight and m.volume > 0
    return m


def cone_along_x(theta_c, length=2.0, sections=256):
    """Sharp cone, apex at the origin pointing forward (-x), base at x = length."""
    m = trimesh.creation.cone(radius=length * math.tan(theta_c), height=length,
                              sections=sections)
    # trimesh: base at z = 0, apex at z = height; rotate so the apex is at the origin, axis +x
    m.apply_translation([0, 0, -length])
    m.apply_transform(trimesh.transformations.rotation_matrix(-math.pi / 2, [0, 1, 0]))
    return m


def run(tmp_path, mesh_file, *extra):
    out = tmp_path / "out"
    rc = main(["aero", str(mesh_file), "--out", str(out), *extra])
    return rc, out


def read_deck(out):
    with open(out / "deck.csv", newline="") as fh:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(fh)]


@pytest.mark.parametrize("mach", [2.0, 6.0])
def test_wedge_normal_force_matches_naca1135(tmp_path, mach, ref):
    # 2-D wedge, theta = 10 deg: the ramp carries the oblique-shock pressure; the top and sides
    # are parallel to the flow and the base has an x normal, so CZ on the planform area (the
    # default reference) is the ramp Cp.  NACA 1135 at M = 2: p2/p1 = 1.7066 -> Cp = 0.25235.
    theta = math.radians(10.0)
    stl = tmp_path / "wedge.stl"
    wedge_prism(theta).export(stl)
    rc, out = run(tmp_path, stl, "--mach", f"{mach}", "--alpha-deg", "0")
    assert rc == 0
    (row,) = read_deck(out)
    expected = ref.wedge_cp(theta, mach)
    if mach == 2.0:
        assert expected == pytest.approx(0.7066 / 2.8, rel=2e-4)  # NACA 1135 table, 4 digits
    # the panel method solves the same relation: agreement to the solver tolerance
    assert row["CZ"] == pytest.approx(expected, rel=1e-6)
    assert row["CL"] == pytest.approx(expected, rel=1e-6)  # alpha = 0: CL = CZ
    info = json.loads((out / "deck.json").read_text())
    assert info["reference"]["area_m2"] == pytest.approx(2.0, rel=1e-12)  # L x span
    assert info["reference"]["length_m"] == pytest.approx(2.0, rel=1e-12)


def _lateral_cp(out, name):
    m = meshio.read(out / "cp.vtu")
    cp = np.asarray(m.cell_data[name][0])
    pm = PanelMesh(m.points, m.cells_dict["triangle"])
    lateral = pm.normals[:, 0] < -1e-6
    return float(np.sum(cp[lateral] * pm.areas[lateral]) / pm.areas[lateral].sum())


def test_cone_tangent_wedge_and_newtonian_limits(tmp_path, ref):
    # Sharp 10 deg cone.  The panel method is local-inclination: with tangent wedge every
    # lateral face carries the 2-D wedge pressure of its inclination (facets of a 256-sided
    # cone are inclined within 1e-4 rad of 10 deg), which overpredicts the Taylor-Maccoll cone
    # pressure (by 47 % at Mach 6: 0.1059 against 0.0718) -- the known tangent-wedge vs
    # tangent-cone difference.  Modified Newtonian at Mach 20 is within 14 % below
    # Taylor-Maccoll (Newtonian flow is the M -> infinity, gamma -> 1 limit, Anderson Sec. 3.2).
    theta = math.radians(10.0)
    stl = tmp_path / "cone.stl"
    cone_along_x(theta).export(stl)
    rc, out = run(tmp_path, stl, "--mach", "6,20", "--alpha-deg", "0")
    assert rc == 0
    cp_tw = _lateral_cp(out, "cp_M6_a0")
    assert cp_tw == pytest.approx(ref.wedge_cp(theta, 6.0), rel=2e-3)
    assert cp_tw > ref.cone_cp(theta, 6.0) * 1.3
    rc, out = run(tmp_path, stl, "--mach", "20", "--alpha-deg", "0",
                  "--method", "modified_newtonian")
    assert rc == 0
    cp_mn = _lateral_cp(out, "cp_M20_a0")
    tm = ref.cone_cp(theta, 20.0)
    assert cp_mn < tm
    assert cp_mn == pytest.approx(tm, rel=0.14)
    # the x force of the lateral surface on the base area is the surface Cp (no base drag
    # with modified Newtonian: the base is shadowed, Cp = 0)
    (row,) = read_deck(out)
    info = json.loads((out / "deck.json").read_text())
    base = math.pi * (2.0 * math.tan(theta)) ** 2
    assert row["CD"] * info["reference"]["area_m2"] / base == pytest.approx(cp_mn, rel=2e-3)


def test_same_coefficients_as_panel_loads(tmp_path):
    # An STL written by trimesh (another program) gives the same coefficients as panel_loads on
    # the same surface.  STL stores float32 coordinates, so the surface is the float32-rounded
    # one; agreement to round-off (1e-12 relative: only the summation order may differ).
    capsule = trimesh.creation.icosphere(subdivisions=3, radius=0.5)
    capsule.apply_scale([3.0, 1.0, 0.4])
    stl = tmp_path / "body.stl"
    capsule.export(stl)
    rc, out = run(tmp_path, stl, "--mach", "4,8", "--alpha-deg=-2,3,7", "--area", "2.5",
                  "--length", "3", "--moment-point", "0.2,0,0.05")
    assert rc == 0
    verts = np.asarray(capsule.vertices, dtype=np.float32).astype(float)
    mesh = PanelMesh(verts, capsule.faces)
    r = Reference(area=2.5, length=3.0, moment_point=(0.2, 0.0, 0.05))
    a = np.radians([-2.0, 3.0, 7.0])
    loads = panel_loads(mesh, np.array([4.0, 8.0])[:, None], a[None, :], reference=r)
    rows = read_deck(out)
    for k, name in enumerate(("CL", "CD", "Cm", "CX", "CZ")):
        got = np.array([row[name] for row in rows]).reshape(2, 3)
        np.testing.assert_allclose(got, getattr(loads, name), rtol=1e-12, atol=1e-15,
                                   err_msg=name)
    assert (out / "deck.html").read_text().startswith("<!DOCTYPE html>")


@settings(max_examples=15, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(frame=st.sampled_from(list(Frame)), scale=st.sampled_from([1.0, 0.3048, 0.0254, 1e-3]))
def test_frame_and_unit_round_trip(tmp_path, frame, scale):
    # Invariant: writing the body-frame surface in another frame and unit, and reading it back
    # with that --frame/--units, gives the body-frame vertices (rotations by pi are exact;
    # the unit scale to 1e-15 relative).
    m = cone_along_x(math.radians(12.0), sections=16)
    units = {1.0: "m", 0.3048: "ft", 0.0254: "in", 1e-3: "mm"}[scale]
    fac = body_frame_factors(frame, units)
    written = trimesh.Trimesh(np.asarray(m.vertices) / fac, m.faces, process=False)
    path = tmp_path / f"c_{frame.value}_{units}.obj"
    written.export(path)
    back = read_surface(path, frame=frame, units=units).mesh
    assert back.volume == pytest.approx(m.volume, rel=1e-6)  # OBJ text keeps ~8 digits
    np.testing.assert_allclose(np.sort(back.vertices, axis=0), np.sort(m.vertices, axis=0),
                               atol=1e-6)
