"""Study file validation, sample designs, variant vehicle files, sensitivity indices."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.study.config import Method, Metric, parse_study_config
from hypergap.study.design import sample_design, variant_config, variant_text
from hypergap.study.evaluate import evaluate_sample
from hypergap.study.results import sensitivity
from hypergap.validation import InputError

MINIMAL = """
[study]
method = "lhs"          # lhs | grid | sobol | morris
samples = 8             # lhs; sobol/morris take their SALib base count; grid uses `values`
seed = 1
[[parameter]]
key = "wing.leading_edge_sweep_deg"
range = [50.0, 60.0]    # or, for method = "grid": values = [55.0]
[[parameter]]
key = "mass.cg_x"
range = [19.0, 20.0]
"""


def test_minimal_form_of_the_issue_parses():
    s = parse_study_config(MINIMAL)
    assert s.method is Method.LHS and s.samples == 8 and s.seed == 1
    assert s.names == ("wing.leading_edge_sweep_deg", "mass.cg_x")
    assert s.metrics == tuple(Metric)  # default: every metric
    assert not s.surrogate


@pytest.mark.parametrize("text, field", [
    (MINIMAL.replace("seed = 1", "seed = 1\ncolour = 2"), "study.colour"),
    (MINIMAL.replace('method = "lhs"', 'method = "random"'), "study.method"),
    (MINIMAL.replace("wing.leading_edge_sweep_deg", "wing.sweep"), "parameter.key"),
    (MINIMAL.replace("[50.0, 60.0]", "[50.0, 90.0]"), "wing.leading_edge_sweep_deg.range"),
    (MINIMAL.replace("[50.0, 60.0]", "[nan, 60.0]"), "wing.leading_edge_sweep_deg.range"),
    (MINIMAL.replace("[19.0, 20.0]", "[20.0, 19.0]"), "mass.cg_x.range"),
    (MINIMAL.replace('"lhs"', '"grid"'), "parameter[0].values"),
    (MINIMAL.replace("seed = 1", 'seed = 1\nmetrics = ["ncsm", "speed"]'), "study.metrics"),
    (MINIMAL.replace("mass.cg_x", "mass.mode"), "parameter.key"),  # a string key
    (MINIMAL + '[[parameter]]\nkey = "mass.cg_x"\nrange = [19.0, 20.0]\n', "parameter.key"),
])
def test_bad_study_files_are_refused_naming_the_key(text, field):
    with pytest.raises(InputError) as info:
        parse_study_config(text)
    assert info.value.field == field
    assert field.split(".")[-1].split("[")[0] in str(info.value)


def test_grid_is_the_full_factorial():
    s = parse_study_config(MINIMAL.replace('"lhs"', '"grid"')
                           .replace("range = [50.0, 60.0]", "values = [50.0, 55.0, 60.0]")
                           .replace("range = [19.0, 20.0]", "values = [19.0, 20.0]"))
    x = sample_design(s)
    assert x.shape == (6, 2)
    assert {tuple(r) for r in x.tolist()} == {(a, b) for a in (50.0, 55.0, 60.0)
                                              for b in (19.0, 20.0)}


def test_lhs_is_a_latin_hypercube():
    """Latin property (McKay, Beckman & Conover 1979): each of the n strata of every range
    holds exactly one point."""
    x = sample_design(parse_study_config(MINIMAL))
    for j, (lo, hi) in enumerate([(50.0, 60.0), (19.0, 20.0)]):
        strata = np.floor((x[:, j] - lo) / (hi - lo) * 8).astype(int)
        assert sorted(strata) == list(range(8))


def test_salib_designs_have_their_published_sizes():
    """Saltelli (2002): N (d + 2) runs without second order; Morris (1991): r (d + 1)."""
    sob = parse_study_config(MINIMAL.replace('"lhs"', '"sobol"'))
    assert sample_design(sob).shape == (8 * 4, 2)
    mor = parse_study_config(MINIMAL.replace('"lhs"', '"morris"'))
    assert sample_design(mor).shape == (8 * 3, 2)


@settings(max_examples=25, deadline=None)
@given(sweep=st.floats(0.0, 80.0), cg=st.floats(-1e3, 1e3))
def test_variant_file_holds_the_values_and_keeps_the_rest(sweep, cg):
    base = parse_study_config(MINIMAL).vehicle_text
    text, cfg = variant_config(base, {"wing.leading_edge_sweep_deg": sweep, "mass.cg_x": cg})
    assert math.isclose(cfg.wing.leading_edge_sweep, math.radians(sweep), rel_tol=1e-12,
                        abs_tol=1e-15)
    assert math.isclose(cfg.mass.cg_x, cg, rel_tol=1e-12, abs_tol=1e-12)
    # every other key is unchanged, comments too
    a, b = tomllib.loads(base), tomllib.loads(text)
    a["wing"].pop("leading_edge_sweep_deg"), b["wing"].pop("leading_edge_sweep_deg")
    a["mass"].pop("cg_x"), b["mass"].pop("cg_x")
    assert a == b
    assert len(text.splitlines()) == len(base.splitlines())


def test_variant_adds_a_key_missing_from_the_file():
    text = variant_text('name = "x"\n[wing]\nroot_chord = 9.0\n', {"wing.semispan": 4.0,
                                                                    "elevon.side_gap": 0.05})
    d = tomllib.loads(text)
    assert d["wing"]["semispan"] == pytest.approx(4.0, abs=1e-12)
    assert d["elevon"]["side_gap"] == pytest.approx(0.05, abs=1e-12)


def _rows(names, x, y):
    return [{"index": i, **dict(zip(names, r)), "status": "ok", "message": "",
             "ncsm_ascent_start": float(v)} for i, (r, v) in enumerate(zip(x, y))]


ISHIGAMI = """
[study]
method = "sobol"
samples = 1024
seed = 3
metrics = ["ncsm"]
[[parameter]]
key = "mass.cg_x"
range = [-3.141592653589793, 3.141592653589793]
[[parameter]]
key = "mass.cg_z"
range = [-3.141592653589793, 3.141592653589793]
[[parameter]]
key = "wing.height_above_bottom"
range = [-3.141592653589793, 3.141592653589793]
"""


def test_sobol_indices_of_the_ishigami_function():
    """Ishigami & Homma (1990), a = 7, b = 0.1: S1 = (0.3139, 0.4424, 0),
    ST = (0.5576, 0.4424, 0.2437) (analytical; Saltelli et al. 2010, Table 3).  Tolerance
    0.05: the Monte-Carlo error of Saltelli's estimators at N = 1024 is about 0.02."""
    s = parse_study_config(ISHIGAMI)
    x = sample_design(s)
    y = np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
    res = sensitivity(s, _rows(s.names, x, y))["ncsm_ascent_start"]
    s1 = [res[k]["S1"] for k in s.names]
    st_ = [res[k]["ST"] for k in s.names]
    np.testing.assert_allclose(s1, [0.3139, 0.4424, 0.0], atol=0.05)
    np.testing.assert_allclose(st_, [0.5576, 0.4424, 0.2437], atol=0.05)


def test_morris_elementary_effects_of_a_linear_function():
    """Morris (1991): on y = sum a_i x_i each elementary effect is a_i times the range
    (SALib reports effects per unit of the scaled [0, 1] input), so mu* = |a_i| (hi - lo)
    and sigma = 0 exactly; 1e-9 allows for rounding in the differences."""
    s = parse_study_config(ISHIGAMI.replace('"sobol"', '"morris"').replace("1024", "10"))
    x = sample_design(s)
    a = np.array([2.0, -0.5, 0.0])
    res = sensitivity(s, _rows(s.names, x, x @ a))["ncsm_ascent_start"]
    width = 2 * math.pi
    for k, ak in zip(s.names, a):
        assert res[k]["mu_star"] == pytest.approx(abs(ak) * width, abs=1e-9)
        assert res[k]["sigma"] == pytest.approx(0.0, abs=1e-9)


def test_a_failing_variant_is_a_row_with_its_stage_and_reason():
    s = parse_study_config(MINIMAL.replace("seed = 1", 'seed = 1\nmetrics = ["mass"]'))
    # an elevon span beyond the semispan tip cannot be built
    row = evaluate_sample(s, 3, {"wing.leading_edge_sweep_deg": 55.0, "mass.cg_x": 1e9})
    assert row["status"] == "failed" and row["index"] == 3
    assert row["message"].startswith("vehicle file:") and "mass.cg_x" in row["message"]
    assert math.isnan(row["ncsm_ascent_start"])


def test_an_unexpected_exception_is_recorded_as_error(monkeypatch):
    import hypergap.study.evaluate as ev

    def boom(cfg):
        raise ZeroDivisionError("division by zero in a test")

    monkeypatch.setattr(ev, "build_vehicle", boom)
    s = parse_study_config(MINIMAL.replace("seed = 1", 'seed = 1\nmetrics = ["mass"]'))
    row = evaluate_sample(s, 0, {"wing.leading_edge_sweep_deg": 55.0, "mass.cg_x": 19.5})
    assert row["status"] == "error"
    assert row["message"] == "geometry: ZeroDivisionError: division by zero in a test"


LHS3 = ISHIGAMI.replace('"sobol"', '"lhs"').replace("1024", "64")


def test_src_of_a_linear_function_are_the_analytical_ones():
    """Linear y = sum a_i x_i with independent uniform inputs: R^2 = 1 and
    SRC_i = a_i sigma_i / sigma_y, sigma_i = (hi - lo) / sqrt(12), and sum SRC_i^2 = R^2 = 1
    for uncorrelated columns
    (Saltelli et al. 2008, The Primer, section 1.2.5).  R^2 is exact up to rounding (1e-12);
    the SRC use the sample's own standard deviations, so against the population values the
    tolerance 0.03 covers the 64-point hypercube's residual column correlations."""
    s = parse_study_config(LHS3)
    x = sample_design(s)
    a = np.array([2.0, -0.5, 0.0])
    res = sensitivity(s, _rows(s.names, x, x @ a + 3.0))["ncsm_ascent_start"]
    assert res["r_squared"] == pytest.approx(1.0, abs=1e-12)
    want = a / np.sqrt(np.sum(a**2))  # equal ranges: sigma_i cancel
    got = np.array([res[k]["SRC"] for k in s.names])
    np.testing.assert_allclose(got, want, atol=0.03)


@settings(max_examples=20, deadline=None)
@given(k=st.floats(0.1, 5.0), shift=st.floats(-10.0, 10.0))
def test_spearman_sees_any_monotone_effect_exactly(k, shift):
    """Spearman's rho is invariant under monotone maps (Spearman 1904): y = exp(k x_1) + c
    gives rho_1 = 1 and rho_2 = rho(x_2, x_1) (the design's own rank correlation), exactly up
    to rounding, whatever the nonlinearity (where the SRC see only its linear part)."""
    s = parse_study_config(LHS3)
    x = sample_design(s)
    res = sensitivity(s, _rows(s.names, x, np.exp(k * x[:, 0] / 4) + shift))
    r = res["ncsm_ascent_start"]
    assert r[s.names[0]]["spearman"] == pytest.approx(1.0, abs=1e-12)
    from scipy.stats import spearmanr

    assert r[s.names[1]]["spearman"] == pytest.approx(
        float(spearmanr(x[:, 1], x[:, 0]).statistic), abs=1e-12)
    assert r["r_squared"] <= 1.0 + 1e-12


def test_grid_with_too_few_samples_names_the_reason():
    s = parse_study_config(MINIMAL.replace('"lhs"', '"grid"')
                           .replace("range = [50.0, 60.0]", "values = [50.0, 55.0]")
                           .replace("range = [19.0, 20.0]", "values = [19.5]"))
    x = sample_design(s)
    res = sensitivity(s, _rows(s.names, x, x[:, 0]))["ncsm_ascent_start"]
    assert "need at least 4" in res["skipped"]


def test_the_page_draws_the_regression_indices_of_an_lhs_study():
    from hypergap.report.study_page import study_html
    from hypergap.study.results import summary

    s = parse_study_config(LHS3)
    x = sample_design(s)
    rows = _rows(s.names, x, x @ np.array([2.0, -0.5, 0.0]))
    for r in rows:
        r.update(seconds=1.0, cpu_seconds=1.0)
    sens = sensitivity(s, rows)
    data = summary(s, rows, computed=len(rows), seconds=1.0, workers=1, best=[], sens=sens)
    page = study_html(rows, data, list(s.names), ["ncsm_ascent_start"], [])
    assert "standardized regression coefficients" in page and "<img" in page
    assert "no sensitivity indices" not in page
