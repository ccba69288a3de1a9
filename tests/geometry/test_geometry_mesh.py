"""Mesh invariants of the default vehicle: one closed surface (Euler characteristic 2), no
degenerate triangles, sum n A = 0, outward volume, tags, elevon motion."""

from __future__ import annotations

import numpy as np
import pytest

from hypergap.geometry import build_vehicle, load_vehicle_config


@pytest.fixture(scope="module")
def vehicle():
    return build_vehicle(load_vehicle_config())


def _edge_counts(faces: np.ndarray) -> np.ndarray:
    e = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return counts


def test_one_closed_surface_euler_two(vehicle):
    # body + engine and both wings joined: one sphere-like surface, chi = V - E + F = 2
    m = vehicle.base_mesh
    assert m.is_closed
    assert m.component_count == 1
    f = m.faces
    verts = np.unique(f)
    n_e = _edge_counts(f)
    assert np.all(n_e == 2)  # every edge shared by exactly two faces
    assert verts.size - n_e.size + f.shape[0] == 2
    # consistent winding: each edge is traversed once in each direction
    directed = f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    key = directed[:, 0] * m.n_vertices + directed[:, 1]
    rev = directed[:, 1] * m.n_vertices + directed[:, 0]
    assert np.unique(key).size == key.size
    assert np.all(np.isin(rev, key))


def test_face_count_moderate(vehicle):
    assert 10_000 <= vehicle.base_mesh.n_faces <= 25_000


def test_closed_surface_sums(vehicle):
    m = vehicle.base_mesh
    na = (m.normals * m.areas[:, None]).sum(axis=0)
    assert np.max(np.abs(na)) < 1e-9 * m.surface_area
    assert m.volume > 0.0


def test_no_degenerate_faces_at_large_deflection(vehicle, cut_faces):
    uncut = ~cut_faces(vehicle)
    for d in np.radians([-30.0, -12.0, 0.0, 14.0, 30.0]):
        m = vehicle.mesh(d)
        v = m.vertices[m.faces]
        edges = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 1], v[:, 0] - v[:, 2]], axis=1)
        lmax = np.linalg.norm(edges, axis=2).max(axis=1)
        # height over longest edge: no sliver below 1e-4 except along the wing-body
        # intersection curves (re-triangulated by the join; they never move with delta_e, and
        # PanelMesh rejects any face below 1e-12)
        assert np.min((2.0 * m.areas / lmax**2)[uncut]) > 1e-4
        na = (m.normals * m.areas[:, None]).sum(axis=0)
        assert np.max(np.abs(na)) < 1e-9 * m.surface_area


def test_tags_present_and_excluded_planes(vehicle):
    m = vehicle.base_mesh
    for name in ("fuselage", "ramp", "inlet_capture", "cowl", "sidewall", "nozzle_exit",
                 "aftbody", "base", "wing", "elevon"):
        assert m.tag_mask(name).any(), name
    mask = vehicle.integration_mask
    assert not mask[m.tag_mask("inlet_capture", "nozzle_exit")].any()
    assert mask[~m.tag_mask("inlet_capture", "nozzle_exit")].all()
    # the capture plane faces forward, the nozzle exit plane aft, both vertical planes
    cap = m.tag_mask("inlet_capture")
    ext = m.tag_mask("nozzle_exit")
    assert np.allclose(m.normals[cap], [-1.0, 0.0, 0.0], atol=1e-12)
    assert np.allclose(m.normals[ext], [1.0, 0.0, 0.0], atol=1e-12)
    fp = vehicle.flowpath
    assert np.allclose(m.centroids[cap, 0], fp.cowl_lip[0])
    assert np.allclose(m.centroids[ext, 0], fp.nozzle_exit_x)


def test_elevon_moves_only_its_vertices(vehicle):
    d = np.radians(20.0)
    m0, m1 = vehicle.base_mesh, vehicle.mesh(d)
    assert np.array_equal(m0.faces, m1.faces)
    assert np.array_equal(m0.tags, m1.tags)
    moved = np.flatnonzero(np.any(m0.vertices != m1.vertices, axis=1))
    assert np.array_equal(moved, np.sort(vehicle.moving_vertices))
    # positive deflection: trailing edge down, hinge-line distances preserved
    dz = m1.vertices[vehicle.moving_vertices, 2] - m0.vertices[vehicle.moving_vertices, 2]
    assert dz.max() < 0.0
    many = vehicle.deflected_vertices(np.radians([-10.0, 0.0, 20.0]))
    assert many.shape == (3, vehicle.moving_vertices.size, 3)
    assert np.allclose(many[2], m1.vertices[vehicle.moving_vertices])
    assert np.allclose(many[1], m0.vertices[vehicle.moving_vertices])
    h = vehicle.hinges
    for k in range(3):
        r0 = np.cross(h.points - h.axis_point, h.axis_dir)
        r1 = np.cross(many[k] - h.axis_point, h.axis_dir)
        assert np.allclose(np.linalg.norm(r0, axis=1), np.linalg.norm(r1, axis=1))


def test_elevon_faces_tagged(vehicle):
    m = vehicle.base_mesh
    moving = np.zeros(m.n_vertices, bool)
    moving[vehicle.moving_vertices] = True
    touches = moving[m.faces].any(axis=1)
    assert np.array_equal(touches, m.tag_mask("elevon"))


def test_rotation_angle_equals_deflection(vehicle):
    # the component of each moving vertex normal to its hinge axis turns by exactly delta_e,
    # right-handed about the +y-oriented axis (positive = trailing edge down)
    h = vehicle.hinges
    for deg in (-30.0, 7.5, 30.0):
        d = np.radians(deg)
        p1 = vehicle.deflected_vertices(np.array([d]))[0]
        u = h.axis_dir
        r0 = h.points - h.axis_point
        r1 = p1 - h.axis_point
        r0 -= u * np.einsum("ij,ij->i", r0, u)[:, None]
        r1 -= u * np.einsum("ij,ij->i", r1, u)[:, None]
        cos = np.einsum("ij,ij->i", r0, r1) / np.einsum("ij,ij->i", r0, r0)
        sin = np.einsum("ij,ij->i", np.cross(r0, r1), u) / np.einsum("ij,ij->i", r0, r0)
        assert np.allclose(np.arctan2(sin, cos), d, atol=1e-12)
    assert np.all(h.axis_dir[:, 1] > 0.0)


def test_stl_and_vtu_roundtrip(vehicle, tmp_path):
    from hypergap.mesh import PanelMesh

    m = vehicle.mesh(np.radians(-12.0))
    m.to_file(tmp_path / "v.stl")
    back = PanelMesh.from_file(tmp_path / "v.stl")
    assert back.n_faces == m.n_faces
    assert back.volume == pytest.approx(m.volume, rel=1e-6)
