"""The run configuration refuses bad input by key, value, range and line."""

import math

import pytest

from hypergap.config import SECTIONS, load_run_config
from hypergap.validation import InputError


def test_default_run_config_is_valid_and_in_si():
    cfg = load_run_config()
    assert cfg.ascent.dynamic_pressure == pytest.approx(95e3)
    assert cfg.envelope.altitude == pytest.approx((25e3, 29e3))
    assert cfg.envelope.delta_e_limit == pytest.approx((-20 * math.pi / 180, 20 * math.pi / 180))
    assert cfg.vehicle_path is None and len(cfg.hash) == 16


def test_every_declared_key_is_in_the_default_file():
    cfg = load_run_config()
    for name, options in SECTIONS.items():
        for opt in options:
            assert f"{opt.key} =" in cfg.text, f"{name}.{opt.key} missing from default_run.toml"


def write(tmp_path, text):
    p = tmp_path / "run.toml"
    p.write_text(text)
    return p


def test_unknown_key_names_it_and_the_line(tmp_path):
    p = write(tmp_path, "[database]\nsamples = 100\nsampels = 3\n")
    with pytest.raises(InputError, match=r"unknown key database.sampels .*line 3"):
        load_run_config(p)


def test_unknown_section(tmp_path):
    with pytest.raises(InputError, match=r"unknown section \[databse\]"):
        load_run_config(write(tmp_path, "[databse]\nsamples = 100\n"))


def test_out_of_range_and_wrong_type(tmp_path):
    with pytest.raises(InputError, match=r"lpv.eps_max = 2 is outside the allowed range"):
        load_run_config(write(tmp_path, "[lpv]\neps_max = 2\n"))
    with pytest.raises(InputError, match=r"database.samples = 'many' must be an integer"):
        load_run_config(write(tmp_path, "[database]\nsamples = 'many'\n"))


def test_inconsistent_ascent(tmp_path):
    with pytest.raises(InputError, match="ascent.mach_end"):
        load_run_config(write(tmp_path, "[ascent]\nmach_start = 8.0\nmach_end = 7.0\n"))
    with pytest.raises(InputError, match="ascent.final_dynamic_pressure_kpa"):
        load_run_config(write(tmp_path, "[ascent]\nfinal_dynamic_pressure_kpa = 120\n"))


def test_unreadable_and_invalid_files(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_run_config(tmp_path / "nope.toml")
    with pytest.raises(InputError, match="invalid TOML"):
        load_run_config(write(tmp_path, "[database\n"))
    with pytest.raises(InputError, match="run.vehicle"):
        load_run_config(write(tmp_path, "[run]\nvehicle = 'missing.toml'\n"))


def test_configuration_reference_is_current():
    from pathlib import Path

    from hypergap.config import reference_markdown

    doc = Path(__file__).resolve().parents[1] / "docs" / "configuration.md"
    assert doc.read_text() == reference_markdown(), "regenerate docs/configuration.md"


def test_scalings_are_converted_and_checked(tmp_path):
    cfg = load_run_config()
    assert cfg.robustness.output_scale[1] == pytest.approx(math.pi / 180)
    assert cfg.robustness.input_scale == pytest.approx((5 * math.pi / 180, 0.2))
    with pytest.raises(InputError, match="robustness.input_scale has 3 entries; it needs 2"):
        load_run_config(write(tmp_path, "[robustness]\ninput_scale = [1.0, 2.0, 3.0]\n"))


def test_hash_follows_the_vehicle_file(tmp_path):
    from importlib import resources

    text = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
    default = load_run_config()
    assert default.vehicle_text == text
    vehicle = tmp_path / "v.toml"
    vehicle.write_text(text)
    first = load_run_config(write(tmp_path, "[run]\nvehicle = 'v.toml'\n"))
    assert first.vehicle_text == text
    assert load_run_config(tmp_path / "run.toml").hash == first.hash
    vehicle.write_text(text + "\n# a comment changes the text\n")
    assert load_run_config(tmp_path / "run.toml").hash != first.hash


def test_model_file_key_overrides_and_refusals(tmp_path):
    # [run] model is relative to the config file; the CLI's --model (an override) to the
    # working directory; a model file given as the configuration is refused with the hint.
    from pathlib import Path

    example = Path(__file__).resolve().parents[1] / "examples" / "winged_cone.toml"
    (tmp_path / "m.toml").write_text(example.read_text())
    cfg = load_run_config(write(tmp_path, "[run]\nmodel = 'm.toml'\n"))
    assert cfg.model_path == tmp_path / "m.toml" and "winged-cone" in cfg.model_text
    assert cfg.hash != load_run_config().hash
    over = load_run_config(overrides={"run.model": str(example)})
    assert over.model_path == example and over.vehicle_path is None
    with pytest.raises(InputError, match="run.model"):
        load_run_config(write(tmp_path, "[run]\nmodel = 'missing.toml'\n"))
    (tmp_path / "v.toml").write_text("")
    with pytest.raises(InputError, match="give one of them"):
        load_run_config(write(tmp_path, "[run]\nmodel = 'm.toml'\nvehicle = 'v.toml'\n"))
    with pytest.raises(InputError, match="hypergap run --model"):
        load_run_config(example)
    with pytest.raises(InputError, match="surrogate.method"):
        load_run_config(overrides={"surrogate.method": "magic"})
    with pytest.raises(InputError, match="database.samples"):
        load_run_config(overrides={"database.samples": 3})


def test_one_default_per_option_config_and_surrogate_settings_agree():
    # the dataclass defaults of the library stages equal the declared run defaults, so that a
    # library call and `hypergap run` without a config build the same surrogate
    from dataclasses import fields

    from hypergap.pipeline.surrogate_stage import surrogate_settings
    from hypergap.surrogate.build import SurrogateSettings

    ours = surrogate_settings(load_run_config())
    library = SurrogateSettings()
    for f in fields(SurrogateSettings):
        if f.name in ("n_samples", "n_validation", "seed", "target_vaf",
                      "screening_iterations", "max_terms", "method", "selection"):
            assert getattr(ours, f.name) == getattr(library, f.name), f.name
