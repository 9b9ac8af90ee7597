"""Damaged YAML inputs (route sets, scenarios, reward versions) and summaries (rules coverage)
get one line naming the file (and the line) and exit code 2, never a traceback (issue 15)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.rl.rewards.version import versions_dir
from asildrive.world.scenario import scenario_dir
from support import SHORT_ROUTE

RUNNER = CliRunner()


def _commands(path: Path, tmp: Path) -> dict[str, list[str]]:
    return {
        "route": ["routes", "list", str(path)],
        "benchmark": ["benchmark", "--routes", str(path), "--drivers", "idm", "--out", str(tmp)],
        "scenario": ["run", "--scenario", str(path), "--steps", "5", "--out", str(tmp / "r")],
        "reward": [
            "train",
            *("--controller", "curve", "--reward", str(path), "--episodes", "1"),
            *("--steps", "10", "--out", str(tmp / "t")),
        ],
    }


SOURCES = {
    "route": lambda: SHORT_ROUTE,
    "benchmark": lambda: SHORT_ROUTE,
    "scenario": lambda: (scenario_dir() / "heavy_rain.yaml").read_text(),
    "reward": lambda: (versions_dir() / "v1.yaml").read_text(),
}


def _error(args: list[str]) -> str:
    result = RUNNER.invoke(app, args)
    assert "Traceback" not in result.output
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


@pytest.mark.parametrize("kind", sorted(SOURCES))
def test_a_binary_file_names_the_file_and_line(kind: str, tmp_path: Path) -> None:
    path = tmp_path / f"{kind}.yaml"
    path.write_bytes(b"name: x\n" + bytes(range(128, 256)))
    line = _error(_commands(path, tmp_path)[kind])
    assert line == f"error: {path}:2: not UTF-8 text (byte 8; a binary file?)"


@pytest.mark.parametrize("kind", sorted(SOURCES))
def test_an_empty_file_says_so(kind: str, tmp_path: Path) -> None:
    path = tmp_path / f"{kind}.yaml"
    path.write_text("")
    line = _error(_commands(path, tmp_path)[kind])
    assert line.startswith(f"error: {path}: empty file")


@pytest.mark.parametrize("kind", sorted(SOURCES))
def test_a_list_instead_of_a_mapping(kind: str, tmp_path: Path) -> None:
    path = tmp_path / f"{kind}.yaml"
    path.write_text("- 1\n- 2\n")
    assert _error(_commands(path, tmp_path)[kind]).startswith(f"error: {path}: ")


@pytest.mark.parametrize("kind", ["route", "reward"])
def test_a_file_cut_in_the_middle_names_a_line(kind: str, tmp_path: Path) -> None:
    text = SOURCES[kind]()
    path = tmp_path / f"{kind}.yaml"
    path.write_text(text[: len(text) // 2])
    assert _error(_commands(path, tmp_path)[kind]).startswith(f"error: {path}:")


def test_rules_coverage_of_a_damaged_summary(tmp_path: Path) -> None:
    path = tmp_path / "ep000" / "summary.json"
    path.parent.mkdir()
    path.write_text('{"rule_triggers": {"1": 2},')
    assert _error(["rules", "coverage", str(tmp_path)]) == (
        f"error: {path}:1: not an episode summary: cut short (the JSON ends unfinished)"
    )
