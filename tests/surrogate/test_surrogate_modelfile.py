"""Model file: round trip, hand-written example, refusal of unknown keys/variables/format."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate.modelfile import (
    ModelFile,
    dumps_model_file,
    loads_model_file,
    read_model_file,
    write_model_file,
)
from hypergap.surrogate.polynomial import Polynomial
from hypergap.validation import InputError
from hypergap.vocabulary import VehicleConstants

VEHICLE = VehicleConstants(mass=63500.0, pitch_inertia=8.6e6, reference_area=334.73,
                           reference_length=24.38, capture_area=2.1, thrust_offset=0.5)

HAND = """\
format = "hypergap-model/1"
name = "hand-written example"

[vehicle]                 # SI units
mass = 63500.0            # kg
pitch_inertia = 8.6e6     # kg m^2
reference_area = 334.73   # m^2   (S)
reference_length = 24.38  # m     (c_bar)
capture_area = 2.1        # m^2   (S_cap)
thrust_offset = 0.5       # m

[domain]
alpha = [-0.05, 0.15]     # rad
mach = [4.0, 10.0]

[[coefficients.CL]]
c = 0.0182
[[coefficients.CL]]
c = 2.5
powers = { alpha = 1 }
[[coefficients.CL]]
c = 18.0
powers = { alpha = 1, mach = -1 }

[[coefficients.CD]]
c = 0.0066
[[coefficients.CD]]
c = 6.3
powers = { alpha = 2 }

[[coefficients.Cm]]
c = -0.17
powers = { delta_e = 1 }

[[coefficients.CT]]
c = 1.0e-6
powers = { altitude = 1, phi = 1 }

[provenance]
source = "made up for the test"
"""


def test_hand_written_example_evaluates_as_written():
    m = loads_model_file(HAND)
    assert m.name == "hand-written example"
    assert m.vehicle == VEHICLE
    assert dict(m.domain) == {"alpha": (-0.05, 0.15), "mach": (4.0, 10.0)}
    c = m.evaluate(0.1, 0.2, 5.0, 0.5, 25000.0)
    assert c.CL == pytest.approx(0.0182 + 2.5 * 0.1 + 18.0 * 0.1 / 5.0, rel=1e-15)
    assert c.CD == pytest.approx(0.0066 + 6.3 * 0.01, rel=1e-15)
    assert c.Cm == pytest.approx(-0.17 * 0.2, rel=1e-15)
    assert c.CT == pytest.approx(1.0e-6 * 25000.0 * 0.5, rel=1e-15)
    g = m.gradient(np.array([0.1, 0.0]), 0.2, 5.0, 0.5, 25000.0)
    assert g.shape == (4, 2, 5)
    assert g[0, 0, 2] == pytest.approx(-18.0 * 0.1 / 25.0, rel=1e-14)
    assert g[3, 0, 4] == pytest.approx(0.5e-6, rel=1e-14)
    assert list(m.in_domain([0.1, 0.2], 0, [5.0, 5.0], 0, 0)) == [True, False]


def _random_poly(rng, n):
    rows = set()
    while len(rows) < n:
        r = tuple(int(x) for x in rng.integers(0, 3, 5))
        r = (r[0], r[1], r[2] - 2 * int(rng.integers(0, 2)), r[3], r[4])
        rows.add(r)
    return Polynomial(rng.standard_normal(n) * 10.0 ** rng.integers(-9, 3, n),
                      np.array(sorted(rows)))


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_round_trip_is_exact(seed):
    rng = np.random.default_rng(seed)
    model = ModelFile(
        name='odd "name" \\ with\ttab',
        vehicle=VEHICLE,
        coefficients={k: _random_poly(rng, int(rng.integers(1, 8))) for k in
                      ("CL", "CD", "Cm", "CT")},
        domain={"mach": (4.0, float(rng.uniform(5, 12))), "alpha": (-0.1, 1 / 3)},
        provenance={"seed": seed, "vaf": [99.1, 1 / 7], "when": "2026-12-12",
                    "metrics": {"CL": {"rmse": float(rng.uniform())}}, "ok": True},
        rate_coefficients={k: _random_poly(rng, int(rng.integers(1, 4))) for k in
                           ("CL", "Cm") if rng.uniform() < 0.7},
    )
    back = loads_model_file(dumps_model_file(model))
    assert back.name == model.name and back.vehicle == model.vehicle
    for k in ("CL", "CD", "Cm", "CT"):
        assert back.coefficients[k] == model.coefficients[k]  # bit-exact
        assert back.rate_coefficients[k] == model.rate_coefficients[k]
    assert dict(back.domain) == dict(model.domain)
    assert back.provenance["vaf"] == [99.1, 1 / 7]
    assert back.provenance["metrics"] == model.provenance["metrics"]


def test_write_is_atomic_and_reads_back(tmp_path):
    model = loads_model_file(HAND)
    zero = ModelFile("z", VEHICLE, {"CL": model.coefficients["CL"], "CD": Polynomial.zero(),
                                    "Cm": Polynomial.zero(), "CT": model.coefficients["CT"]})
    for m in (model, zero):
        p = write_model_file(m, tmp_path / "sub" / "model.toml")
        back = read_model_file(p)
        assert back.coefficients == m.coefficients
    assert sorted(x.name for x in (tmp_path / "sub").iterdir()) == ["model.toml"]


def _line_of(text, needle):
    pat = re.compile(rf"(?<!\w){re.escape(needle)}(?!\w)")
    return next(i + 1 for i, line in enumerate(text.splitlines()) if pat.search(line))


@pytest.mark.parametrize("old,new,name", [
    ("mass = 63500.0", "mass = 63500.0\nwingspan = 3.0", "wingspan"),
    ("powers = { alpha = 2 }", "powers = { alpha = 2, beta = 1 }", "beta"),
    ("alpha = [-0.05, 0.15]     # rad", "gamma = [0.0, 1.0]", "gamma"),
    ("c = 6.3", "c = 6.3\ncoef = 1.0", "coef"),
    ('source = "made up', 'source = "made up', None),  # control: no error
])
def test_unknown_keys_and_variables_refused_with_line_and_name(old, new, name):
    text = HAND.replace(old, new)
    if name is None:
        loads_model_file(text)
        return
    with pytest.raises(InputError) as info:
        loads_model_file(text, "m.toml")
    msg = str(info.value)
    assert f"'{name}'" in msg
    assert msg.startswith(f"m.toml:{_line_of(text, name)}:")


def test_unknown_format_and_coefficient_refused():
    text = HAND.replace("hypergap-model/1", "hypergap-model/4")
    with pytest.raises(InputError, match=r"^m.toml:1: format = 'hypergap-model/4'"):
        loads_model_file(text, "m.toml")
    text = HAND.replace("[[coefficients.CT]]", "[[coefficients.CY]]")
    with pytest.raises(InputError, match="'CY'") as info:
        loads_model_file(text, "m.toml")
    assert f"m.toml:{_line_of(text, 'CY')}:" in str(info.value)
    with pytest.raises(InputError, match="only mach may be negative"):
        loads_model_file(HAND.replace("alpha = 2 }", "alpha = -2 }"))
    with pytest.raises(InputError, match="must be an integer"):
        loads_model_file(HAND.replace("alpha = 2 }", "alpha = 2.0 }"))
    with pytest.raises(InputError, match="invalid TOML"):
        loads_model_file(HAND + "\n= broken")
    with pytest.raises(InputError, match="vehicle.mass"):
        loads_model_file(HAND.replace("mass = 63500.0", "mass = -1.0"))
    with pytest.raises(InputError, match="missing"):
        loads_model_file(HAND.replace("format", "# format", 1))


def test_never_evaluated_as_code():
    # A string that would do something if evaluated is just an invalid number here.
    text = HAND.replace("c = 6.3", 'c = "__import__(\'os\').getcwd()"')
    with pytest.raises(InputError, match="must be a number"):
        loads_model_file(text)


def test_documented_example_is_a_valid_model_file():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "model-file.md").read_text()
    block = re.search(r"```toml\n(.*?)```", doc, re.S).group(1)
    m = loads_model_file(block, "docs/model-file.md")
    assert m.vehicle.mass == 63500.0 and m.coefficients["CL"].n_terms == 4
    assert m.evaluate(0.05, 0.0, 6.0, 0.5, 25000.0).CL == pytest.approx(
        0.0182 + 2.5138 * 0.05 + 17.99 * 0.05 / 6.0 - 3.4e-4 / 36.0, rel=1e-14)


# ---- format 2: the rate variable q_hat = q c_bar / (2 V) ----------------------------------------

RATE_TERMS = """
[[coefficients.Cm]]
c = -0.2289
powers = { q_hat = 1 }
[[coefficients.Cm]]
c = -6.796
powers = { alpha = 2, q_hat = 1 }
[[coefficients.CL]]
c = 1.5
powers = { q_hat = 1, mach = -1 }
"""


def _v2(extra=RATE_TERMS):
    text = HAND.replace("hypergap-model/1", "hypergap-model/2")
    return text.replace("[provenance]", extra + "\n[provenance]")


def test_version_1_file_still_loads_without_rate_terms():
    m = loads_model_file(HAND)
    assert not m.has_rate_terms
    np.testing.assert_array_equal(m.rate_derivatives(0.1, 0.0, 6.0, 0.5, 25e3), np.zeros(4))
    c0, c1 = m.evaluate(0.1, 0.2, 5.0, 0.5, 25e3), m.evaluate(0.1, 0.2, 5.0, 0.5, 25e3, 0.3)
    assert c0 == c1  # no q_hat terms: the rate is ignored exactly


def test_version_2_rate_terms_evaluate_as_written():
    # C = P(x) + q_hat P_q(x), written out by hand from the file's terms
    m = loads_model_file(_v2(), "m.toml")
    a, mach, qh = 0.1, 5.0, 0.02
    c = m.evaluate(a, 0.2, mach, 0.5, 25000.0, qh)
    assert c.Cm == pytest.approx(-0.17 * 0.2 + qh * (-0.2289 - 6.796 * a * a), rel=1e-14)
    assert c.CL == pytest.approx(0.0182 + 2.5 * a + 18.0 * a / mach + qh * 1.5 / mach,
                                 rel=1e-14)
    assert c.CD == pytest.approx(0.0066 + 6.3 * a * a, rel=1e-15)
    rd = m.rate_derivatives(a, 0.2, mach, 0.5, 25000.0)
    np.testing.assert_allclose(rd, [1.5 / mach, 0.0, -0.2289 - 6.796 * a * a, 0.0], rtol=1e-14)
    g = m.gradient(a, 0.2, mach, 0.5, 25000.0, qh)
    assert g[2, 0] == pytest.approx(qh * (-2 * 6.796 * a), rel=1e-14)  # dCm/dalpha at q_hat
    assert g[0, 2] == pytest.approx(-18.0 * a / mach**2 - qh * 1.5 / mach**2, rel=1e-14)


@settings(max_examples=25, deadline=None)
@given(st.floats(-0.1, 0.2), st.floats(4.0, 12.0), st.floats(-0.05, 0.05))
def test_coefficients_are_linear_in_q_hat(alpha, mach, qh):
    # invariant: C(q_hat) - C(0) = q_hat dC/dq_hat exactly up to round-off
    m = loads_model_file(_v2())
    c1 = m.evaluate(alpha, 0.0, mach, 0.5, 25e3, qh).as_array()
    c0 = m.evaluate(alpha, 0.0, mach, 0.5, 25e3).as_array()
    rd = m.rate_derivatives(alpha, 0.0, mach, 0.5, 25e3)
    np.testing.assert_allclose(c1 - c0, qh * rd, rtol=0, atol=1e-15)


def test_rate_variable_refused_in_version_1_and_above_power_1():
    text = HAND.replace("[provenance]", RATE_TERMS + "\n[provenance]")
    with pytest.raises(InputError, match="needs format = \"hypergap-model/2\"") as info:
        loads_model_file(text, "m.toml")
    # CL is read before Cm: the first refused term is CL's
    assert f"m.toml:{_line_of(text, 'q_hat = 1, mach')}:" in str(info.value)
    for bad in ("2", "-1", "1.0", "true"):
        with pytest.raises(InputError, match=r"q_hat = .* outside the allowed range \[0, 1\]"):
            loads_model_file(_v2(RATE_TERMS.replace("{ q_hat = 1 }", f"{{ q_hat = {bad} }}")))


def test_version_2_only_rate_terms_round_trip(tmp_path):
    # a coefficient with rate terms only (no q_hat-free part) is written and read back
    m = loads_model_file(_v2())
    only = ModelFile("r", VEHICLE, {"CL": Polynomial.zero(), "CD": Polynomial.zero(),
                                    "Cm": Polynomial.zero(), "CT": Polynomial.zero()},
                     rate_coefficients={"Cm": m.rate_coefficients["Cm"]})
    text = dumps_model_file(only)
    assert text.startswith('format = "hypergap-model/2"')
    back = read_model_file(write_model_file(only, tmp_path / "r.toml"))
    assert back.rate_coefficients["Cm"] == m.rate_coefficients["Cm"]
    assert back.coefficients["Cm"].n_terms == 0 and back.rate_coefficients["CL"].n_terms == 0
