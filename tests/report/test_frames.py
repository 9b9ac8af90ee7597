"""Key-frame choice on synthetic ticks: events first, flicker merged, the cap."""

from __future__ import annotations

from typing import Any

from asildrive.report.frames import CLUSTER_TICKS, MAX_FRAMES, key_frames


def _ticks(n: int, **at: dict[int, Any]) -> list[dict[str, Any]]:
    ticks = []
    for i in range(n):
        decision = {
            "safe_state": at.get("state", {}).get(i, "normal"),
            "veto": at.get("veto", {}).get(i),
        }
        ticks.append(
            {
                "tick": i,
                "t": i * 0.05,
                "decision": decision,
                "events": at.get("events", {}).get(i, []),
            }
        )
    return ticks


def test_nothing_happening_gives_first_and_last_tick() -> None:
    frames = key_frames(_ticks(50))
    assert [f.index for f in frames] == [0, 49]


def test_flickering_safe_state_is_one_frame() -> None:
    state = {i: "degraded" for i in (10, 12, 14)}
    frames = key_frames(_ticks(100, state=state))
    assert [f.index for f in frames] == [10]
    assert frames[0].captions == [
        "safe state normal -> degraded (5 more change(s) until tick 15, ending normal)"
    ]


def test_a_veto_after_a_pause_is_a_new_frame() -> None:
    veto = {"agent": "safety", "asil": "D", "confidence": 0.95, "reason": "rule 1: red"}
    ticks = _ticks(100, veto={i: veto for i in (5, 6, 8, 8 + CLUSTER_TICKS + 1)})
    assert [f.index for f in key_frames(ticks)] == [5, 8 + CLUSTER_TICKS + 1]


def test_events_are_kept_first_and_the_total_is_capped() -> None:
    ev = [{"kind": "collision_vehicle", "detail": "hit", "other": "v3"}]
    state = {i: "degraded" for i in range(0, 2000, 50)}  # 40 isolated changes
    frames = key_frames(_ticks(2000, state=state, events={1999: ev}))
    assert len(frames) == MAX_FRAMES
    assert frames[-1].index == 1999
    assert frames[-1].captions == ["collision_vehicle: hit (v3)"]


def test_same_tick_captions_merge() -> None:
    ev = [{"kind": "red_light", "detail": "ran it", "other": ""}]
    frames = key_frames(_ticks(30, state=dict.fromkeys(range(7, 30), "degraded"), events={7: ev}))
    assert frames[0].index == 7
    assert frames[0].captions == ["red_light: ran it", "safe state normal -> degraded"]


def test_a_new_state_inside_a_flicker_gets_its_own_frame() -> None:
    state = {10: "degraded", 12: "degraded", 14: "safe_stop", 16: "degraded"}
    frames = key_frames(_ticks(100, state=state))
    assert [f.index for f in frames] == [10, 14]
    assert frames[1].captions[0].startswith("safe state normal -> safe_stop (3 more change(s)")
