"""Closed-loop episodes on the embedded SUMO world: every named scenario, behaviour, determinism.

One SUMO simulation per test worker (libsumo), reloaded for each episode.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.world.scenario import scenario_names
from support import assert_stops_for_walker_on_crosswalk, episode, untimed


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


def test_same_scenario_and_seed_give_the_same_trace(world, tmp_path: Path) -> None:
    _, first = episode(world, "random", tmp_path / "a", seed=5, steps=300)
    _, second = episode(world, "random", tmp_path / "b", seed=5, steps=300)
    assert untimed(first) == untimed(second)
    _, other = episode(world, "random", tmp_path / "c", seed=6, steps=300)
    assert untimed(other) != untimed(first)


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


# --- where the speed goes: the breakdown of ticks by what decided them -------------------------

LIMIT_KMH = 50.0


def _obs(speed_mps: float):
    import dataclasses

    from asildrive.messages import RoadInfo
    from support import ego_state, observation

    obs = observation(ego=ego_state(speed=speed_mps))
    return dataclasses.replace(obs, road=RoadInfo(speed_limit_kmh=LIMIT_KMH))


def _rec(agent: str, speed: float, stop: bool = False, **metrics):
    from asildrive.messages import Asil, Recommendation

    return Recommendation(agent, Asil.B, speed, stop=stop, metrics=metrics)


def _decision(by: str, recs=(), **fields):
    from asildrive.messages import (
        DecidedBy,
        Decision,
        DrivingMode,
        OddStatus,
        SafeState,
        Turn,
    )

    return Decision(
        tick=0,
        timestamp_s=0.0,
        target_speed_kmh=0.0,
        steering_offset_m=0.0,
        stop=False,
        mode=DrivingMode.NORMAL,
        turn=Turn.LANE_FOLLOW,
        safe_state=SafeState.NORMAL,
        odd_status=OddStatus.NORMAL,
        decided_by=DecidedBy(by),
        recommendations=tuple(recs),
        **fields,
    )


def _ticks():
    """(ego speed m/s, Decision): every branch of the reason key once or twice."""
    from asildrive.drivers.base import driver_decision
    from asildrive.messages import Asil, PerceptionState, Veto

    four = (
        _rec("safety", 30.0),
        _rec("situation", 45.0),
        _rec("planning", 40.0, binding="limit"),
        _rec("behavior", 50.0),
    )
    junction = (_rec("safety", 50.0), _rec("planning", 20.0, binding="junction"))
    return [
        (10.0, _decision("fusion", four, governing_rule=53)),  # 36 km/h: 14 lost
        (5.0, _decision("fusion", junction)),  # 18 km/h: 32 lost
        (0.0, _decision("fusion", junction)),  # standing: 50 lost
        (
            0.05,  # standing too; the first reason decides, a stop is the lowest target
            _decision(
                "emergency",
                (_rec("safety", 10.0), _rec("planning", 30.0, stop=True)),
                emergency=(
                    "front distance 3.1 m below the braking distance 5.0 m",
                    "red light 12.0 m ahead, inside stopping distance 14.0 m",
                ),
                governing_rule=53,
            ),
        ),
        (
            20.0,  # 72 km/h, above the limit: nothing lost
            _decision(
                "veto",
                four,
                veto=Veto("safety", Asil.D, 0.9, "stop"),
                governing_rule=93,
            ),
        ),
        (
            12.5,  # 45 km/h: 5 lost
            _decision("veto", four, veto=Veto("situation", Asil.C, 0.95, "stop")),
        ),
        (  # a failed agent's placeholder (0 km/h) is not the slowest
            0.0,
            _decision(
                "watchdog", (_rec("safety", 0.0), _rec("planning", 30.0)), failed_agents=("safety",)
            ),
        ),
        (  # a tie goes to the first in the Decision's order; no binding, none in the key
            10.0,
            _decision("fusion", (_rec("situation", 20.0), _rec("planning", 20.0))),
        ),
        (
            13.0,
            driver_decision(
                "idm", PerceptionState(), 0, target_speed_kmh=40.0, stop=False, reasoning=()
            ),
        ),
    ]


def _tally():
    from asildrive.episode import DecisionTally

    tally = DecisionTally()
    for speed, decision in _ticks():
        tally.add(_obs(speed), decision)
    return tally.summary()


def test_the_breakdown_of_ticks_counts_every_reason() -> None:
    got = _tally()
    assert got["ticks"] == 9 and got["standing_ticks"] == 3
    assert got["by_cascade"] == {
        "fusion": 4,
        "veto": 2,
        "driver": 1,
        "emergency": 1,
        "watchdog": 1,
    }
    assert list(got["by_cascade"]) == ["fusion", "veto", "driver", "emergency", "watchdog"]
    assert got["by_reason"] == {
        "fusion:planning:junction": 2,
        "driver": 1,
        "emergency:front_distance": 1,
        "fusion:rule 53": 1,
        "fusion:situation": 1,
        "veto:safety:rule 93": 1,
        "veto:situation": 1,
        "watchdog": 1,
    }
    assert got["standing_by_reason"] == {
        "emergency:front_distance": 1,
        "fusion:planning:junction": 1,
        "watchdog": 1,
    }
    # km/h below the limit x 0.05 s; 0.05 m/s is 0.18 km/h
    assert got["speed_lost_kmh_s"] == {
        "fusion:planning:junction": round((32.0 + 50.0) * 0.05, 3),
        "emergency:front_distance": round((50.0 - 0.18) * 0.05, 3),
        "watchdog": 2.5,
        "fusion:situation": 0.7,
        "fusion:rule 53": 0.7,
        "veto:situation": 0.25,
        "driver": round((50.0 - 46.8) * 0.05, 3),
    }
    assert list(got["speed_lost_kmh_s"]) == [  # most lost first, a tie by name
        "fusion:planning:junction",
        "watchdog",
        "emergency:front_distance",
        "fusion:rule 53",
        "fusion:situation",
        "veto:situation",
        "driver",
    ]
    assert "veto:safety:rule 93" not in got["speed_lost_kmh_s"]
    assert got["slowest_agent"] == {"planning": 4, "safety": 3, "idm": 1, "situation": 1}


def test_the_breakdown_is_the_same_for_the_same_ticks() -> None:
    import orjson

    assert orjson.dumps(_tally()) == orjson.dumps(_tally())


def test_the_speed_short_of_the_background_is_kept_by_reason_and_signed() -> None:
    import dataclasses

    from asildrive.episode import DecisionTally
    from asildrive.messages import ObjectClass
    from asildrive.world.base import ActorState

    def with_background(speed_mps: float, *speeds: float):
        cars = tuple(
            ActorState(f"v{i}", ObjectClass.VEHICLE, 10.0 + i, 0.0, 0.0, v, 4.5, 1.9)
            for i, v in enumerate(speeds)
        )
        return dataclasses.replace(_obs(speed_mps), actors=cars)

    tally = DecisionTally()
    held = _decision(
        "emergency", emergency=("red light 3.0 m ahead, inside stopping distance 9.4 m",)
    )
    tally.add(with_background(0.0, 8.0, 2.0), held)  # standing, the background at 5 m/s
    tally.add(with_background(6.0, 4.0), _decision("driver"))  # faster than the background
    tally.add(_obs(1.0), _decision("driver"))  # no background: not counted
    got = tally.summary()
    assert got["background_kmh_s"] == round((18.0 + 14.4) * 0.05, 3)
    assert got["short_of_background_kmh_s"] == {
        "emergency:red_light": round(18.0 * 0.05, 3),
        "driver": round(-7.2 * 0.05, 3),
    }


def test_an_unknown_emergency_reason_is_other() -> None:
    from asildrive.episode import DecisionTally

    tally = DecisionTally()
    tally.add(_obs(0.0), _decision("emergency", emergency=("a reason nobody wrote",)))
    tally.add(_obs(0.0), _decision("emergency"))
    assert tally.summary()["by_reason"] == {"emergency:other": 2}
    assert tally.summary()["slowest_agent"] == {}


def test_a_route_episode_has_the_breakdown_and_a_plain_one_not(world, tmp_path: Path) -> None:
    from asildrive.drivers import StackDriver
    from asildrive.episode import run_episode
    from asildrive.world.scenario import load_scenario

    def drive(folder: str, decisions: bool) -> dict:
        scenario = load_scenario("red_light_heavy_rain", 1)
        return run_episode(
            world,
            StackDriver(),
            None,
            scenario,
            1,
            out_dir=tmp_path / folder,
            steps=120,
            trace=False,
            decisions=decisions,
        ).summary

    first, again, plain = drive("a", True), drive("b", True), drive("c", False)
    assert "decisions" not in plain
    d = first["decisions"]
    assert d == again["decisions"]
    assert d["ticks"] == first["steps"] == sum(d["by_cascade"].values())
    assert sum(d["by_reason"].values()) == d["ticks"] == sum(d["slowest_agent"].values())
    assert sum(d["standing_by_reason"].values()) == d["standing_ticks"]
    assert set(d["speed_lost_kmh_s"]) <= set(d["by_reason"])
    assert set(d["short_of_background_kmh_s"]) <= set(d["by_reason"])
    assert set(d["by_cascade"]) <= {"emergency", "watchdog", "veto", "fusion"}
    assert all(not k.endswith(":other") for k in d["by_reason"]), d["by_reason"]
