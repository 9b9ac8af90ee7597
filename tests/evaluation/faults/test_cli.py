"""``asildrive fault-suite`` in process: one short scenario, two cells; bad input in one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app

RUNNER = CliRunner()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--scenarios", "no_such_scenario"], "unknown scenario 'no_such_scenario' (choose from:"),
        (["--faults", "camera_dropout_2"], "unknown fault 'camera_dropout_2' (choose from: none,"),
    ],
)
def test_unknown_names_exit_2_with_the_choices(tmp_path: Path, args: list, message: str) -> None:
    result = RUNNER.invoke(app, ["fault-suite", *args, "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.output.split())
    assert not (tmp_path / "o").exists()


def test_out_must_not_be_a_file(tmp_path: Path) -> None:
    path = tmp_path / "file"
    path.write_text("x")
    result = RUNNER.invoke(app, ["fault-suite", "--out", str(path)])
    assert result.exit_code == 2 and "is a file" in result.output


def test_checkpoint_faults_need_policies(tmp_path: Path) -> None:
    args = ["--faults", "checkpoint_nan", "--policies", str(tmp_path), "--out", str(tmp_path / "o")]
    result = RUNNER.invoke(app, ["fault-suite", *args])
    assert result.exit_code == 2 and "need trained policies" in result.output


@pytest.mark.slow
def test_a_tiny_suite_writes_faults_json_and_the_table(tmp_path: Path) -> None:
    out = tmp_path / "suite"
    args = [
        "--scenarios",
        "lead_vehicle_emergency_brake",
        "--faults",
        "camera_dropout_1,latency_2x",
    ]
    result = RUNNER.invoke(
        app, ["fault-suite", *args, "--out", str(out), "--jobs", "1", "--traces"]
    )
    assert result.exit_code == 0, result.output
    doc = json.loads((out / "faults.json").read_text())
    assert doc["schema"] == "asildrive.faults/1" and doc["seed"] == 1
    assert set(doc["provenance"]) == {"command", "commit"}
    cells = {c["fault"]: c for c in doc["cells"]}
    assert set(cells) == {"camera_dropout_1", "latency_2x"}
    for cell in cells.values():
        assert cell["collisions"] == 0 and cell["red_light_violations"] == 0
        assert cell["pass"], cell
    table = (out / "table.md").read_text()
    assert "| `camera_dropout_1` | 0 / 0 /" in table and "lead_vehicle_emergency_brake" in table

    def ticks(fault: str, test) -> list[int]:
        lines = (out / "cells/lead_vehicle_emergency_brake" / fault / "trace.jsonl").read_text()
        return [r["tick"] for r in map(json.loads, lines.splitlines()) if test(r)]

    start = doc["scenarios"]["lead_vehicle_emergency_brake"]["start_tick"]
    dropped = ticks("camera_dropout_1", lambda r: r["perception"]["sensors"]["faults"])
    assert dropped == [start]  # one tick, at tick resolution
    busy = ticks("latency_2x", lambda r: any("stack busy" in n for n in r["command"]["notes"]))
    assert busy == [start, start + 1]
