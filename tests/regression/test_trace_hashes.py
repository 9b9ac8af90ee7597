"""Behaviour is kept: every regression episode's trace and summary hash as on the commit the
hashes file names (first the last commit before the redesign of issue 12; since the fail-safe
stack of issue 15, the commit that changed behaviour on purpose). A change that alters behaviour
on purpose regenerates the file (``trace_hashes.py --write --commit C``), updates the commit
below and says why in its commit message."""

from __future__ import annotations

from pathlib import Path

import orjson
import pytest

from regression import trace_hashes

EXPECTED = orjson.loads(trace_hashes.HASHES.read_bytes())
# the commit whose behaviour the hashes record
BEHAVIOUR_COMMIT = "a6fad1cbf16f4961101fa0854e3b92f39d381545"


def test_the_hashes_name_the_behaviour_commit() -> None:
    assert EXPECTED["commit"] == BEHAVIOUR_COMMIT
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
