"""Declared options refuse unknown keys, wrong types and out-of-range values by name."""

import math

import pytest

from hypergap.options import Kind, Option, find_line, parse_section
from hypergap.validation import InputError

OPTS = (
    Option("alpha_deg", Kind.FLOAT_PAIR, [-2.0, 8.0], -30.0, 30.0, "alpha range [deg]",
           scale=math.pi / 180),
    Option("samples", Kind.INT, 100, 10, 10**6, "sample count"),
    Option("metric", Kind.STR, "nu", choices=("nu", "gap")),
    Option("verbose", Kind.BOOL, False),
)
TEXT = "[database]\nsamples = 5\nalpha_deg = [1, 2]\n"


def test_defaults_and_scaling():
    out = parse_section(None, OPTS, section="database")
    assert out["samples"] == 100
    assert out["alpha"] == pytest.approx((-2 * math.pi / 180, 8 * math.pi / 180))
    assert out["metric"] == "nu" and out["verbose"] is False


def test_unknown_key_names_line():
    with pytest.raises(InputError, match=r"unknown key database.sampels \(run.toml, line 2\)"):
        parse_section({"sampels": 5}, OPTS, section="database", path="run.toml",
                      text="[database]\nsampels = 5\n")


def test_out_of_range_and_type():
    # an integer range is printed as integers; without a path the line alone is quoted
    msg = r"database.samples = 5 is outside .*\[10, 1000000\] \(line 2\)"
    with pytest.raises(InputError, match=msg):
        parse_section({"samples": 5}, OPTS, section="database", text=TEXT)
    with pytest.raises(InputError, match="must be an integer"):
        parse_section({"samples": 5.5}, OPTS, section="database")
    with pytest.raises(InputError, match="must be true or false"):
        parse_section({"verbose": 1}, OPTS, section="database")
    with pytest.raises(InputError, match="not one of"):
        parse_section({"metric": "hinf"}, OPTS, section="database")
    with pytest.raises(InputError, match="low < high"):
        parse_section({"alpha_deg": [3, 1]}, OPTS, section="database")


def test_find_line():
    assert find_line(TEXT, "alpha_deg") == 3
    assert find_line(TEXT, "nothing") is None
