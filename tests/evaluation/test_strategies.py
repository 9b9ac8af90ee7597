"""The strategy comparison on a tiny budget: every configuration, grouped by weather."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.evaluation.strategies import CONFIGS, strategy_table, weather_group
from asildrive.evaluation.table import read_episodes


def test_weather_groups() -> None:
    assert weather_group("ClearNoon") == "clear"
    assert weather_group("HardRainNoon") == "rain"
    assert weather_group("WetNoon") == "rain"  # puddles count as rain
    assert weather_group("ClearNight") == "night"


def test_table_rows_per_configuration() -> None:
    rows = [
        {
            "config": c,
            "seed": 1,
            "group": "rain",
            "collisions": 0,
            "red_light_violations": 1,
            "mean_lane_error_m": 0.1,
            "driving_score": 0.5,
        }
        for c, _, _ in CONFIGS
    ]
    table = strategy_table(rows)
    assert table.count("| rain |") == len(CONFIGS) and "| base_no_rules | all | 1 |" in table


def test_cli_runs_every_configuration(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app,
        [
            "experiment",
            "strategies",
            "--out",
            str(tmp_path),
            "--episodes",
            "1",
            "--steps",
            "20",
            "--policies",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.output
    table = (tmp_path / "table.md").read_text()
    for label, _, _ in CONFIGS:
        assert f"| {label} |" in table
    rows = read_episodes(tmp_path / "episodes.parquet")
    assert [r["key"] for r in rows] == [f"{label}/seed1000" for label, _, _ in CONFIGS]
    assert [r["driver"] for r in rows][-1] == "stack_no_rules"
