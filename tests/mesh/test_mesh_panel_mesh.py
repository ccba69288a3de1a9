"""PanelMesh: derived arrays, topology checks with clear errors, I/O round trips."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.aero.primitives import diamond_prism, ellipsoid, flat_plate, prism, wedge_prism
from hypergap.mesh.panel_mesh import PanelMesh
from hypergap.validation import InputError

CUBE_V = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]],
    dtype=float,
)
CUBE_F = np.array(
    [
        [0, 2, 1], [0, 3, 2],  # z = 0, normal -z
        [4, 5, 6], [4, 6, 7],  # z = 1, normal +z
        [0, 1, 5], [0, 5, 4],  # y = 0, normal -y
        [2, 3, 7], [2, 7, 6],  # y = 1, normal +y
        [1, 2, 6], [1, 6, 5],  # x = 1, normal +x
        [0, 4, 7], [0, 7, 3],  # x = 0, normal -x
    ]
)  # fmt: skip


def rotation(ax, ay, az):
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def test_cube_derived_arrays():
    m = PanelMesh(CUBE_V, CUBE_F)
    assert m.n_faces == 12 and m.n_vertices == 8 and m.n_edges == 18
    assert m.volume == pytest.approx(1.0, rel=1e-14)
    assert m.surface_area == pytest.approx(6.0, rel=1e-14)
    assert m.euler_characteristic == 2 and m.component_count == 1 and m.is_closed
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, rtol=1e-15)
    # outward: each normal points away from the cube centre
    assert np.all(np.einsum("ij,ij->i", m.normals, m.centroids - 0.5) > 0)
    np.testing.assert_allclose(m.areas, 0.5)
    np.testing.assert_allclose(m.normals[0], [0, 0, -1], atol=1e-15)


def test_arrays_are_read_only():
    m = PanelMesh(CUBE_V, CUBE_F)
    for arr in (m.vertices, m.faces, m.normals, m.areas, m.centroids, m.tags):
        with pytest.raises(ValueError):
            arr[0] = 0


def test_ellipsoid_volume_converges_to_exact():
    # exact ellipsoid volume 4/3 pi a b c; an inscribed polyhedron converges from below
    a, b, c = 4.0, 1.0, 0.6
    exact = 4.0 / 3.0 * np.pi * a * b * c
    errs = [(exact - ellipsoid((a, b, c), k).volume) / exact for k in (3, 4, 5)]
    assert all(e > 0 for e in errs)
    assert errs[2] < 6e-4 and errs[1] / errs[2] == pytest.approx(4.0, rel=0.05)  # O(h^2)


def test_flipped_face_is_reported_and_can_be_fixed():
    m = ellipsoid((1, 1, 1), 2)
    faces = m.faces.copy()
    faces[7] = faces[7][::-1]
    with pytest.raises(InputError, match=r"3 edges with inconsistent winding.*face.? .*7"):
        PanelMesh(m.vertices, faces)
    fixed = PanelMesh(m.vertices, faces, orient="outward")
    np.testing.assert_allclose(fixed.normals, m.normals, atol=1e-15)
    assert fixed.n_faces == m.n_faces


def test_inward_mesh_is_an_error_unless_oriented():
    m = ellipsoid((1, 2, 3), 2)
    with pytest.raises(InputError, match="wound inward"):
        PanelMesh(m.vertices, m.faces[:, ::-1])
    fixed = PanelMesh(m.vertices, m.faces[:, ::-1], orient="outward")
    assert fixed.volume == pytest.approx(m.volume, rel=1e-14)
    np.testing.assert_allclose(fixed.normals, m.normals, atol=1e-15)


def test_open_mesh_needs_allow_open():
    with pytest.raises(InputError, match=r"3 open \(boundary\) edges.*allow_open"):
        PanelMesh(CUBE_V, CUBE_F[1:])
    m = PanelMesh(CUBE_V, CUBE_F[1:], allow_open=True)
    assert not m.is_closed and m.n_faces == 11


def test_non_manifold_edge():
    v = np.vstack([CUBE_V, [[0.5, -1.0, 0.0]]])
    f = np.vstack([CUBE_F, [[0, 1, 8]]])  # a fin on the cube edge 0-1
    with pytest.raises(InputError, match=r"1 non-manifold edges.*\[0, 1\]"):
        PanelMesh(v, f)


def test_degenerate_faces_are_reported_not_dropped():
    v = np.vstack([CUBE_V, [[0.5, 0.0, 0.0]]])  # on the edge 0-1
    f = np.vstack([CUBE_F, [[0, 8, 1]]])
    with pytest.raises(InputError, match=r"1 degenerate \(zero-area\) faces; first is face 12"):
        PanelMesh(v, f, allow_open=True)
    f2 = CUBE_F.copy()
    f2[3] = [4, 4, 7]
    with pytest.raises(InputError, match="degenerate"):
        PanelMesh(CUBE_V, f2, allow_open=True)


@pytest.mark.parametrize(
    "vertices, faces, match",
    [
        (CUBE_V[:, :2], CUBE_F, "vertices must have shape"),
        (CUBE_V, CUBE_F[:, :2], "faces must have shape"),
        (CUBE_V, CUBE_F + 1, r"faces with vertex indices outside \[0, 7\]"),
        (np.where(np.arange(24).reshape(8, 3) == 5, np.nan, CUBE_V), CUBE_F, "non-finite"),
        (CUBE_V, CUBE_F * 1.5, "integer"),
    ],
)
def test_malformed_input(vertices, faces, match):
    with pytest.raises(InputError, match=match):
        PanelMesh(vertices, faces)


def test_tags_and_masks():
    tags = np.r_[np.zeros(10, int), [1, 1]]
    m = PanelMesh(CUBE_V, CUBE_F, tags, ("body", "inlet"))
    assert m.tag_mask("inlet").sum() == 2
    assert m.tag_mask("body", "inlet").all()
    with pytest.raises(InputError, match="'nozzle' is not one of"):
        m.tag_mask("nozzle")
    with pytest.raises(InputError, match=r"tag outside \[0, 1\]"):
        PanelMesh(CUBE_V, CUBE_F, tags + 1, ("body", "inlet"))
    with pytest.raises(InputError, match="unique"):
        PanelMesh(CUBE_V, CUBE_F, tags, ("a", "a"))
    assert PanelMesh(CUBE_V, CUBE_F, tags).tag_names == ("tag0", "tag1")


def test_two_components():
    m = PanelMesh(np.vstack([CUBE_V, CUBE_V + 3.0]), np.vstack([CUBE_F, CUBE_F + 8]))
    assert m.component_count == 2 and m.euler_characteristic == 4
    assert m.volume == pytest.approx(2.0)


def test_with_vertices_moves_geometry_keeps_connectivity():
    m = ellipsoid((2, 1, 1), 3)
    m2 = m.with_vertices(m.vertices * 2.0)
    assert m2.faces is m.faces and m2.tag_names == m.tag_names
    assert m2.volume == pytest.approx(8.0 * m.volume, rel=1e-13)
    np.testing.assert_allclose(m2.normals, m.normals, atol=1e-14)
    flat = m.vertices.copy()
    flat[:, 2] = 0.0
    with pytest.raises(InputError, match="degenerate"):
        m.with_vertices(flat)
    with pytest.raises(InputError, match="shape"):
        m.with_vertices(m.vertices[:-1])


def test_primitives_have_exact_volumes():
    d = np.radians(10.0)
    # rhombus area = chord * thickness / 2 with thickness = chord tan(d)
    assert diamond_prism(2.0, d, 3.0).volume == pytest.approx(0.5 * 2.0 * (2.0 * np.tan(d)) * 3.0)
    assert wedge_prism(1.0, d, 2.0).volume == pytest.approx(np.tan(d) * 2.0)
    assert flat_plate(1.0, 1e-3, 2.0).volume == pytest.approx(2e-3)
    with pytest.raises(InputError):
        prism([(0, 0), (1, 0)], 1.0)


def test_merge_tol_in_constructor():
    soup_v = CUBE_V[CUBE_F.ravel()] + 1e-12 * np.arange(36)[:, None]
    soup_f = np.arange(36).reshape(12, 3)
    with pytest.raises(InputError, match="open"):
        PanelMesh(soup_v, soup_f)
    m = PanelMesh(soup_v, soup_f, merge_tol=1e-9)
    assert m.n_vertices == 8 and m.is_closed and m.volume == pytest.approx(1.0)


def _write_ascii_stl(path, vertices, faces):
    lines = ["solid soup"]
    for tri in vertices[faces]:
        lines += ["facet normal 0 0 0", " outer loop"]
        lines += [f"  vertex {x:.17g} {y:.17g} {z:.17g}" for x, y, z in tri]
        lines += [" endloop", "endfacet"]
    lines.append("endsolid soup")
    path.write_text("\n".join(lines) + "\n")


def test_stl_triangle_soup_is_merged_on_load(tmp_path):
    # each facet carries its own copies of the vertices, perturbed below the merge tolerance
    soup_v = CUBE_V[CUBE_F.ravel()] + 1e-12 * np.sin(np.arange(108)).reshape(36, 3)
    p = tmp_path / "cube.stl"
    _write_ascii_stl(p, soup_v, np.arange(36).reshape(12, 3))
    m = PanelMesh.from_file(p)
    assert m.n_vertices == 8 and m.n_faces == 12 and m.is_closed
    assert m.volume == pytest.approx(1.0, rel=1e-10)


def test_binary_stl_round_trip(tmp_path):
    m = ellipsoid((4, 1, 0.6), 3)
    p = tmp_path / "body.stl"
    m.to_file(p)
    r = PanelMesh.from_file(p)
    assert (r.n_faces, r.n_vertices) == (m.n_faces, m.n_vertices)
    assert r.volume == pytest.approx(m.volume, rel=1e-6)  # STL stores float32


@pytest.mark.parametrize("suffix", [".vtu", ".vtk"])
def test_vtk_round_trip_keeps_tags_and_cell_data(tmp_path, suffix):
    m0 = ellipsoid((4, 1, 0.6), 2)
    tags = (m0.centroids[:, 0] > 2.0).astype(int)
    m = PanelMesh(m0.vertices, m0.faces, tags, ("body", "nozzle_exit"))
    p = tmp_path / f"body{suffix}"
    m.to_file(p, cell_data={"cp": np.linspace(0, 1, m.n_faces)})
    r = PanelMesh.from_file(p)
    assert r.tag_names == ("body", "nozzle_exit")
    np.testing.assert_array_equal(r.tags, tags)
    np.testing.assert_allclose(r.vertices, m.vertices)
    np.testing.assert_array_equal(r.faces, m.faces)


def test_obj_round_trip_and_bad_paths(tmp_path):
    m = ellipsoid((1, 1, 1), 2)
    m.to_file(tmp_path / "s.obj")
    r = PanelMesh.from_file(tmp_path / "s.obj")
    np.testing.assert_allclose(r.normals, m.normals, atol=1e-12)
    with pytest.raises(InputError, match="suffix"):
        m.to_file(tmp_path / "s.xyz")
    with pytest.raises(InputError, match="does not exist"):
        PanelMesh.from_file(tmp_path / "missing.stl")
    with pytest.raises(InputError, match="first dimension"):
        m.to_file(tmp_path / "s.vtu", cell_data={"cp": np.zeros(3)})
    with pytest.raises(InputError, match="cannot store cell data"):
        m.to_file(tmp_path / "s.stl", cell_data={"cp": np.zeros(m.n_faces)})


angles = st.floats(-np.pi, np.pi, allow_nan=False)


@settings(max_examples=25, deadline=None)
@given(
    axes=st.tuples(*[st.floats(0.2, 5.0)] * 3),
    rot=st.tuples(angles, angles, angles),
    shift=st.tuples(*[st.floats(-10.0, 10.0)] * 3),
)
def test_closed_mesh_invariants(axes, rot, shift):
    # Gauss: the vector area of a closed surface vanishes; volume and area are invariant
    # under rigid motions
    m = ellipsoid(axes, 2)
    r = rotation(*rot)
    moved = PanelMesh(m.vertices @ r.T + np.asarray(shift), m.faces)
    scale = max(axes) ** 2
    for mesh in (m, moved):
        np.testing.assert_allclose(
            (mesh.normals * mesh.areas[:, None]).sum(axis=0), 0.0, atol=1e-13 * scale * mesh.n_faces
        )
    assert moved.volume == pytest.approx(m.volume, rel=1e-11)
    assert moved.surface_area == pytest.approx(m.surface_area, rel=1e-11)
    np.testing.assert_allclose(moved.normals, m.normals @ r.T, atol=1e-11)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), inward=st.booleans())
def test_orient_outward_repairs_any_pattern_of_flipped_faces(seed, inward):
    # mirrored/flipped patches: any subset of flipped faces on any of two components is
    # re-wound to the consistent outward orientation, with no face lost
    m = ellipsoid((2.0, 1.0, 0.7), 2)
    v = np.vstack([m.vertices, m.vertices + 5.0])
    f = np.vstack([m.faces, (m.faces[:, ::-1] if inward else m.faces) + m.n_vertices])
    flip = np.random.default_rng(seed).random(f.shape[0]) < 0.4
    f[flip] = f[flip][:, ::-1]
    r = PanelMesh(v, f, orient="outward")
    assert r.n_faces == f.shape[0] and r.component_count == 2
    np.testing.assert_allclose(r.normals, np.vstack([m.normals, m.normals]), atol=1e-15)
