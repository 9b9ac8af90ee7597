"""The fuzzer's oracle: events become failure keys (Leaderboard kind x template x junction),
the junction is the one the ego was at, and the driving-quality badness ranks near misses."""

from __future__ import annotations

import dataclasses

from asildrive.evaluation.fuzz.oracle import (
    TTC_CAP_S,
    FuzzMonitor,
    badness,
    failures,
    time_to_collision,
)
from asildrive.messages import IntersectionInfo, ObjectClass
from asildrive.world.base import ActorState, Event, EventKind
from support import ego_state, observation


class _Net:
    """Two roads: E0 ends at the real junction J1, E1 at a bend."""

    def is_real_junction(self, edge: str) -> bool:
        return edge == "E0"

    def junction_of(self, edge: str) -> str:
        return {"E0": "J1", "E1": "bend"}[edge]


def _obs(tick: int, road: str, distance: float, at: bool, to_junction: float, events=()):
    ego = dataclasses.replace(ego_state(speed=5.0), road_id=road, distance_m=distance)
    obs = observation(tick=tick, ego=ego)
    inter = IntersectionInfo(at_intersection=at, distance_m=to_junction)
    return dataclasses.replace(obs, intersection=inter, events=tuple(events))


def test_events_carry_the_junction_and_become_failure_keys() -> None:
    m = FuzzMonitor(_Net())
    red = Event(EventKind.RED_LIGHT, 3, "entered the junction on red")
    hit = Event(EventKind.COLLISION_CYCLIST, 9, "cyclist b1", "b1")
    lane = Event(EventKind.LANE_INVASION, 5)
    assert not m.update(_obs(1, "E0", 0.0, False, 80.0))
    assert not m.update(_obs(2, "E0", 60.0, False, 20.0))  # approaching J1
    assert not m.update(_obs(3, "E0", 80.0, True, 0.0, [red]))  # inside J1
    assert not m.update(_obs(5, "E1", 90.0, False, 70.0, [lane]))  # just left J1
    assert m.update(_obs(9, "E1", 150.0, False, 70.0, [hit]))  # a collision ends the episode
    summary = {"outcome": "collision", **m.summary()}
    assert [e["junction"] for e in summary["fuzz"]["events"]] == ["J1", "J1", "none"]
    assert failures(summary, "night_cyclist") == [
        "collisions_pedestrian__night_cyclist__none",  # the Leaderboard counts cyclists so
        "red_light__night_cyclist__J1",
    ]
    assert failures({"outcome": "blocked"}, "t") == ["vehicle_blocked__t__none"]
    assert failures({"outcome": "error"}, "t") == []


def test_ttc_and_badness() -> None:
    lead = ActorState("v1", ObjectClass.VEHICLE, 14.7, 0.0, 0.0, 0.0, 4.7, 2.0)  # 10 m gap
    beside = dataclasses.replace(lead, id="v2", y=6.0)
    ego = ego_state(speed=5.0)
    assert abs(time_to_collision(observation((lead, beside), ego=ego)) - 2.0) < 1e-9
    assert time_to_collision(observation((beside,), ego=ego)) == TTC_CAP_S
    calm = {"outcome": "timeout", "fuzz": {"min_ttc_s": 10.0, "hard_brake_ticks": 0}}
    close = {"outcome": "timeout", "fuzz": {"min_ttc_s": 1.0, "hard_brake_ticks": 5}}
    wide = {**close, "fuzz": {**close["fuzz"], "max_lane_error_m": 2.0}}
    assert badness(calm) == 0.0 < badness(close) < badness(wide) <= 3.0
