"""Closed-loop episodes on the embedded SUMO world: every named scenario, behaviour, determinism.

One SUMO simulation per test worker (libsumo), reloaded for each episode.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.messages import TIMING_FIELDS
from asildrive.world.scenario import scenario_names
from support import assert_stops_for_walker_on_crosswalk, episode


@pytest.mark.parametrize("name", [n for n in scenario_names() if n != "random"])
def test_every_named_scenario_makes_its_hazard_happen(world, tmp_path: Path, name: str) -> None:
    summary, trace = episode(world, name, tmp_path)
    assert summary["hazard"]["present"] or summary["hazard"]["kind"] == "none", summary["hazard"]
    assert summary["collisions"]["total"] == 0, summary
    assert summary["outcome"] in {"good_progress", "completed", "timeout", "blocked"}
    assert len(trace) == summary["steps"]
    assert (tmp_path / "summary.json").exists()


def test_stops_before_the_line_at_a_red_light_in_heavy_rain(world, tmp_path: Path) -> None:
    summary, trace = episode(world, "red_light_heavy_rain", tmp_path)
    assert summary["red_light_violations"] == 0
    stopped = [
        t
        for t in trace
        if t["perception"]["traffic_light"]["state"] == "red"
        and t["perception"]["ego_speed_kmh"] < 0.5
    ]
    assert stopped, "the ego never stood at the red light"
    gap = stopped[0]["perception"]["traffic_light"]["distance_m"]
    assert 0.0 <= gap <= 6.0, f"stopped {gap:.1f} m before the line"
    assert 53 in map(int, summary["rule_triggers"])


def test_stops_for_a_pedestrian_on_the_crosswalk(world, tmp_path: Path) -> None:
    summary, trace = episode(world, "pedestrian_crosswalk", tmp_path)
    assert_stops_for_walker_on_crosswalk(summary, trace)


def test_no_collision_when_the_lead_brakes_hard(world, tmp_path: Path) -> None:
    for seed in (1, 2, 3):
        summary, _ = episode(world, "lead_vehicle_emergency_brake", tmp_path / str(seed), seed)
        assert summary["hazard"]["present"], summary["hazard"]
        assert summary["collisions"]["total"] == 0, (seed, summary["collisions"])


def test_rules_fire_where_the_paper_shows_them(world, tmp_path: Path) -> None:
    fired = {}
    for name in ("heavy_rain", "occluded_cross_traffic", "following_in_storm"):
        summary, _ = episode(world, name, tmp_path / name)
        fired[name] = set(map(int, summary["rule_triggers"]))
    assert 53 in fired["heavy_rain"]
    assert 75 in fired["occluded_cross_traffic"]
    assert {156, 93} <= fired["following_in_storm"]


def test_sensor_dropout_degrades_the_safe_state(world, tmp_path: Path) -> None:
    _, trace = episode(world, "sensor_dropout", tmp_path)
    blind = {"camera_dropout", "lidar_dropout"}
    during = [t for t in trace if blind <= set(t["perception"]["sensors"]["faults"])]
    assert during
    assert all(t["decision"]["safe_state"] != "normal" or t["decision"]["stop"] for t in during)
    assert any(
        t["decision"]["safe_state"] in ("degraded", "minimal_risk", "safe_stop") for t in during
    )


def _untimed(trace: list[dict]) -> list[dict]:
    for t in trace:
        for key in TIMING_FIELDS:
            t["decision"].pop(key, None)
    return trace


def test_same_scenario_and_seed_give_the_same_trace(world, tmp_path: Path) -> None:
    _, first = episode(world, "random", tmp_path / "a", seed=5, steps=300)
    _, second = episode(world, "random", tmp_path / "b", seed=5, steps=300)
    assert _untimed(first) == _untimed(second)
    _, other = episode(world, "random", tmp_path / "c", seed=6, steps=300)
    assert _untimed(other) != _untimed(first)


def test_the_trace_on_disk_is_at_most_a_second_behind(tmp_path: Path) -> None:
    """A killed run loses at most ``FLUSH_TICKS`` ticks of its trace (not the 256 KiB buffer)."""
    from asildrive.episode import TraceWriter

    path = tmp_path / "trace.jsonl"
    writer = TraceWriter(path)
    for tick in range(45):
        writer.write({"tick": tick})
    assert len(path.read_bytes().splitlines()) == 40  # flushed at 20 and 40, not yet closed
    writer.close()
    assert len(path.read_bytes().splitlines()) == 45
