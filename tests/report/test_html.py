"""HTML helpers: escaping, raw link columns, inline images."""

from __future__ import annotations

import base64

from asildrive.report import html


def test_table_escapes_text_but_not_raw_columns() -> None:
    out = html.table(("a", "b"), [("<x>", '<a href="r.html">r</a>')], raw_cols=(1,))
    assert "<td>&lt;x&gt;</td>" in out
    assert '<td><a href="r.html">r</a></td>' in out


def test_numbers_are_right_aligned_and_bools_read_yes_no() -> None:
    out = html.kv_table([("n", 3), ("flag", True)])
    assert '<td class="num">3</td>' in out and "<td>yes</td>" in out


def test_img_is_a_data_uri() -> None:
    data = b"\x89PNG"
    encoded = base64.b64encode(data).decode()
    tag = html.img(data, 'a "quoted" alt')
    assert tag == f'<img alt="a &quot;quoted&quot; alt" src="data:image/png;base64,{encoded}">'


def test_page_has_title_and_inline_css_only() -> None:
    page = html.page("T & U", "sub", ["<p>x</p>"])
    assert "<title>T &amp; U</title>" in page and "<style>" in page
    assert "http" not in page
