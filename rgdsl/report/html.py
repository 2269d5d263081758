"""The report as one HTML file that needs nothing else: no scripts, fonts, styles or images
from anywhere but itself.

Pictures are PNG ``data:`` URIs, the style sheet is inline, fonts are the reader's own
(a system font stack) and there is no JavaScript, so the file opens the same offline, from a
mail attachment or years later. Every stored string (grammar names, rule names, reasons) is
HTML-escaped: a store can come from anyone.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

__all__ = ["Figure", "Section", "data_uri", "definition_table", "esc", "html_table", "page"]

STYLE = """
:root { color-scheme: light; }
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0 auto;
  max-width: 1100px; padding: 1.5rem; color: #1d2228; background: #fff; line-height: 1.45; }
h1 { font-size: 1.6rem; margin-bottom: 0.2rem; }
h2 { font-size: 1.25rem; border-bottom: 1px solid #d6dbe0; padding-bottom: 0.2rem;
  margin-top: 2rem; }
h3 { font-size: 1.05rem; margin: 0.4rem 0; }
.sub { color: #5a6570; margin-top: 0; }
nav a { margin-right: 1rem; }
table { border-collapse: collapse; margin: 0.5rem 0; font-size: 0.92rem; }
th, td { border: 1px solid #d6dbe0; padding: 0.25rem 0.6rem; text-align: left;
  vertical-align: top; }
th { background: #f1f3f5; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
code, pre { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace;
  font-size: 0.85rem; }
pre { background: #f6f8fa; padding: 0.6rem; overflow-x: auto; }
img { max-width: 100%; height: auto; border: 1px solid #e3e6ea; }
figure { margin: 0.4rem 1rem 0.4rem 0; display: inline-block; vertical-align: top; }
figcaption { font-size: 0.85rem; color: #5a6570; max-width: 640px; }
article.design { border-top: 1px solid #e3e6ea; padding-top: 0.6rem; margin-top: 1rem; }
ol.rules { columns: 3; font-size: 0.85rem; padding-left: 1.6rem; }
.note { color: #8a5a00; }
"""


def data_uri(png: bytes) -> str:
    """``png`` as a ``data:image/png;base64,...`` URI."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def esc(text: object) -> str:
    return html.escape(str(text), quote=True)


@dataclass(frozen=True)
class Figure:
    """A picture with its caption (alt text is the caption too)."""

    png: bytes
    caption: str

    def html(self) -> str:
        return (
            f'<figure><img src="{data_uri(self.png)}" alt="{esc(self.caption)}">'
            f"<figcaption>{esc(self.caption)}</figcaption></figure>"
        )


@dataclass(frozen=True)
class Section:
    """One titled part of the page; ``body`` is HTML made by this module's helpers."""

    anchor: str
    title: str
    body: str

    def html(self) -> str:
        return f'<section id="{esc(self.anchor)}"><h2>{esc(self.title)}</h2>{self.body}</section>'


def html_table(
    header: Sequence[str], rows: Iterable[Sequence[object]], *, numeric: Sequence[int] = ()
) -> str:
    """An HTML table; the columns in ``numeric`` are right-aligned."""
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = []
    for row in rows:
        cells = "".join(
            f'<td class="num">{esc(v)}</td>' if i in numeric else f"<td>{esc(v)}</td>"
            for i, v in enumerate(row)
        )
        body.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def definition_table(pairs: Iterable[tuple[str, object]]) -> str:
    """A two-column table of names and values (the configuration)."""
    rows = "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in pairs)
    return f"<table><tbody>{rows}</tbody></table>"


def page(title: str, subtitle: str, sections: Sequence[Section]) -> str:
    """The whole document."""
    nav = " ".join(f'<a href="#{esc(s.anchor)}">{esc(s.title)}</a>' for s in sections)
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'  # no favicon request: nothing outside the file
        f"<title>{esc(title)}</title><style>{STYLE}</style></head><body>"
        f'<h1>{esc(title)}</h1><p class="sub">{esc(subtitle)}</p><nav>{nav}</nav>'
        + "".join(s.html() for s in sections)
        + "</body></html>\n"
    )
