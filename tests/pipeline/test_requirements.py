"""Targets and requirements are said, met or missed, from the configured values (issue 12).

Reference: the issue's own case -- surrogate.target_vaf = 99.9 with held-out VAF 99.87 (CD)
and 99.63 (CT) must read as missed; moving the configured value moves the verdict (no
constant in the code).  Exact limits: a value equal to its requirement meets it.
"""

import io

import pytest

from hypergap.cli.run import print_requirements
from hypergap.config import load_run_config
from hypergap.pipeline.report_summary import requirements_block
from hypergap.pipeline.results import requirement_checks
from hypergap.report.html import HtmlReport


def _values(h_err=40.0, v_err=6.0, trimmed=70, points=81, positive=(1.0, 0.5)):
    return {
        "vaf": {"CL": 99.95, "CD": 99.87, "Cm": 99.93, "CT": 99.63},
        "altitude_error": h_err, "velocity_error": v_err, "trim_coverage": trimmed / points,
        "gap_margin_coverage": dict(zip(("ascent start", "terminal point"), positive,
                                        strict=True)),
    }


def _cfg(tmp_path, text=""):
    p = tmp_path / "run.toml"
    p.write_text(text)
    return load_run_config(p)


def _by_name(checks):
    return {c.name: c.to_dict() for c in checks}


def test_issue_case_vaf_missed_for_cd_and_ct(tmp_path):
    checks = _by_name(requirement_checks(_cfg(tmp_path, "[surrogate]\ntarget_vaf = 99.9\n"),
                                         **_values()))
    assert checks["surrogate CD held-out VAF"]["met"] is False
    assert checks["surrogate CT held-out VAF"]["met"] is False
    assert checks["surrogate CL held-out VAF"]["met"] is True
    assert checks["surrogate CD held-out VAF"]["required"] == pytest.approx(99.9, rel=1e-15)


def test_verdicts_follow_the_configuration(tmp_path):
    text = ("[surrogate]\ntarget_vaf = 99.5\n[requirements]\nmax_altitude_error_m = 30\n"
            "max_velocity_error_mps = 10\ntrim_coverage = 0.5\ngap_margin_coverage = 0.5\n")
    checks = _by_name(requirement_checks(_cfg(tmp_path, text), **_values()))
    assert checks["surrogate CD held-out VAF"]["met"] is True
    assert checks["surrogate CT held-out VAF"]["met"] is True
    assert checks["ascent max |h error|"]["met"] is False  # 40 m > 30 m
    assert checks["ascent max |V error|"]["met"] is True  # 6 m/s <= 10 m/s
    assert checks["trim coverage of the envelope grid"]["met"] is True  # 70/81 >= 0.5
    # exact limit: 0.5 of the ascent with a positive margin meets 0.5
    assert checks["positive gap margin along the ascent (terminal point)"]["met"] is True


def test_defaults_and_stage_not_completed(tmp_path):
    cfg = _cfg(tmp_path)
    assert cfg.requirements.max_altitude_error_m == pytest.approx(50.0, rel=1e-15)
    checks = _by_name(requirement_checks(cfg, **_values(h_err=None, v_err=None)))
    assert checks["ascent max |h error|"]["met"] is None  # not evaluated, not "met"
    assert checks["ascent max |V error|"]["value"] is None
    assert checks["trim coverage of the envelope grid"]["met"] is False  # 70/81 < 0.9


@pytest.mark.parametrize("bad", ["1.5", "-0.1"])
def test_bad_requirement_refused_by_name(tmp_path, bad):
    from hypergap.validation import InputError

    with pytest.raises(InputError, match="requirements.trim_coverage"):
        _cfg(tmp_path, f"[requirements]\ntrim_coverage = {bad}\n")


def test_report_and_cli_say_missed(tmp_path):
    checks = requirement_checks(_cfg(tmp_path), **_values())
    rep = HtmlReport("t", "intro")
    requirements_block(rep.section("Summary"), checks)
    html = rep.render()
    assert "MISSED" in html and "surrogate CD held-out VAF" in html
    assert "&gt;= 99.9 %" in html or ">= 99.9 %" in html
    buf = io.StringIO()
    print_requirements([c.to_dict() for c in checks], file=buf)
    text = buf.getvalue()
    assert text.startswith(f"requirements: {sum(c.met is True for c in checks)} of "
                           f"{len(checks)} met")
    assert "MISSED: surrogate CT held-out VAF = 99.63 % (required >= 99.9 %)" in text
    assert "ascent max |h error|" not in text  # met: listed only in the count
