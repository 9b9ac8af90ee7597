"""``asildrive fuzz`` end to end on a tiny budget, and its one-line refusals of bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app


def test_a_tiny_fuzz_writes_fuzz_json(tmp_path: Path) -> None:
    out = tmp_path / "fz"
    args = ["fuzz", "--budget", "2", "--seed", "3", "--out", str(out), "--steps", "40"]
    args += ["--templates", "lead_vehicle_emergency_brake", "--jobs", "1", "--json"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    doc = json.loads((out / "fuzz.json").read_text())
    for key in ("provenance", "search", "seed", "budget", "templates", "summary", "episodes"):
        assert key in doc, key
    assert doc["provenance"]["command"].startswith("asildrive ")
    assert doc["search"] == "guided" and doc["budget"] == 2 and len(doc["episodes"]) == 2
    episode = doc["episodes"][0]
    assert episode["template"] == "lead_vehicle_emergency_brake" and episode["steps"] <= 40
    assert {"params", "badness", "failures", "min_ttc_s"} <= set(episode)
    assert doc["summary"]["distinct_failures"] == len(doc["distinct_failures"])
    assert (out / "episodes.parquet").is_file() and (out / "findings").is_dir()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--budget", "0"], "budget"),
        (["--budget", "2", "--templates", "no_such_template"], "unknown template"),
        (["--budget", "2", "--search", "sideways"], "unknown search"),
        (["--budget", "2", "--out", "FILE"], "is a file"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, args: list[str], message: str) -> None:
    (tmp_path / "FILE").write_text("x")
    args = [str(tmp_path / a) if a == "FILE" else a for a in args]
    if "--out" not in args:
        args += ["--out", str(tmp_path / "fz")]
    result = CliRunner().invoke(app, ["fuzz", *args])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert message in result.output
