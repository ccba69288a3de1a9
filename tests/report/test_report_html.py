"""The HTML report is self-contained and escapes what it shows."""

import base64

from hypergap.report.html import Figure, HtmlReport, Table

PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="
)


def test_tables_figures_and_escaping():
    rep = HtmlReport("t <1>", "intro & more")
    sec = rep.section("S")
    sec.paragraph("a < b")
    sec.table(Table("cap", ("name", "value"), (("x", float("nan")), ("y", 48000.0),
                                               ("z", 0.091302))))
    sec.figure(Figure("fig", PNG))
    html = rep.render()
    assert html.startswith("<!DOCTYPE html>")
    assert "t &lt;1&gt;" in html and "intro &amp; more" in html and "a &lt; b" in html
    # engineering numbers (hypergap.report.numbers.eng): every integer digit, 4 significant
    assert "48000" in html and "0.0913" in html and "&ndash;" in html
    assert "data:image/png;base64," + base64.b64encode(PNG).decode() in html
    # nothing is fetched from the network
    assert "src=\"http" not in html and "href=\"http" not in html


def test_column_groups_make_a_two_row_header():
    """Issue 14: repeated headers ('full model / paper' under alpha, delta_e, phi) go under
    one group label each, with a <colgroup> per group (HTML 5.2, section 4.9.3)."""
    sub = ("ours", "paper")
    t = Table("trim", ("Mach [-]", *sub, *sub), ((6.0, 1.5, 2.16, 10.0, 14.4),),
              groups=(("", 1), ("alpha [deg]", 2), ("delta_e [deg]", 2)))
    rep = HtmlReport("t")
    rep.section("S").table(t)
    html = rep.render()
    assert html.count("<colgroup") == 3
    assert '<th class="g" colspan="2" scope="colgroup">alpha [deg]</th>' in html
    assert '<th class="l" rowspan="2">Mach [-]</th>' in html
    head = html.split("<thead>")[1].split("</thead>")[0]
    assert head.count("<tr>") == 2 and head.count(">paper<") == 2


def test_column_groups_must_cover_the_header():
    import pytest

    with pytest.raises(ValueError, match="span 2 columns, header has 3"):
        Table("t", ("a", "b", "c"), (), groups=(("", 1), ("g", 1)))
