"""The joined vehicle surface (hypergap.geometry.join) against the separate shells it is made of.

Independent of the boolean library: points are classified inside/outside a closed shell by the
generalized winding number (Van Oosterom & Strackee 1983; ``winding`` fixture), and the union's
area and volume are bounded from the input shells alone.  For a union of closed surfaces the
boundary is exactly the parts of each shell lying outside all the others, so

* area:   A = sum over input faces of A_f * (outside fraction of f);
* volume: V = (1/3) sum over input faces of (r_f . n_f) A_f * (outside fraction of f)
  (divergence theorem, Gauss);

a face whose three vertices are outside (inside) the other shells counts 1 (0); a face with
mixed vertices is cut by an intersection curve and its outside fraction lies in [0, 1], which
bounds the estimate.
"""

from __future__ import annotations

import numpy as np
import pytest

from hypergap.geometry import build_vehicle, load_vehicle_config
from hypergap.geometry.join import join_shells
from hypergap.geometry.vehicle import vehicle_shells


@pytest.fixture(scope="module")
def vehicle():
    return build_vehicle(load_vehicle_config())


@pytest.fixture(scope="module")
def parts(vehicle):
    return vehicle_shells(vehicle.fuselage, vehicle.wing, vehicle.config.mesh)


@pytest.fixture(scope="module")
def vertex_inside(parts, winding):
    """Per shell: its vertices lying inside one of the other shells (winding number > 1/2)."""
    out = []
    for k, (v, _, _, _) in enumerate(parts):
        inside = np.zeros(v.shape[0], dtype=bool)
        for j, (vj, fj, _, _) in enumerate(parts):
            if j == k:
                continue
            # only vertices within the other shell's bounding box can be inside it
            lo, hi = vj.min(axis=0), vj.max(axis=0)
            cand = np.flatnonzero(np.all((v >= lo) & (v <= hi), axis=1))
            wn = winding(v[cand], vj[fj])
            inside[cand[wn > 0.5]] = True
        out.append(inside)
    return out


def test_faces_inside_another_shell_are_removed(vehicle, parts, vertex_inside):
    # every input face with its three vertices inside another shell (the wing-root caps, the
    # buried fairing, the body under it) is gone from the union; faces with all three outside
    # and not cut are kept unchanged
    j = join_shells([(v, f) for v, f, _, _ in parts])
    offs = np.cumsum([0] + [p[1].shape[0] for p in parts])
    n_in = np.concatenate([ins[p[1]].sum(axis=1) for p, ins in zip(parts, vertex_inside)])
    present = np.zeros(offs[-1], dtype=bool)
    present[j.origin] = True
    assert (n_in == 3).sum() > 100  # the test exercises buried faces
    assert not np.any(present & (n_in == 3))
    kept = np.zeros(offs[-1], dtype=bool)
    kept[j.origin[~j.cut]] = True
    assert np.all(~kept | (n_in == 0))
    # the wing-root caps (the faces on the first ring of each wing shell: the fairing's inner
    # end) are all buried: none survives
    n_loop = vehicle.wing.grid()[0].shape[1]
    for k in (1, 2):
        cap = offs[k] + np.flatnonzero(np.all(parts[k][1] < n_loop, axis=1))
        assert cap.size == n_loop - 2 and not np.any(present[cap])


def test_no_wetted_face_inside_another_shell(vehicle, parts, winding):
    m = vehicle.base_mesh
    shell = vehicle.surface_parts
    for k, (v, f, _, _) in enumerate(parts):
        others = np.flatnonzero(shell != k)
        cen = m.centroids[others]
        lo, hi = v.min(axis=0), v.max(axis=0)
        cand = others[np.all((cen >= lo) & (cen <= hi), axis=1)]
        if k == 0:  # of the wings' faces, those near the body (fairings and root strips)
            cand = cand[np.abs(m.centroids[cand, 1]) < vehicle.wing.root_y + 0.3]
        cand = cand[::max(1, cand.size // 400)]  # an even sample of at most ~400 (run time)
        wn = winding(m.centroids[cand], v[f])
        # outside a closed surface the winding number is 0 (1 inside); 1e-6 leaves room for
        # the rounding of the solid-angle sum near the intersection curves
        assert cand.size > 100
        assert np.max(np.abs(wn)) < 1e-6


def _bounds(parts, vertex_inside, origin_point):
    area_lo = area_hi = vol_lo = vol_hi = 0.0
    for (v, f, _, _), ins in zip(parts, vertex_inside):
        p = v[f]
        cr = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        a = 0.5 * np.linalg.norm(cr, axis=1)
        vol = np.einsum("ij,ij->i", p.mean(axis=1) - origin_point, cr) / 6.0  # (r.n) A / 3
        n_in = ins[f].sum(axis=1)
        out, mixed = n_in == 0, (n_in > 0) & (n_in < 3)
        area_lo += a[out].sum()
        area_hi += a[out].sum() + a[mixed].sum()
        vol_lo += vol[out].sum() + np.minimum(vol[mixed], 0.0).sum()
        vol_hi += vol[out].sum() + np.maximum(vol[mixed], 0.0).sum()
    return area_lo, area_hi, vol_lo, vol_hi


def test_area_and_volume_bounded_by_the_shells(vehicle, parts, vertex_inside):
    m = vehicle.base_mesh
    # moments about the starboard root mid-chord: small lever arms along the cut
    w = vehicle.wing
    o = np.array([w.root_le_x + 0.5 * w.config.root_chord, 0.0, w.root_z])
    a_lo, a_hi, v_lo, v_hi = _bounds(parts, vertex_inside, o)
    assert a_lo <= m.surface_area <= a_hi
    assert v_lo <= m.volume <= v_hi
    # and the bounds are tight: the cut faces are a small part of the whole
    assert a_hi - a_lo < 0.1 * m.surface_area
    assert v_hi - v_lo < 0.05 * m.volume


def test_change_against_the_three_shell_surface(vehicle, shells):
    # the bare three shells (wings touching the body at the chine) versus the joined surface:
    # the join removes the two root caps (wetted before) and adds the exposed fairings, so
    # area change = fairing exposed - 2 root caps; the fairings only add volume
    bare = shells(vehicle)
    m = vehicle.base_mesh
    w = vehicle.wing
    pts, _ = w.grid()
    root = pts[0]
    # root cap area, closed form of the section: t_r c_r * int T dxi (shoelace of the ring)
    x, z = root[:, 0], root[:, 2]
    cap = 0.5 * abs(np.dot(x, np.roll(z, -1)) - np.dot(z, np.roll(x, -1)))
    xi = np.linspace(0.0, 1.0, 200001)
    exact_cap = w.config.root_thickness * w.config.root_chord * float(
        np.trapezoid(w.thickness_curve(xi), xi))
    assert cap == pytest.approx(exact_cap, rel=2e-2)  # polygon vs curve (48-point ring)
    shell = vehicle.surface_parts
    fairing = 0.0
    for k in (1, 2):
        sel = (shell == k) & (np.abs(m.centroids[:, 1]) < w.root_y)
        fairing += m.areas[sel].sum()
    body_new = m.areas[shell == 0].sum()
    body_old = bare.areas[bare.face_component == bare.face_component[0]].sum()
    d_area = m.surface_area - bare.surface_area
    assert d_area == pytest.approx(fairing - 2.0 * cap - (body_old - body_new), rel=1e-9)
    assert body_new < body_old  # the body under the fairings is gone
    assert m.volume > bare.volume


def test_tags_and_elevons_kept(vehicle, shells):
    bare = shells(vehicle)
    m = vehicle.base_mesh
    # the elevons are far from the cut: same faces, same area, same moving vertices
    assert m.areas[m.tag_mask("elevon")].sum() == pytest.approx(
        bare.areas[bare.tag_mask("elevon")].sum(), rel=1e-12)
    for name in ("ramp", "inlet_capture", "cowl", "sidewall", "nozzle_exit", "aftbody", "base"):
        assert m.areas[m.tag_mask(name)].sum() == pytest.approx(
            bare.areas[bare.tag_mask(name)].sum(), rel=1e-12), name
    mv = m.vertices[vehicle.moving_vertices]
    assert mv.shape[0] == 500 and np.all(np.abs(mv[:, 1]) > vehicle.wing.root_y)
    # deflected: the elevon faces rotate rigidly (areas kept), the surface stays closed
    d = np.radians(20.0)
    md = vehicle.mesh(d)
    el = m.tag_mask("elevon")
    assert md.is_closed and md.euler_characteristic == 2
    moved = np.zeros(m.n_vertices, dtype=bool)
    moved[vehicle.moving_vertices] = True
    rigid = el & moved[m.faces].all(axis=1)
    assert rigid.sum() > 100
    np.testing.assert_allclose(md.areas[rigid], m.areas[rigid], rtol=1e-12)


def test_build_is_deterministic(vehicle):
    again = build_vehicle(load_vehicle_config())
    assert np.array_equal(again.base_mesh.vertices, vehicle.base_mesh.vertices)
    assert np.array_equal(again.base_mesh.faces, vehicle.base_mesh.faces)
    assert np.array_equal(again.base_mesh.tags, vehicle.base_mesh.tags)
