"""Bad meshes are refused with where the defect is (exit 2, one line), or repaired on request.

The geometry is a trimesh box (made outside this project), damaged by the test.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest
import trimesh

from hypergap.aero.importers import read_cart3d_tri, read_surface
from hypergap.cli import main
from hypergap.validation import InputError


def box():
    m = trimesh.creation.box(extents=(2.0, 1.0, 0.5))
    return np.asarray(m.vertices, float), np.asarray(m.faces, np.int64)


def write_tri(path, verts, faces, comps=None):
    """Cart3D .tri (ASCII): nVerts nTris, coordinates, 1-based triangles, optional ids."""
    lines = [f"{len(verts)} {len(faces)}"]
    lines += [" ".join(repr(float(c)) for c in v) for v in verts]
    lines += [" ".join(str(int(i) + 1) for i in f) for f in faces]
    if comps is not None:
        lines += [str(int(c)) for c in comps]
    path.write_text("\n".join(lines) + "\n")
    return path


def cli(tmp_path, mesh_file, *extra, capsys):
    rc = main(["aero", str(mesh_file), "--out", str(tmp_path / "out"), "--mach", "6",
               "--alpha-deg", "2", *extra])
    err = capsys.readouterr().err.strip()
    return rc, err


def deck_row(tmp_path):
    with open(tmp_path / "out" / "deck.csv", newline="") as fh:
        return next(csv.DictReader(fh))


def test_open_mesh_refused_and_not_repaired(tmp_path, capsys):
    v, f = box()
    path = write_tri(tmp_path / "open.tri", v, f[1:])
    for extra in ((), ("--repair",)):
        rc, err = cli(tmp_path, path, *extra, capsys=capsys)
        assert rc == 2
        assert len(err.splitlines()) == 1
        assert "3 open (boundary) edges" in err and "first is edge" in err


def test_flipped_face_refused_then_repaired(tmp_path, capsys):
    v, f = box()
    rc, _ = cli(tmp_path, write_tri(tmp_path / "good.tri", v, f), capsys=capsys)
    assert rc == 0
    good = deck_row(tmp_path)
    bad = f.copy()
    bad[5] = bad[5][::-1]
    path = write_tri(tmp_path / "flipped.tri", v, bad)
    rc, err = cli(tmp_path, path, capsys=capsys)
    assert rc == 2 and len(err.splitlines()) == 1
    assert "3 edges with inconsistent winding" in err and "--repair" in err
    rc, _ = cli(tmp_path, path, "--repair", capsys=capsys)
    assert rc == 0
    fixed = deck_row(tmp_path)
    for k in ("CL", "CD", "Cm"):  # the repaired surface is the good one: same arithmetic
        assert float(fixed[k]) == pytest.approx(float(good[k]), rel=1e-12, abs=1e-15)
    imported = read_surface(path, repair=True)
    assert imported.rewound_faces == 1 and imported.dropped_faces == 0


def test_all_faces_inward_refused_then_repaired(tmp_path, capsys):
    v, f = box()
    path = write_tri(tmp_path / "inward.tri", v, f[:, ::-1])
    rc, err = cli(tmp_path, path, capsys=capsys)
    assert rc == 2 and "wound inward" in err
    assert read_surface(path, repair=True).rewound_faces == 12


def test_degenerate_face_refused_then_dropped(tmp_path, capsys):
    v, f = box()
    # a zero-area sliver on an existing edge, with a repeated vertex: degenerate
    bad = np.r_[f, [[f[0, 0], f[0, 1], f[0, 1]]]]
    path = write_tri(tmp_path / "sliver.tri", v, bad)
    rc, err = cli(tmp_path, path, capsys=capsys)
    assert rc == 2 and len(err.splitlines()) == 1
    assert "1 degenerate (zero-area) faces; first is face 12" in err
    rc, _ = cli(tmp_path, path, "--repair", capsys=capsys)
    assert rc == 0
    assert read_surface(path, repair=True).dropped_faces == 1


def test_non_manifold_edge_refused(tmp_path, capsys):
    # two boxes sharing one edge: four faces meet on it
    v, f = box()
    shift = np.array([2.0, 0.0, 0.5])  # edge x = 1, z = 0.25 of the first = x = -1, z = -0.25
    moved = v + shift
    # the second box reuses the first box's vertex indices on the shared edge
    same = np.all(np.abs(moved[:, None, :] - v[None, :, :]) < 1e-12, axis=2)
    assert same.sum() == 2
    index = np.arange(len(v)) + len(v)
    index[same.any(axis=1)] = np.argmax(same, axis=1)[same.any(axis=1)]
    v2 = np.r_[v, moved]
    f2 = np.r_[f, index[f]]
    path = write_tri(tmp_path / "pair.tri", v2, f2)
    for extra in ((), ("--repair",)):
        rc, err = cli(tmp_path, path, *extra, capsys=capsys)
        assert rc == 2 and len(err.splitlines()) == 1
        assert "non-manifold edges" in err and "shared by faces" in err


def test_duplicate_vertices_need_repair_outside_stl(tmp_path, capsys):
    # a triangle soup in .tri (each face with its own corners) is open until merged
    v, f = box()
    soup_v = v[f].reshape(-1, 3)
    soup_f = np.arange(soup_v.shape[0]).reshape(-1, 3)
    path = write_tri(tmp_path / "soup.tri", soup_v, soup_f)
    rc, err = cli(tmp_path, path, capsys=capsys)
    assert rc == 2 and "open (boundary) edges" in err
    imported = read_surface(path, repair=True)
    assert imported.merged_vertices == 36 - 8
    assert imported.mesh.is_closed


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "no 'nVerts nTris' header"),
        ("3 x\n", "is not two integers"),
        ("3 1\n0 0 0\n1 0 0\n0 1 0\n1 2\n", "need 12"),
        ("3 1\n0 0 0\n1 0 nan\n0 1 0\n1 2 3\n", "non-finite"),
        ("3 1\n0 0 0\n1 0 0\n0 1 0\n1 2 4\n", "outside [1, 3]"),
    ],
)
def test_cart3d_parser_errors(tmp_path, text, message):
    path = tmp_path / "bad.tri"
    path.write_text(text)
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        read_cart3d_tri(path)


def test_cart3d_components_become_tags(tmp_path):
    v, f = box()
    path = write_tri(tmp_path / "tagged.tri", v, f, comps=[1] * 6 + [3] * 6)
    mesh = read_surface(path).mesh
    assert mesh.tag_names == ("component1", "component3")
    assert int(mesh.tag_mask("component3").sum()) == 6


@pytest.mark.parametrize(
    "args, field",
    [
        (["--mach", "0.8"], "mach"),
        (["--mach", "nan"], "--mach"),
        (["--mach", "4,x"], "--mach"),
        (["--alpha-deg=95"], "alpha"),
        (["--area", "-1"], "--area"),
        (["--area", "inf"], "--area"),
        (["--moment-point", "1,2"], "--moment-point"),
    ],
)
def test_cli_bad_options_exit_2(tmp_path, capsys, args, field):
    v, f = box()
    path = write_tri(tmp_path / "good.tri", v, f)
    rc = main(["aero", str(path), "--out", str(tmp_path / "o"), *args])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and field in err and "Traceback" not in err
