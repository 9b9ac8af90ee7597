"""Per-episode rows as Parquet (issue 13): a fixed schema, failed episodes as rows with nulls,
the rows of a campaign in its key order and equal to its campaign.json."""

from __future__ import annotations

import json
from pathlib import Path

from asildrive.evaluation.campaign import run_campaign
from asildrive.evaluation.table import (
    SCHEMA,
    TIMING_COLUMNS,
    episode_row,
    read_episodes,
    write_episodes,
)

IDENTITY = {"key": "c/ep000_seed3", "scenario": "random", "seed": 3, "driver": "stack"}

SUMMARY = {
    "scenario": "random",
    "seed": 3,
    "weather": "WetNight",
    "outcome": "collision",
    "steps": 412,
    "distance_m": 88.5,
    "collisions": {"vehicle": 1, "pedestrian": 0, "cyclist": 0, "static": 0, "total": 1},
    "red_light_violations": 0,
    "stop_sign_violations": 1,
    "crosswalk_yield_failures": 0,
    "off_road": 0,
    "lane_invasions": 2,
    "mean_lane_error_m": 0.12,
    "rule_triggers": {"75": 10, "3": 2},
    "safe_states": {"normal": 400, "minimal_risk": 12},
    "deadline_overruns": 0,
    "tick_latency_ms": {"p50": 0.4, "p99": 1.1},
    "driving_score": 0.3,
    "route_completion": 0.5,
    "infraction_penalty": 0.6,
    "hazard": {"kind": "jaywalker", "present": True, "first_tick": 80, "detail": ""},
    "perception": "sensor",
}


def test_a_row_flattens_the_summary(tmp_path: Path) -> None:
    row = episode_row(IDENTITY, SUMMARY)
    assert set(row) == set(SCHEMA.names)
    assert row["collisions"] == 1 and row["collisions_vehicle"] == 1
    assert row["stop_sign_violations"] == 1 and row["perception"] == "sensor"
    assert row["hazard_kind"] == "jaywalker" and row["hazard_first_tick"] == 80
    assert row["rule_triggers"] == [(3, 2), (75, 10)] and row["error"] is None
    back = read_episodes(write_episodes(tmp_path / "e.parquet", [row]))
    assert back[0]["rule_triggers"] == [(3, 2), (75, 10)]
    assert back[0]["safe_states"] == [("minimal_risk", 12), ("normal", 400)]
    assert back[0]["tick_latency_p99_ms"] == 1.1 and back[0]["weather"] == "WetNight"


def test_a_failed_episode_is_a_row_of_nulls_with_its_error(tmp_path: Path) -> None:
    failed = {"scenario": "random", "seed": 4, "outcome": "error", "error": "boom", "attempts": 2}
    rows = [episode_row(IDENTITY, SUMMARY), episode_row({**IDENTITY, "seed": 4}, failed)]
    back = read_episodes(write_episodes(tmp_path / "e.parquet", rows))
    assert back[1]["outcome"] == "error" and back[1]["error"] == "boom"
    assert back[1]["attempts"] == 2 and back[1]["driving_score"] is None
    assert back[1]["collisions"] is None and back[1]["rule_triggers"] is None


def test_campaign_rows_match_its_json(tmp_path: Path) -> None:
    run_campaign(tmp_path / "c", "random", 40, 2, steps=40, progress=False, jobs=1)
    doc = json.loads((tmp_path / "c" / "campaign.json").read_text())
    rows = read_episodes(tmp_path / "c" / "episodes.parquet")
    assert [r["key"] for r in rows] == ["c/ep000_seed40", "c/ep001_seed41"]
    for row, summary in zip(rows, doc["episodes"], strict=True):
        assert row["seed"] == summary["seed"] and row["outcome"] == summary["outcome"]
        assert row["driving_score"] == summary["driving_score"]
        assert row["collisions"] == summary["collisions"]["total"]
        assert dict(row["rule_triggers"]) == {
            int(k): v for k, v in summary["rule_triggers"].items()
        }
        assert row["driver"] == "stack" and row["strategy"] == "base"
    assert set(TIMING_COLUMNS) <= set(rows[0])
