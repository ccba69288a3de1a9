"""A self-contained HTML report: inline CSS, figures embedded as base64 PNG or SVG, no network.

The report is assembled from sections of paragraphs, tables and figures and written atomically
by the caller.  Every table can carry the paper's value beside ours.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass, field

from hypergap.report.figures import image_format
from hypergap.report.numbers import eng

__all__ = ["Figure", "HtmlReport", "Section", "Table"]

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#1b1b1b;line-height:1.45}
h1{font-size:1.7em;border-bottom:2px solid #345;padding-bottom:.2em}
h2{font-size:1.3em;margin-top:2em;color:#234}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}
th,td{border:1px solid #bbb;padding:.25em .5em;text-align:right}
th{background:#eef2f6;font-weight:600} th.g{text-align:center} td.l,th.l{text-align:left}
td.t{font-family:monospace;font-size:.9em;word-break:break-all}
colgroup.g{border-left:2px solid #789;border-right:2px solid #789}
caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}
figure{margin:1.2em 0} figure img{display:block;max-width:100%;height:auto;
border:1px solid #ddd;background:#fff}
figcaption{font-size:.9em;color:#444}
.note{font-size:.9em;color:#444} .warn{color:#a40000;font-weight:600}
nav a{margin-right:1em} code{background:#f3f3f3;padding:0 .2em}
"""


@dataclass(frozen=True)
class Table:
    """A table: header labels, rows of cells (str or number), optional caption and note.

    ``groups`` gives column groups, a two-row header where labels repeat (Table 2's
    "surrogate / full model / paper" under alpha, delta_e and phi): ``(label, span)`` pairs
    covering the columns left to right; a group with an empty label is a run of ungrouped
    columns whose header cell spans both rows.  Floats print with
    :func:`hypergap.report.numbers.eng` (4 significant digits); format a cell as a string to
    choose otherwise.  The first column is left-aligned text; the columns in ``text_columns``
    (indices: commands, paths) are left-aligned monospace, broken anywhere when too long (not at
    their hyphens only, which would split ``--out``); the others align right.
    """

    caption: str
    header: tuple[str, ...]
    rows: tuple[tuple, ...]
    note: str = ""
    groups: tuple[tuple[str, int], ...] = ()
    text_columns: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if self.groups and sum(n for _, n in self.groups) != len(self.header):
            raise ValueError(f"table {self.caption!r}: column groups span "
                             f"{sum(n for _, n in self.groups)} columns, header has "
                             f"{len(self.header)}")


@dataclass(frozen=True)
class Figure:
    """A figure embedded in the page; ``png`` holds PNG or SVG bytes (the field keeps its
    historical name; :func:`hypergap.report.figures.image_format` tells the format)."""

    caption: str
    png: bytes


@dataclass
class Section:
    """A report section: a title and an ordered list of blocks."""

    title: str
    blocks: list = field(default_factory=list)

    def paragraph(self, text: str, *, css: str = "") -> Section:
        """Append a paragraph (plain text, escaped)."""
        self.blocks.append(("p", text, css))
        return self

    def table(self, table: Table) -> Section:
        """Append a table."""
        self.blocks.append(("table", table, ""))
        return self

    def figure(self, figure: Figure) -> Section:
        """Append a figure."""
        self.blocks.append(("figure", figure, ""))
        return self


def _cell(value) -> str:
    if isinstance(value, float):
        return "&ndash;" if value != value else eng(value)  # NaN: a dash
    return html.escape(str(value))


def _th(label: str, i: int, attrs: str = "", left: tuple[int, ...] = ()) -> str:
    cls = ' class="l"' if i == 0 or i in left else ""
    return f"<th{cls}{attrs}>{html.escape(label)}</th>"


def _head_html(t: Table) -> str:
    """``<colgroup>`` elements and the one- or two-row ``<thead>``."""
    if not t.groups:
        return ("<thead><tr>" + "".join(_th(h, i, left=t.text_columns)
                                        for i, h in enumerate(t.header)) + "</tr></thead>")
    cols, top, bottom, i = [], [], [], 0
    for label, span in t.groups:
        cls = ' class="g"' if label else ""
        cols.append(f'<colgroup span="{span}"{cls}></colgroup>')
        if label:
            top.append(f'<th class="g" colspan="{span}" scope="colgroup">'
                       f"{html.escape(label)}</th>")
            bottom += [_th(h, i + k) for k, h in enumerate(t.header[i:i + span])]
        else:
            top += [_th(h, i + k, ' rowspan="2"') for k, h in enumerate(t.header[i:i + span])]
        i += span
    return ("".join(cols) + "<thead><tr>" + "".join(top) + "</tr><tr>" + "".join(bottom)
            + "</tr></thead>")


def _table_html(t: Table) -> str:
    body = "".join(
        "<tr>"
        + "".join(f'<td class="{"l t" if i in t.text_columns else "l" if i == 0 else ""}">'
                  f"{_cell(c)}</td>" for i, c in enumerate(r))
        + "</tr>"
        for r in t.rows
    )
    note = f'<p class="note">{html.escape(t.note)}</p>' if t.note else ""
    return (
        f"<table><caption>{html.escape(t.caption)}</caption>{_head_html(t)}"
        f"<tbody>{body}</tbody></table>{note}"
    )


def _figure_html(f: Figure) -> str:
    data = base64.b64encode(f.png).decode("ascii")
    mime = image_format(f.png).mime
    return (
        f'<figure><img alt="{html.escape(f.caption)}" src="data:{mime};base64,{data}">'
        f"<figcaption>{html.escape(f.caption)}</figcaption></figure>"
    )


class HtmlReport:
    """An HTML report made of sections.

    Parameters
    ----------
    title : str
        Page title and heading.
    intro : str
        First paragraph.
    """

    def __init__(self, title: str, intro: str = "") -> None:
        self.title = title
        self.intro = intro
        self.sections: list[Section] = []

    def section(self, title: str) -> Section:
        """Start and return a new section."""
        sec = Section(title)
        self.sections.append(sec)
        return sec

    def render(self) -> str:
        """The complete, self-contained HTML document."""
        parts = [
            "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
            f"<title>{html.escape(self.title)}</title><style>{_CSS}</style></head><body>",
            f"<h1>{html.escape(self.title)}</h1>",
        ]
        if self.intro:
            parts.append(f"<p>{html.escape(self.intro)}</p>")
        nav = "".join(
            f'<a href="#s{i}">{html.escape(s.title)}</a>' for i, s in enumerate(self.sections)
        )
        parts.append(f"<nav>{nav}</nav>")
        for i, sec in enumerate(self.sections):
            parts.append(f'<h2 id="s{i}">{html.escape(sec.title)}</h2>')
            for kind, obj, css in sec.blocks:
                if kind == "p":
                    cls = f' class="{css}"' if css else ""
                    parts.append(f"<p{cls}>{html.escape(obj)}</p>")
                elif kind == "table":
                    parts.append(_table_html(obj))
                else:
                    parts.append(_figure_html(obj))
        parts.append("</body></html>")
        return "\n".join(parts)
