"""Every bad input is refused by name (issue 12): non-finite numbers, unreadable files, flags
outside their configuration range, physically inconsistent settings, API type edges.

Each test here failed before the fix it names.  The CLI is run in-process
(:func:`hypergap.cli.main`); a refusal is exit status 2 with one stderr line naming the key,
flag or path, no traceback, and nothing written.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import control
import numpy as np
import pytest

from hypergap.atmosphere import geometric_altitude, standard_atmosphere
from hypergap.cli import EXIT_USAGE, main
from hypergap.config import SECTIONS, load_run_config
from hypergap.gasdynamics import oblique_shock
from hypergap.geometry import build_vehicle, load_vehicle_config
from hypergap.robust import PointStatus, nu_gap, nu_gap_to
from hypergap.surrogate.modelfile import read_model_file
from hypergap.validation import InputError, check_array, check_finite, check_range

VEHICLE = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
EXAMPLE_MODEL = Path(__file__).resolve().parents[1] / "examples" / "winged_cone.toml"


def refused(capsys, argv, needle: str) -> str:
    """Run the CLI; assert exit 2, one stderr line containing ``needle``, no traceback."""
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == EXIT_USAGE, err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    assert needle in err, err
    return err


def vehicle_with(old: str, new: str) -> str:
    assert old in VEHICLE
    return VEHICLE.replace(old, new, 1)


# ---------------------------------------------------------------------------------------------
# 1. NaN and inf are refused where a finite number is required, naming the key
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("bad", ["nan", "inf", "-inf"])
def test_non_finite_run_option_names_the_key(tmp_path, bad):
    # before: `x < lo` is False for NaN, so max_phi = nan passed the range check
    cfg = tmp_path / "run.toml"
    cfg.write_text(f"[control]\nmax_phi = {bad}\n")
    with pytest.raises(InputError, match=r"control\.max_phi = .*finite") as info:
        load_run_config(cfg)
    assert info.value.field == "control.max_phi"
    cfg.write_text(f"[envelope]\nmach = [6.0, {bad}]\n")
    with pytest.raises(InputError) as info:
        load_run_config(cfg)
    assert info.value.field == "envelope.mach"


def test_non_finite_run_option_exits_2_before_any_output(tmp_path, capsys):
    cfg = tmp_path / "run.toml"
    cfg.write_text("[control]\nmax_phi = nan\n")
    refused(capsys, ["run", cfg, "--out", tmp_path / "out"], "control.max_phi")
    assert not (tmp_path / "out").exists()


def test_non_finite_vehicle_length_blames_the_length(tmp_path):
    # before: fuselage.length = nan blamed wing.height_above_bottom
    p = tmp_path / "v.toml"
    p.write_text(vehicle_with("length = 30.0 ", "length = nan "))
    with pytest.raises(InputError) as info:
        load_vehicle_config(p)
    assert info.value.field == "fuselage.length"
    # the message names the line of the file where the key stands (found, not hard-coded)
    lines = VEHICLE.splitlines()
    line = 1 + next(i for i, x in enumerate(lines) if x.startswith("length = 30.0 "))
    assert f"line {line}" in str(info.value)


def test_check_finite_and_range_refuse_inf_where_bounded():
    with pytest.raises(InputError, match="finite"):
        check_finite("x", [1.0, math.inf])
    with pytest.raises(InputError, match="outside"):
        check_range("x", math.inf, 0.0, 1.0)


@pytest.mark.parametrize("value", [math.inf, -math.inf, [1.0, math.inf]])
def test_check_range_refuses_inf_on_an_unbounded_side(value):
    # an open side means "any finite value": +inf passed an upper bound of None before
    with pytest.raises(InputError, match=r"^x.*outside the allowed range \[0, inf\)"):
        check_range("x", value, 0.0)
    with pytest.raises(InputError, match=r"outside the allowed range \(-inf, inf\)"):
        check_range("x", value)


@pytest.mark.parametrize("value", [[1.0, True], [[2.0], [False]], (3, np.True_)])
def test_check_range_refuses_booleans_inside_lists(value):
    # np.asarray([True, 2.0]) is [1.0, 2.0]: the flag must be named, not converted
    with pytest.raises(InputError, match=r"holds the boolean"):
        check_range("x", value, 0.0)


# ---------------------------------------------------------------------------------------------
# 2. Files and paths that cannot be read: one line, exit 2, no traceback
# ---------------------------------------------------------------------------------------------

def test_deeply_nested_toml_is_refused(tmp_path, capsys):
    # before: RecursionError from tomllib
    deep = "seed = " + "[" * 3000 + "]" * 3000 + "\n"
    cfg = tmp_path / "deep.toml"
    cfg.write_text("[run]\n" + deep)
    refused(capsys, ["run", cfg, "--out", tmp_path / "o"], "nested")
    veh = tmp_path / "deep_vehicle.toml"
    veh.write_text(deep)
    refused(capsys, ["geometry", veh, "--out", tmp_path / "o"], "nested")
    # moderately deep (no RecursionError, but deeper than any hypergap file): refused too
    veh.write_text("name = " + "[" * 40 + "]" * 40 + "\n")
    refused(capsys, ["geometry", veh, "--out", tmp_path / "o"], "nested")
    assert not (tmp_path / "o").exists()


def test_path_longer_than_the_file_system_allows(tmp_path, capsys):
    # before: OSError (ENAMETOOLONG) traceback
    long = tmp_path / ("x" * 5000 + ".toml")
    refused(capsys, ["geometry", long, "--out", tmp_path / "o"], "longer than")
    refused(capsys, ["run", long, "--out", tmp_path / "o"], "longer than")
    refused(capsys, ["geometry", "--out", tmp_path / ("y" * 5000)], "--out")
    with pytest.raises(InputError, match="longer than"):
        read_model_file(long)


@pytest.mark.parametrize("data", [b"\xff\xfe\x00\x01binary\x80\x81", b"\x89PNG\r\n\x1a\n\x00"])
def test_binary_vehicle_and_model_files(tmp_path, capsys, data):
    # before: UnicodeDecodeError traceback
    p = tmp_path / "binary.toml"
    p.write_bytes(data)
    refused(capsys, ["geometry", p, "--out", tmp_path / "o"], str(p))
    cfg = tmp_path / "run.toml"
    cfg.write_text(f"[run]\nvehicle = {str(p)!r}\n")
    refused(capsys, ["run", cfg, "--out", tmp_path / "o"], "run.vehicle")
    with pytest.raises(InputError, match="not UTF-8"):
        read_model_file(p)
    assert not (tmp_path / "o").exists()


def test_nul_bytes_in_utf8_text_are_invalid_toml(tmp_path, capsys):
    p = tmp_path / "nul.toml"
    p.write_bytes(b"name = 'a'\x00\x00\n")
    refused(capsys, ["geometry", p, "--out", tmp_path / "o"], "invalid TOML")


@pytest.mark.parametrize("command", ["geometry", "surrogate"])
def test_out_that_is_a_file(tmp_path, capsys, command):
    # before: FileExistsError traceback (after the heavy work, for surrogate)
    f = tmp_path / "file"
    f.write_text("mine")
    refused(capsys, [command, "--out", f], "--out")
    refused(capsys, [command, "--out", f / "sub"], "cannot write --out")
    assert f.read_text() == "mine"


def test_missing_and_folder_inputs(tmp_path, capsys):
    refused(capsys, ["geometry", tmp_path / "none.toml", "--out", tmp_path / "o"],
            "does not exist")
    refused(capsys, ["geometry", tmp_path, "--out", tmp_path / "o"], "folder")


# ---------------------------------------------------------------------------------------------
# 3. Flags share their configuration key's declaration
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--seed", "-1"], "run.seed"),  # before: ValueError traceback from numpy
        (["--samples", "100000000"], "200000"),  # before: accepted (config caps 200 000)
        (["--target-vaf=-inf"], "--target-vaf"),  # before: accepted
        (["--target-vaf", "nan"], "--target-vaf"),
        (["--validation", "3"], "database.validation_samples"),
        (["--samples", "1e5"], "integer"),
    ],
)
def test_surrogate_flags_use_the_configuration_ranges(tmp_path, capsys, argv, needle):
    out = tmp_path / "out"
    refused(capsys, ["surrogate", "--out", out, "--no-cache", *argv], needle)
    assert not out.exists()


def test_every_flag_range_is_its_keys_range():
    from hypergap.cli.surrogate import _FLAGS
    from hypergap.options import flag_value

    for flag, dotted in _FLAGS.items():
        section, key = dotted.split(".")
        opt = next(o for o in SECTIONS[section] if o.key == key)
        assert flag_value(str(opt.hi), opt, flag=flag, dotted=dotted) == pytest.approx(opt.hi)
        assert flag_value(str(opt.lo), opt, flag=flag, dotted=dotted) == pytest.approx(opt.lo)
        above = int(opt.hi) + 1 if isinstance(opt.default, int) else opt.hi * 1.01
        with pytest.raises(InputError, match=dotted):
            flag_value(str(above), opt, flag=flag, dotted=dotted)


# ---------------------------------------------------------------------------------------------
# 4. Physically or mutually inconsistent settings
# ---------------------------------------------------------------------------------------------

def test_envelope_outside_the_surrogate_domain(tmp_path):
    # before: ran to exit 0 with 0 of 81 points trimmed
    cfg = tmp_path / "run.toml"
    cfg.write_text("[envelope]\nmach = [20.0, 25.0]\n")
    with pytest.raises(InputError, match=r"database\.mach = \[5, 10\.5\]") as info:
        load_run_config(cfg)
    assert info.value.field == "envelope.mach"
    cfg.write_text("[envelope]\naltitude_km = [25.0, 40.0]\n")
    with pytest.raises(InputError, match=r"\[20, 31\] km") as info:
        load_run_config(cfg)
    assert info.value.field == "envelope.altitude_km"
    cfg.write_text("[ascent]\nmach_start = 3.0\n")
    with pytest.raises(InputError) as info:
        load_run_config(cfg)
    assert info.value.field == "ascent.mach_start"
    # widening the database makes the same envelope acceptable
    cfg.write_text("[database]\nmach = [5.0, 25.0]\n[envelope]\nmach = [20.0, 25.0]\n")
    assert load_run_config(cfg).envelope.mach == (20.0, 25.0)


def test_cg_outside_the_body(tmp_path, capsys):
    # before: a CG 1000 m behind a 30 m body was accepted
    p = tmp_path / "v.toml"
    p.write_text(vehicle_with("cg_x = 19.5 ", "cg_x = 1000.0 "))
    with pytest.raises(InputError, match=r"mass\.cg_x = 1000 m .*\[0, 30\] m") as info:
        build_vehicle(load_vehicle_config(p))
    assert info.value.field == "mass.cg_x"
    refused(capsys, ["geometry", p, "--out", tmp_path / "o"], "mass.cg_x")
    assert not (tmp_path / "o").exists()
    p.write_text(vehicle_with("cg_z = -0.3 ", "cg_z = -50.0 "))
    with pytest.raises(InputError, match=r"mass\.cg_z"):
        build_vehicle(load_vehicle_config(p))


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [("alpha = [-0.0873, 0.1745]", "alpha = [-100.0, 100.0]", "domain.alpha"),
     ("mach = [12.0, 18.0]", "mach = [-1.0, 18.0]", "domain.mach"),
     ("mach = [12.0, 18.0]", "mach = [0.0, 18.0]", "domain.mach"),  # Mach^-1 terms
     ("phi = [0.0, 1.0]", "phi = [-1.0, 1.0]", "domain.phi"),
     ("altitude = [25000.0, 40000.0]", "altitude = [25000.0, 1e6]", "domain.altitude")],
)
def test_model_file_domain_within_physical_limits(tmp_path, old, new, key):
    # before: a domain of alpha in [-100, 100] rad was accepted
    text = EXAMPLE_MODEL.read_text()
    assert old in text
    p = tmp_path / "m.toml"
    p.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError, match="physical limits") as info:
        read_model_file(p)
    assert info.value.field == key
    assert f"{p}:3" in str(info.value)  # path:line (the domain lines are 33-37)


# ---------------------------------------------------------------------------------------------
# 5. API edges
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("bad", [True, False, "1000", b"1", None, [1.0, "2"], np.bool_(True)])
def test_numeric_checks_refuse_bool_and_text(bad):
    # before: np.asarray(True, float) == 1.0 and float("3") == 3.0 were accepted
    with pytest.raises(InputError, match="altitude"):
        standard_atmosphere(bad)
    for check in (check_finite, lambda n, v: check_array(n, v), lambda n, v: check_range(n, v)):
        with pytest.raises(InputError):
            check("x", bad)


def test_oblique_shock_refuses_text():
    with pytest.raises(InputError, match="mach = '3'"):
        oblique_shock("3", 0.1)
    assert oblique_shock(3, 0.1).pressure_ratio > 1.0  # integers are numbers


@pytest.mark.parametrize("H", [-1e9, 1e9, 6.4e6, math.nan])
def test_geometric_altitude_outside_the_standard(H):
    # before: geometric_altitude(-1e9) returned -6.3e6 m
    with pytest.raises(InputError, match="geopotential_altitude"):
        geometric_altitude(H)


def test_nu_gap_to_reports_a_dimension_mismatch_per_point():
    # before: IllPosedError for the whole sweep, although the docs promise per-point status
    ref = control.tf(1, [1, 1])
    other = control.tf(2, [1, 1])
    mimo = control.ss(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)))
    sweep = nu_gap_to(ref, [other, mimo, ref])
    assert list(sweep.status) == [PointStatus.OK, PointStatus.INCOMPATIBLE, PointStatus.OK]
    assert np.isnan(sweep.values[1]) and "2x2" in sweep.messages[1]
    assert sweep.messages[0] == "" and sweep.messages[2] == ""
    # the other points are computed as alone (tolerance: the H-infinity bisection's 1e-4)
    assert sweep.values[0] == pytest.approx(nu_gap(ref, other).value, rel=1e-4)
    assert sweep.values[2] == pytest.approx(0.0, abs=1e-9)
