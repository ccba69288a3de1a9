"""``hypergap aero --altitude-km``: skin friction in the deck.

References:

* the laminar flat plate: Blasius, mean skin friction C_F = 1.328 / sqrt(Re_L) on one side of
  a plate of length L (White, *Viscous Fluid Flow*, 3rd ed., 2006, Sec. 4-3), made compressible
  with Eckert's reference temperature T*/T_e = 0.5 + 0.039 M_e^2 + 0.5 T_w/T_e and
  the Chapman-Rubesin factor C* = rho* mu* / (rho_e mu_e) (Eckert, J. Aeronaut. Sci. 22(8), 1955;
  White 2006, ch. 7; Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2006, Sec. 6.9):
  C_F = 1.328 sqrt(C* / Re_L), written out in this file (not the project's friction code);
* air: R = 8314.32 / 28.9644 J/(kg K) and Sutherland's viscosity with beta = 1.458e-6,
  S = 110.4 K (U.S. Standard Atmosphere 1976, NOAA-S/T 76-1562, Eq. 51, and R* / M0).
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.aero import panel_loads
from hypergap.aero.deck import DECK_COLUMNS, compute_deck
from hypergap.aero.viscous import Freestream, ViscousSettings
from hypergap.cli import main
from hypergap.mesh import PanelMesh, Reference

R_AIR = 8314.32 / 28.9644  # US 1976: R* / M0 [J/(kg K)]


def mu_sutherland(t):
    """US 1976 Eq. 51 [Pa s]."""
    return 1.458e-6 * t**1.5 / (t + 110.4)


def slab(length=0.2, span=0.2, thickness=1e-5, stations=60, grading=3):
    """A thin rectangular slab (a closed flat plate), leading edge at x = 0, written as a tube of
    ``stations`` chordwise segments, x_i = L (i/N)^grading (clustered at the leading edge where
    the x^(-1/2) friction law varies fastest), and two end caps."""
    x = length * (np.arange(stations + 1) / stations) ** grading
    corners = [(-span / 2, -thickness / 2), (span / 2, -thickness / 2),
               (span / 2, thickness / 2), (-span / 2, thickness / 2)]
    v = np.array([(xi, y, z) for xi in x for y, z in corners])
    f = []
    for i in range(stations):
        a, b = 4 * i, 4 * (i + 1)
        for k in range(4):
            k1 = (k + 1) % 4
            f += [(a + k, b + k, b + k1), (a + k, b + k1, a + k1)]
    f += [(0, 2, 1), (0, 3, 2)]
    e = 4 * stations
    f += [(e, e + 1, e + 2), (e, e + 2, e + 3)]
    m = trimesh.Trimesh(vertices=v, faces=f, process=False)
    m.fix_normals()  # trimesh decides the outward winding
    assert m.is_watertight and m.volume > 0
    return m


def run(tmp_path, name, mesh_file, *extra):
    out = tmp_path / name
    rc = main(["aero", str(mesh_file), "--out", str(out), *extra])
    return rc, out


def read_deck(out):
    with open(out / "deck.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    return rows[0].keys(), [{k: float(v) for k, v in row.items()} for row in rows]


def test_friction_is_the_panel_loads_friction_part(tmp_path):
    # With --altitude-km the deck adds the skin friction of panel_loads(freestream=...) on the
    # same (STL float32-rounded) surface: CD - CD_inviscid and the CD_friction column equal the
    # friction part to round-off (the pressure part is the same arithmetic in both runs, so the
    # difference is one rounding of CD ~ 0.05: atol 1e-15).  A low transition Reynolds number
    # makes the aft panels turbulent, so both laws are exercised.
    body = trimesh.creation.icosphere(subdivisions=3, radius=0.5)
    body.apply_scale([3.0, 1.0, 0.4])
    stl = tmp_path / "body.stl"
    body.export(stl)
    grid = ["--mach", "4,8", "--alpha-deg=-2,3,7", "--area", "2.5", "--length", "3",
            "--moment-point", "0.2,0,0.05"]
    rc, inv = run(tmp_path, "inviscid", stl, *grid)
    assert rc == 0
    rc, vis = run(tmp_path, "viscous", stl, *grid, "--altitude-km", "30",
                  "--transition-reynolds", "2e5")
    assert rc == 0
    cols_inv, rows_inv = read_deck(inv)
    cols_vis, rows_vis = read_deck(vis)
    assert tuple(cols_inv) == DECK_COLUMNS  # inviscid without --altitude-km
    assert tuple(cols_vis) == DECK_COLUMNS + ("CD_friction",)

    mesh = PanelMesh(np.asarray(body.vertices, dtype=np.float32).astype(float), body.faces)
    ref = Reference(area=2.5, length=3.0, moment_point=(0.2, 0.0, 0.05))
    a = np.radians([-2.0, 3.0, 7.0])
    loads = panel_loads(mesh, np.array([4.0, 8.0])[:, None], a[None, :], reference=ref,
                        freestream=Freestream.at_altitude(30e3),
                        viscous=ViscousSettings(transition_reynolds=2e5))
    fr = loads.friction
    assert np.all(fr.CD > 0.0)
    for name in ("CL", "CD", "Cm", "CX", "CZ"):
        diff = np.array([v[name] - i[name] for v, i in zip(rows_vis, rows_inv, strict=True)])
        np.testing.assert_allclose(diff.reshape(2, 3), getattr(fr, name), rtol=1e-12,
                                   atol=1e-15, err_msg=name)
    col = np.array([r["CD_friction"] for r in rows_vis]).reshape(2, 3)
    np.testing.assert_allclose(col, fr.CD, rtol=1e-12, atol=1e-16)
    info = json.loads((vis / "deck.json").read_text())
    assert info["friction"]["altitude_m"] == pytest.approx(30e3, rel=1e-15)
    assert info["friction"]["transition_reynolds"] == pytest.approx(2e5, rel=1e-15)
    assert json.loads((inv / "deck.json").read_text())["friction"] is None
    assert "CD_friction" in (vis / "deck.html").read_text()


def eckert_flat_plate_cf_mean(mach, p, t, t_wall, length, gamma=1.4):
    """Mean skin friction of one side of a laminar flat plate (Blasius with Eckert's reference
    temperature, see the module docstring), on the freestream (edge) state."""
    rho = p / (R_AIR * t)
    u = mach * math.sqrt(gamma * R_AIR * t)
    re_l = rho * u * length / mu_sutherland(t)
    t_star = t * (0.5 + 0.039 * mach**2 + 0.5 * t_wall / t)
    c_star = (t / t_star) * mu_sutherland(t_star) / mu_sutherland(t)
    return 1.328 * math.sqrt(c_star / re_l), re_l


@pytest.mark.parametrize("altitude_km, mach, t_wall", [(30.0, 6.0, 300.0), (45.0, 4.0, 800.0)])
def test_thin_slab_friction_matches_laminar_flat_plate(tmp_path, altitude_km, mach, t_wall):
    # A thin slab at alpha = 0: top, bottom and sides are parallel to the flow (edge state =
    # freestream), so its friction drag is that of a laminar flat plate over the wetted
    # parallel area 2 L (b + t).  Reference: C_F = 1.328 sqrt(C*/Re_L) (White; Eckert).  The
    # panel method samples cf ~ x^(-1/2) at the face centroids: on this cubic-graded grid of 60
    # stations that quadrature under-integrates by 0.15 % (computed for the exact centroids);
    # tolerance 0.5 %.  Re_L stays below the default transition Reynolds number 1e6 (laminar).
    length, span, thick = 0.2, 0.2, 1e-5
    stl = tmp_path / "slab.stl"
    slab(length, span, thick).export(stl)
    rc, out = run(tmp_path, "slab", stl, "--mach", f"{mach}", "--alpha-deg", "0",
                  "--altitude-km", f"{altitude_km}", "--wall-mode", "fixed",
                  "--wall-temperature", f"{t_wall}")
    assert rc == 0
    (_, rows) = read_deck(out)
    (row,) = rows
    info = json.loads((out / "deck.json").read_text())
    fs = info["friction"]
    cf_mean, re_l = eckert_flat_plate_cf_mean(mach, fs["pressure_pa"], fs["temperature_k"],
                                              t_wall, length)
    assert 1e4 < re_l < 1e6  # laminar, low Reynolds number
    area = info["reference"]["area_m2"]
    assert area == pytest.approx(length * span, rel=1e-6)  # planform default (float32 STL)
    expected = cf_mean * 2.0 * length * (span + thick) / area
    assert row["CD_friction"] == pytest.approx(expected, rel=5e-3)
    assert row["CD"] > row["CD_friction"]  # plus the leading-edge pressure drag


@settings(max_examples=12, deadline=None)
@given(k=st.floats(0.25, 4.0), altitude_km=st.floats(30.0, 60.0), mach=st.floats(3.0, 10.0))
def test_laminar_friction_scales_as_blasius(k, altitude_km, mach):
    # Blasius similarity (White 2006, Sec. 4-3): at a fixed wall temperature the laminar
    # cf ~ Re_x^(-1/2), so scaling the whole body by k (reference too) scales CD_friction by
    # k^(-1/2) exactly -- the centroid quadrature scales with the grid.  Checked to round-off
    # (1e-10 relative: the running lengths are differences of scaled coordinates).
    base = slab(0.05, 0.05, 1e-5, stations=12)
    fs = Freestream.at_altitude(altitude_km * 1e3)
    visc = ViscousSettings(transition_reynolds=1e12, wall_mode="fixed", wall_temperature=500.0)
    cds = []
    for s in (1.0, k):
        mesh = PanelMesh(np.asarray(base.vertices) * s, base.faces)
        ref = Reference(area=0.05**2 * s**2, length=0.05 * s)
        deck = compute_deck(mesh, ref, [mach], [0.0], freestream=fs, viscous=visc)
        cds.append(float(deck.CD_friction[0, 0]))
        inviscid = compute_deck(mesh, ref, [mach], [0.0])
        assert inviscid.CD_friction is None
        assert deck.CD[0, 0] - inviscid.CD[0, 0] == pytest.approx(cds[-1], rel=1e-12)
    assert cds[1] == pytest.approx(cds[0] / math.sqrt(k), rel=1e-10)


@pytest.mark.parametrize(
    "args, field",
    [
        (["--altitude-km", "nan"], "--altitude-km"),
        (["--altitude-km", "inf"], "--altitude-km"),
        (["--altitude-km=-1"], "--altitude-km"),
        (["--altitude-km", "87"], "--altitude-km"),
        (["--altitude-km", "abc"], "--altitude-km"),
        (["--altitude-km", "30", "--emissivity", "x"], "--emissivity"),
        (["--altitude-km", "30", "--transition-reynolds", "10"], "--transition-reynolds"),
        (["--altitude-km", "30", "--transition-reynolds", "nan"], "--transition-reynolds"),
        (["--altitude-km", "30", "--emissivity", "0"], "--emissivity"),
        (["--altitude-km", "30", "--wall-temperature", "inf"], "--wall-temperature"),
        (["--emissivity", "0.5"], "--emissivity"),  # friction option without a freestream
    ],
)
def test_bad_friction_options_exit_2(tmp_path, capsys, args, field):
    stl = tmp_path / "slab.stl"
    slab(stations=4).export(stl)
    rc = main(["aero", str(stl), "--out", str(tmp_path / "o"), *args])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and field in err and "Traceback" not in err
    assert not (tmp_path / "o" / "deck.csv").exists()


def test_unknown_wall_mode_exits_2(tmp_path, capsys):
    stl = tmp_path / "slab.stl"
    slab(stations=4).export(stl)
    with pytest.raises(SystemExit) as exc:
        main(["aero", str(stl), "--out", str(tmp_path / "o"), "--altitude-km", "30",
              "--wall-mode", "adiabatic"])
    assert exc.value.code == 2
    assert "--wall-mode" in capsys.readouterr().err
