"""Mesh volume and areas against an independent quadrature of the same CST surfaces, for the
default vehicle and for random variations of it (hypothesis).

The quadrature integrates the analytic body and bare wings, so it is compared with the three
separate shells before the join (``shells`` fixture, tests/geometry/conftest.py); the joined
surface is checked against those shells in test_geometry_join.py."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hypergap.geometry import build_vehicle, load_vehicle_config
from hypergap.geometry.fuselage import ENGINE_SIDE_MARGIN
from hypergap.geometry.quadrature import vehicle_quadrature

TOL = 5e-3  # issue 3: within 0.5 % of an independent quadrature


@pytest.fixture(scope="module")
def vehicle():
    return build_vehicle(load_vehicle_config())


def _rel(a, b):
    return abs(a / b - 1.0)


def _figures(m):
    """(volume, wetted area, planform area) of a mesh, as Vehicle defines them."""
    wet = ~m.tag_mask("inlet_capture", "nozzle_exit")
    return (m.volume, float(m.areas[wet].sum()),
            float(-(m.areas * np.minimum(m.normals[:, 2], 0.0)).sum()))


def test_default_volume_and_areas(vehicle, shells):
    q = vehicle_quadrature(vehicle)
    m = shells(vehicle)
    vol, wet, plan = _figures(m)
    assert _rel(vol, q.volume) < TOL
    assert _rel(wet, q.wetted_area) < TOL
    assert _rel(plan, q.planform_area) < TOL
    assert _rel(m.areas[m.tag_mask("base")].sum(), q.base_area) < TOL


def test_refinement_converges_at_second_order(shells):
    cfg = load_vehicle_config()
    q = vehicle_quadrature(build_vehicle(cfg))
    errs = []
    for k in (1, 2):
        mc = cfg.mesh
        fine = dataclasses.replace(
            mc, body_stations=mc.body_stations * k, upper_points=mc.upper_points * k,
            lower_points=mc.lower_points * k, engine_points=mc.engine_points * k,
            wall_points=mc.wall_points * k, wing_chord_points=mc.wing_chord_points * k,
            wing_span_points=mc.wing_span_points * k)
        v = build_vehicle(dataclasses.replace(cfg, mesh=fine))
        errs.append(abs(shells(v).volume / q.volume - 1.0))
    # polygonal approximation of smooth surfaces: error ~ h^2 (a factor ~4 per halving)
    assert errs[1] < errs[0] / 2.5


def test_wing_component_alone(shells):
    # Wing volume, closed form: b I_T (t_r c_r + (t_r dc + c_r dt)/2 + dt dc/3) with
    # I_T = int T dxi; compare with the mesh volume of one wing component.
    v = build_vehicle(load_vehicle_config())
    m = shells(v)
    w = v.wing.config
    it = v.wing.thickness_curve(np.linspace(0, 1, 200001))
    i_t = float(np.trapezoid(it, dx=1.0 / 200000))
    dt, dc = w.tip_thickness - w.root_thickness, w.tip_chord - w.root_chord
    exact = w.semispan * i_t * (w.root_thickness * w.root_chord
                                + 0.5 * (w.root_thickness * dc + w.root_chord * dt)
                                + dt * dc / 3.0)
    p = m.vertices[m.faces]
    vol6 = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))
    comp = m.face_component
    wing_comp = comp[m.tag_mask("wing")][0]
    vol = vol6[comp == wing_comp].sum() / 6.0
    assert _rel(vol, exact) < TOL


def test_winding_number_sanity(vehicle, winding):
    # a point well inside the body has winding number 1
    m = vehicle.base_mesh
    comp = m.face_component
    body = comp[m.tag_mask("fuselage")][0]
    x = 15.0
    z = 0.5 * (vehicle.fuselage.top(x) + vehicle.layout.keel(np.array([x]))[0])
    wn = winding(np.array([[x, 0.0, float(z)]]), m.vertices[m.faces[comp == body]])
    assert wn[0] == pytest.approx(1.0, abs=1e-9)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    sweep=st.floats(40.0, 62.0),
    semispan=st.floats(2.0, 5.0),
    tip_chord=st.floats(1.5, 4.0),
    incidence=st.floats(-3.0, 3.0),
    width_fraction=st.floats(0.55, 0.98),
    lip_x=st.floats(8.5, 10.5),
    chord_fraction=st.floats(0.15, 0.4),
    stations=st.integers(60, 120),
    delta_e=st.floats(-30.0, 30.0),
)
def test_invariants_over_designs(sweep, semispan, tip_chord, incidence, width_fraction, lip_x,
                                 chord_fraction, stations, delta_e, vehicle, shells,
                                 cut_faces):
    cfg = load_vehicle_config()
    # the engine must fit under the body with its side margin (else refused by design, tested
    # in test_geometry_config): draw the width as a fraction of the widest that fits behind
    # this cowl lip (the fuselage is not varied here, so the default vehicle's body serves)
    lay = vehicle.layout
    xe = np.linspace(lip_x, lay.nozzle_exit_x, 401)
    widest = 2.0 * float(np.min(vehicle.fuselage.half_width(xe))) / (1.0 + ENGINE_SIDE_MARGIN)
    width = width_fraction * widest
    L, c_r = cfg.fuselage.length, cfg.wing.root_chord
    reach = max(c_r, semispan * np.tan(np.radians(sweep)) + tip_chord)
    le_pos = min(0.62, (L - 0.2 - reach) / L)  # keep the wing on the body (else refused)
    cfg = dataclasses.replace(
        cfg,
        wing=dataclasses.replace(cfg.wing, leading_edge_sweep=np.radians(sweep),
                                 semispan=semispan, tip_chord=tip_chord,
                                 incidence=np.radians(incidence), leading_edge_position=le_pos),
        engine=dataclasses.replace(cfg.engine, width=width, cowl_lip_x=lip_x),
        elevon=dataclasses.replace(cfg.elevon, chord_fraction=chord_fraction),
        mesh=dataclasses.replace(cfg.mesh, body_stations=stations),
    )
    v = build_vehicle(cfg)
    m = v.mesh(np.radians(delta_e))
    assert m.is_closed and m.component_count == 1
    assert m.euler_characteristic == 2  # one sphere: body and wings joined
    na = (m.normals * m.areas[:, None]).sum(axis=0)
    assert np.max(np.abs(na)) < 1e-9 * m.surface_area
    q = vehicle_quadrature(v)
    vol, wet, plan = _figures(shells(v))
    assert _rel(vol, q.volume) < TOL
    assert _rel(wet, q.wetted_area) < TOL
    assert _rel(plan, q.planform_area) < TOL
    # the join only adds the fairings outside the body: volume and planform grow
    assert v.volume > vol and v.planform_area > plan
    # deflection keeps every face not cut by the join far from degenerate
    e = m.vertices[m.faces]
    lmax = np.linalg.norm(e - np.roll(e, 1, axis=1), axis=2).max(axis=1)
    uncut = ~cut_faces(v)
    assert np.min((2.0 * m.areas / lmax**2)[uncut]) > 1e-4
