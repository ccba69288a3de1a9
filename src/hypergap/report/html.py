"""A self-contained HTML report: inline CSS, figures embedded as base64 PNG or SVG, no network.

The report is assembled from sections of paragraphs, tables and figures and written atomically
by the caller.  Every table can carry the paper's value beside ours.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass, field

from hypergap.report.figures import image_format

__all__ = ["Figure", "HtmlReport", "Section", "Table"]

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#1b1b1b;line-height:1.45}
h1{font-size:1.7em;border-bottom:2px solid #345;padding-bottom:.2em}
h2{font-size:1.3em;margin-top:2em;color:#234}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}
th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#eef2f6} td.l,th.l{text-align:left}
caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}
figure{margin:1.2em 0} figure img{display:block;max-width:100%;height:auto;
border:1px solid #ddd;background:#fff}
figcaption{font-size:.9em;color:#444}
.note{font-size:.9em;color:#444} .warn{color:#a40000;font-weight:600}
nav a{margin-right:1em} code{background:#f3f3f3;padding:0 .2em}
"""


@dataclass(frozen=True)
class Table:
    """A table: header labels, rows of cells (str or number), optional caption and note."""

    caption: str
    header: tuple[str, ...]
    rows: tuple[tuple, ...]
    note: str = ""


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
        if value != value:  # NaN
            return "&ndash;"
        text = f"{value:.4g}" if abs(value) < 1e4 else f"{value:,.0f}"
    else:
        text = html.escape(str(value))
    return text


def _table_html(t: Table) -> str:
    head = "".join(
        f'<th class="{"l" if i == 0 else ""}">{html.escape(h)}</th>' for i, h in enumerate(t.header)
    )
    body = "".join(
        "<tr>"
        + "".join(f'<td class="{"l" if i == 0 else ""}">{_cell(c)}</td>' for i, c in enumerate(r))
        + "</tr>"
        for r in t.rows
    )
    note = f'<p class="note">{html.escape(t.note)}</p>' if t.note else ""
    return (
        f"<table><caption>{html.escape(t.caption)}</caption><thead><tr>{head}</tr></thead>"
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
