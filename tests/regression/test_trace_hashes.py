"""The redesign of issue 12 keeps behaviour: every regression episode's trace and summary hash
as on the last commit before it (the hashes file names that commit). A later change that alters
behaviour on purpose regenerates the file (``trace_hashes.py --write``), updates the commit
below and says why in its commit message."""

from __future__ import annotations

from pathlib import Path

import orjson
import pytest

from regression import trace_hashes

EXPECTED = orjson.loads(trace_hashes.HASHES.read_bytes())
PRE_REDESIGN_COMMIT = "9619bf64f41df6a2ac6921e54e6f54444827f108"


def test_the_hashes_name_the_pre_redesign_commit() -> None:
    assert EXPECTED["commit"] == PRE_REDESIGN_COMMIT
    assert sorted(EXPECTED["cases"]) == sorted(trace_hashes.cases())


@pytest.mark.parametrize("key", sorted(trace_hashes.cases()))
def test_trace_and_summary_unchanged(key: str, tmp_path: Path) -> None:
    got = trace_hashes.run_case(
        trace_hashes.default_cli(), key, trace_hashes.cases()[key], tmp_path
    )
    want = EXPECTED["cases"][key]
    first = next(
        (i for i, (a, b) in enumerate(zip(got["ticks"], want["ticks"], strict=False)) if a != b),
        None,
    )
    assert first is None, f"{key}: trace differs from tick index {first} on"
    assert len(got["ticks"]) == len(want["ticks"]), f"{key}: episode length changed"
    assert got["summary"] == want["summary"], f"{key}: summary differs"
