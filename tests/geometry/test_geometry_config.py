"""Vehicle TOML: validation of keys, types and ranges; impossible combinations refused."""

from __future__ import annotations

import argparse
import json
import tomllib
from importlib import resources

import numpy as np
import pytest

from hypergap.geometry import build_vehicle, load_vehicle_config, parse_vehicle_config
from hypergap.validation import InputError


def _doc() -> dict:
    return tomllib.loads(
        resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
    )


def _with(changes: dict) -> dict:
    d = _doc()
    for key, value in changes.items():
        parts = key.split(".")
        t = d
        for p in parts[:-1]:
            t = t[p]
        t[parts[-1]] = value
    return d


def test_default_loads_in_si():
    c = load_vehicle_config()
    assert c.fuselage.length == 30.0
    assert c.engine.design_alpha == pytest.approx(np.radians(2.0))
    assert all(0 < a < 0.3 for a in c.engine.ramp_angles)
    sweep_deg = _doc()["wing"]["leading_edge_sweep_deg"]
    assert c.wing.leading_edge_sweep == pytest.approx(np.radians(sweep_deg))


def test_load_from_path(tmp_path):
    p = tmp_path / "v.toml"
    p.write_text(resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text())
    assert load_vehicle_config(p) == load_vehicle_config()


@pytest.mark.parametrize(
    ("changes", "pattern"),
    [
        ({"wing.spam": 1.0}, r"unknown key wing\.spam"),
        ({"bogus": {}}, r"unknown key or section 'bogus'"),
        ({"fuselage.half_width.n3": 1.0}, r"unknown key fuselage\.half_width\.n3"),
        ({"wing.root_chord": "9"}, r"wing\.root_chord = '9' must be a number"),
        ({"mesh.body_stations": 90.5}, r"mesh\.body_stations = 90\.5 must be an integer"),
        ({"wing.root_thickness": -0.1},
         r"wing\.root_thickness = -0\.1 is outside the allowed range \[0\.001, 20\]"),
        ({"engine.design_mach": 1.0}, r"engine\.design_mach = 1\.0 is outside"),
        ({"fuselage.upper_section.n1": 7.0}, r"fuselage\.upper_section\.n1 = 7\.0"),
        ({"mass.mode": "guess"}, r"mass\.mode = 'guess' is not one of"),
    ],
)
def test_bad_values_name_the_key(changes, pattern):
    with pytest.raises(InputError, match=pattern):
        parse_vehicle_config(_with(changes), path="v.toml", text=None)


def test_bad_toml_syntax(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[wing\nroot_chord = 3\n")
    with pytest.raises(InputError, match="invalid TOML"):
        load_vehicle_config(p)


@pytest.mark.parametrize(
    ("changes", "key", "pattern"),
    [
        # wing outside the body length
        ({"wing.leading_edge_position": 0.95}, "wing.leading_edge_position", "beyond the body"),
        # engine longer than the underside
        ({"engine.combustor_length": 25.0}, "engine.nozzle_length", "leaves no aft body"),
        # nozzle exit smaller than the throat
        ({"engine.nozzle_exit_height": 0.2}, "engine.nozzle_exit_height", "smaller than the "
                                                                          "nozzle throat"),
        ({"engine.isolator_height": 3.0}, "engine.isolator_height", "must compress"),
        ({"engine.ramp_angles_deg": [11.0, 5.5]}, "engine.ramp_angles_deg", "increase"),
        ({"engine.design_mach": 2.0, "engine.ramp_angles_deg": [5.5, 30.0]},
         "engine.ramp_angles_deg", "detaches"),
        # ramp 0 at 5 deg below a -6 deg design angle of attack turns the flow away (expansion):
        # named as the ramp, not as oblique_shock's theta
        ({"engine.design_alpha_deg": -6.0}, "engine.ramp_angles_deg",
         r"ramp_angles_deg\[0\] = 5 deg turns the flow by -1 deg .* larger than "
         r"-engine.design_alpha_deg"),
        ({"engine.width": 4.3}, "engine.width", "too wide"),
        ({"engine.cowl_lip_x": 31.0}, "engine.cowl_lip_x", "beyond the body length"),
        ({"wing.tip_chord": 12.0}, "wing.tip_chord", "exceeds the root chord"),
        ({"wing.height_above_bottom": 6.0}, "wing.height_above_bottom", "off the body side"),
        ({"wing.root_thickness": 5.0}, "wing.root_thickness", "20 %"),
        ({"elevon.span_start": 0.0}, "elevon.span_start", "side_gap"),
        ({"elevon.span_fraction": 1.0}, "elevon.span_fraction", "exceeds 1"),
        ({"fuselage.chine_height.coefficients": [-1.39, -1.29, -1.65, -0.10, -2.0]},
         "fuselage.chine_height.coefficients", "keel"),
        ({"fuselage.upper_profile.coefficients": [0.1, 0.1, -2.0, -1.0]},
         "fuselage.upper_profile.coefficients", "above the chine"),
    ],
)
def test_impossible_combinations_refused(changes, key, pattern):
    cfg = parse_vehicle_config(_with(changes))
    with pytest.raises(InputError, match=pattern) as info:
        build_vehicle(cfg)
    assert info.value.field == key


def test_cli_writes_mesh_pictures_summary(tmp_path):
    from hypergap.cli import geometry
    from hypergap.mesh import PanelMesh

    parser = argparse.ArgumentParser()
    geometry.register(parser.add_subparsers())
    args = parser.parse_args(["geometry", "--out", str(tmp_path / "g"), "--delta-e", "10"])
    assert args.handler(args) == 0
    out = tmp_path / "g"
    for name in ("vehicle.stl", "vehicle.vtu", "three_view.png", "isometric.png",
                 "summary.json"):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text())
    vehicle = build_vehicle(load_vehicle_config())
    assert summary["n_faces"] == vehicle.base_mesh.n_faces
    assert summary["capture_area"] == pytest.approx(vehicle.flowpath.capture_area)
    back = PanelMesh.from_file(out / "vehicle.vtu")
    assert back.n_faces == vehicle.base_mesh.n_faces
    assert back.tag_names == vehicle.base_mesh.tag_names
    assert np.array_equal(back.tags, vehicle.base_mesh.tags)
    assert back.volume == pytest.approx(vehicle.mesh(np.radians(10.0)).volume, rel=1e-9)


def test_cli_rejects_bad_deflection(tmp_path):
    from hypergap.cli import geometry

    parser = argparse.ArgumentParser()
    geometry.register(parser.add_subparsers())
    args = parser.parse_args(["geometry", "--out", str(tmp_path), "--delta-e", "45"])
    with pytest.raises(InputError, match="--delta-e = 45"):
        args.handler(args)


def test_every_declared_range_is_enforced():
    # each declared numeric option below its lower bound is refused, naming its dotted key
    from hypergap.geometry.config import SECTIONS
    from hypergap.options import Kind

    checked = 0
    for section, options in SECTIONS.items():
        for opt in options:
            if opt.lo is None or opt.kind not in (Kind.FLOAT, Kind.INT, Kind.FLOAT_LIST):
                continue
            checked += 1
            bad = opt.lo - 1.0 if opt.kind is not Kind.FLOAT_LIST else [opt.lo - 1.0]
            if opt.kind is Kind.INT:
                bad = int(opt.lo) - 1
            key = f"{section}.{opt.key}"
            with pytest.raises(InputError) as info:
                parse_vehicle_config(_with({key: bad}))
            assert info.value.field == key
            assert "allowed range" in str(info.value)
    assert checked > 20  # the loop really ran over the declared ranges
