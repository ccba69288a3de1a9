"""study.html: constant metrics are stated, not plotted; commands sit in a left-aligned text
column; no 'failed' legend without failures."""

from hypergap.report.html import Table, _table_html
from hypergap.report.study_page import _constant_metrics, study_html


def _rows():
    return [{"index": k, "status": "ok", "message": "", "wing.leading_edge_sweep_deg": 45.0 + k,
             "mass_kg": 40000.0, "ncsm_ascent_start": 0.05 + 0.01 * k} for k in range(4)]


def test_constant_metrics_are_named_in_words():
    rows = _rows()
    assert _constant_metrics(rows, ["mass_kg", "ncsm_ascent_start"]) == {"mass_kg": 40000.0}
    summary = {"status_counts": {"ok": 4}, "samples": 4, "method": "grid", "seed": 1,
               "surrogate": False, "feasible": 4, "failures": [],
               "parameters": [{"key": "wing.leading_edge_sweep_deg", "low": 45, "high": 48}],
               "sensitivity": {}}
    variants = [{"index": 3, "values": {"wing.leading_edge_sweep_deg": 48.0},
                 "command": "hypergap run variants/00003-run.toml --out variants/00003-out"}]
    html = study_html(rows, summary, ["wing.leading_edge_sweep_deg"],
                      ["mass_kg", "ncsm_ascent_start"], variants)
    assert "The same in every sample (not plotted): mass_kg = 4" in html
    assert '<td class="l t">hypergap run variants/00003-run.toml' in html


def test_text_columns_are_left_aligned():
    t = Table("c", ("a", "b", "cmd"), (("x", 1.5, "run --out d"),), text_columns=(2,))
    html = _table_html(t)
    assert '<th class="l">cmd</th>' in html and '<td class="l t">run --out d</td>' in html
    assert '<td class="">1.5</td>' in html
