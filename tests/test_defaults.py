"""The numbers shared across layers are defined once, in ``asildrive.defaults`` (issue 12).

The check reads number tokens (not comments or docstrings) of every source module: the tick
(0.05 s) as a factor, divisor or a dt/tick/step constant; the episode length (600); the
unknown-limit default (30 km/h) as a limit's default or fallback; the ego's size (4.7 m x 2.1 m)
on a line about a length or width.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from pathlib import Path

import asildrive
from asildrive import defaults

SRC = Path(asildrive.__file__).parent
HOME = Path(defaults.__file__)


def _numbers(path: Path) -> list[tuple[int, float, str, str]]:
    """(line, value, previous token, the line) of every number token of a module."""
    out, prev = [], ""
    tokens = tokenize.generate_tokens(io.StringIO(path.read_text(encoding="utf-8")).readline)
    for tok in tokens:
        if tok.type == tokenize.NUMBER:
            value = ast.literal_eval(tok.string)
            out.append((tok.start[0], value, prev, tok.line))
        if tok.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.COMMENT):
            prev = tok.string
    return out


def _offences(path: Path, root: Path = SRC) -> list[str]:
    found = []
    for line, value, prev, text in _numbers(path):
        low = text.lower()
        name = low.split("=")[0] if "=" in low else ""
        tick = value == 0.05 and (
            prev in ("*", "/") or any(w in name for w in ("dt", "tick", "step_s"))
        )
        episode = value == 600
        limit = value == 30.0 and (
            any(w in low for w in ("unknown", "fallback", "default"))
            or re.search(r"limit\w*\s*(:\s*float\s*)?=\s*30", low) is not None
        )
        size = (value == 4.7 and "length" in low) or (value == 2.1 and "width" in low)
        if tick or episode or limit or size:
            found.append(f"{path.relative_to(root)}:{line}: {text.strip()}")
    return found


def test_shared_numbers_live_only_in_defaults() -> None:
    offences = [o for p in sorted(SRC.rglob("*.py")) if p != HOME for o in _offences(p)]
    assert not offences, "\n".join(offences)


def test_the_check_finds_a_repeated_tick(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text("dt_s = 0.05\nx = 3 * 0.05\nlimit_kmh = 30.0\nlength_m = 4.7\nn = 600\n")
    assert len(_offences(module, tmp_path)) == 5
