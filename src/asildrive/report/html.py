"""Small HTML building blocks: escaping, tables, embedded images, the page shell."""

from __future__ import annotations

import base64
import html
from collections.abc import Iterable, Sequence
from typing import Any

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #222;
  max-width: 1100px; margin: 1.5em auto; padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.8em; }
.sub { color: #666; margin-top: 0; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #ddd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { color: #555; font-size: 0.9em; margin-top: 0.3em; }
.frames { display: grid; grid-template-columns: repeat(auto-fill, minmax(460px, 1fr)); gap: 1em; }
.frames figure { margin: 0; }
.note { background: #fff7e0; border-left: 4px solid #e0a800; padding: 0.5em 0.8em; }
.bad { color: #b00020; font-weight: 600; }
.good { color: #1b7f3b; font-weight: 600; }
"""


def esc(value: Any) -> str:
    """HTML-escaped text of any value."""
    return html.escape(str(value), quote=True)


def data_uri(data: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def img(data: bytes, alt: str, mime: str = "image/png", cls: str = "") -> str:
    """An ``<img>`` holding ``data`` inline."""
    klass = f' class="{esc(cls)}"' if cls else ""
    return f'<img{klass} alt="{esc(alt)}" src="{data_uri(data, mime)}">'


def figure(data: bytes, alt: str, caption: str, mime: str = "image/png", cls: str = "") -> str:
    """An image with its caption (caption text is escaped)."""
    return f"<figure>{img(data, alt, mime, cls)}<figcaption>{esc(caption)}</figcaption></figure>"


def note(text: str) -> str:
    return f'<p class="note">{esc(text)}</p>'


def _cell(value: Any, raw: bool) -> str:
    if isinstance(value, bool):
        return f"<td>{'yes' if value else 'no'}</td>"
    if isinstance(value, int | float):
        return f'<td class="num">{esc(value)}</td>'
    return f"<td>{value if raw else esc(value)}</td>"


def table(
    header: Sequence[str], rows: Iterable[Sequence[Any]], raw_cols: Sequence[int] = ()
) -> str:
    """A table; columns in ``raw_cols`` hold ready HTML (links), the rest is escaped."""
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(_cell(v, i in raw_cols) for i, v in enumerate(row)) + "</tr>"
        for row in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def kv_table(rows: Iterable[tuple[str, Any]]) -> str:
    """A two-column table: a header cell per row."""
    body = "".join(f"<tr><th>{esc(k)}</th>{_cell(v, False)}</tr>" for k, v in rows)
    return f"<table><tbody>{body}</tbody></table>"


def page(title: str, subtitle: str, sections: Iterable[str]) -> str:
    """The whole self-contained document."""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{esc(title)}</title><style>{CSS}</style></head><body>"
        f'<h1>{esc(title)}</h1><p class="sub">{esc(subtitle)}</p>'
        + "\n".join(sections)
        + "</body></html>\n"
    )
