"""The cell metrics on synthetic traces: time to the safe state, recovery, pass, the cause."""

from __future__ import annotations

from typing import Any

import pytest

from asildrive.evaluation.faults.metrics import (
    RECOVERY_HOLD,
    cell_metrics,
    not_normal,
    recovery_tick,
    unmet_requirements,
)


def rec(
    tick: int,
    *,
    stop: bool = False,
    target: float = 20.0,
    by: str = "fusion",
    safe: str = "normal",
    watchdog: str = "ok",
    failed: tuple[str, ...] = (),
    faults: tuple[str, ...] = (),
    emergency: tuple[str, ...] = (),
    notes: tuple[str, ...] = (),
    events: tuple[str, ...] = (),
    speed: float = 5.0,
) -> dict[str, Any]:
    return {
        "tick": tick,
        "t": tick * 0.05,
        "decision": {
            "stop": stop,
            "target_speed_kmh": 0.0 if stop else target,
            "decided_by": by,
            "safe_state": safe,
            "watchdog": watchdog,
            "failed_agents": list(failed),
            "input_problems": [],
            "emergency": list(emergency),
            "veto": None,
            "deadline_overrun": False,
        },
        "perception": {"sensors": {"faults": list(faults)}, "front_distance_m": 50.0},
        "command": {"throttle": 0.1, "brake": 0.0, "source": "pid", "notes": list(notes)},
        "events": [{"kind": k} for k in events],
        "ego": {"speed_mps": speed},
    }


def trace(n: int, **changes: Any) -> list[dict[str, Any]]:
    """``n`` normal ticks; ``changes`` maps a tick range "a:b" to the fields of those ticks."""
    out = []
    for k in range(n):
        fields: dict[str, Any] = {}
        for span, f in changes.items():
            a, b = (int(x) for x in span.strip("t").split("_"))
            if a <= k < b:
                fields.update(f)
        out.append(rec(k, **fields))
    return out


def test_a_stop_during_the_fault_is_the_safe_state_and_driving_after_it_recovery() -> None:
    records = trace(
        100,
        t10_20={"faults": ("camera_dropout",)},
        t13_30={
            "stop": True,
            "by": "emergency",
            "emergency": ("2 sensor faults > ODD allowance 1",),
        },
    )
    m = cell_metrics(records, 10, 20)
    assert m["detected_s"] == 0.0
    assert m["time_to_safe_s"] == pytest.approx(0.15)  # tick 13
    assert m["recovery_s"] == pytest.approx(0.5)  # the sensor-fault stop lasts to tick 29
    assert m["pass"] and m["cause"] is None


def test_a_stop_for_a_real_hazard_after_the_fault_is_normal_driving() -> None:
    records = trace(
        80,
        t10_11={"faults": ("lidar_dropout",)},
        t11_80={"stop": True, "by": "emergency", "emergency": ("red light 5.0 m ahead",)},
    )
    assert not not_normal(records[40])
    assert cell_metrics(records, 10, 11)["recovery_s"] == 0.0


def test_a_car_that_stops_for_ever_does_not_recover() -> None:
    records = trace(200, t50_200={"stop": True, "by": "watchdog", "watchdog": "minimal_risk"})
    m = cell_metrics(records, 50, 70)
    assert m["time_to_safe_s"] == 0.0
    assert m["recovery_s"] is None and not m["pass"]
    assert "watchdog minimal_risk" in m["cause"] and "tick 70" in m["cause"]


def test_recovery_needs_a_run_of_normal_ticks() -> None:
    records = trace(
        60,
        t0_20={"failed": ("planning",)},
        t25_26={"failed": ("planning",)},
    )
    assert recovery_tick(records, 20) == 26  # tick 20-24 normal, 25 not: the run restarts
    records = trace(20 + RECOVERY_HOLD - 1)
    assert recovery_tick(records, 20) is None  # too few ticks left


def test_recovery_later_than_2_s_fails_and_says_why() -> None:
    records = trace(200, t40_85={"safe": "degraded", "watchdog": "degraded", "target": 7.0})
    m = cell_metrics(records, 20, 40)
    assert m["recovery_s"] == pytest.approx(2.25) and not m["pass"]
    assert "watchdog degraded" in m["cause"]


def test_the_faulted_agent_marked_failed_is_its_safe_state() -> None:
    records = trace(60, t5_10={"failed": ("behavior",)})
    m = cell_metrics(records, 5, 10, agent="behavior")
    assert m["time_to_safe_s"] == 0.0 and m["detected_s"] == 0.0 and m["pass"]
    assert cell_metrics(trace(60), 5, 10)["time_to_safe_s"] is None  # absorbed: no reaction


def test_a_held_command_is_not_normal_and_the_reference_has_no_reaction_times() -> None:
    records = trace(60, t5_7={"notes": ("latency spike 100 ms: stack busy, previous ...",)})
    assert "stack busy" in not_normal(records[5])[0]
    m = cell_metrics(records, 5, 5, reference=True)
    assert m["time_to_safe_s"] is None and m["detected_s"] is None and m["pass"]


def test_a_collision_or_a_red_light_fails_the_cell_with_the_deciding_tick() -> None:
    records = trace(60, t30_31={"events": ("collision_vehicle",)}, t25_31={"stop": True})
    m = cell_metrics(records, 10, 20)
    assert m["collisions"] == 1 and not m["pass"]
    assert m["cause"].startswith("collision_vehicle at tick 30")
    assert "last decision to drive on: tick 24" in m["cause"]
    red = cell_metrics(trace(60, t40_41={"events": ("red_light",)}), 10, 20)
    assert red["red_light_violations"] == 1 and not red["pass"]


def test_an_episode_that_ends_before_the_fault_says_so() -> None:
    records = trace(30, t29_30={"events": ("off_road",)})
    m = cell_metrics(records, 50, 51)
    assert not m["pass"] and "before the fault started" in m["cause"] and "off_road" in m["cause"]


def _unmet(records: list, **kw: Any) -> list[str]:
    options = dict(
        kind="agent",
        agent="safety",
        mode="raise",
        start=5,
        end=10,
        safety_role="safety",
        step_wall_ms_max=3.0,
        tick_limit_ms=100.0,
    )
    return unmet_requirements(records, **{**options, **kw})


def test_the_faults_own_requirements() -> None:
    healthy = trace(40)
    assert _unmet(healthy) == ["the safety agent was never marked failed"]
    driving_on = trace(40, t5_10={"failed": ("safety",)})
    assert _unmet(driving_on) == ["tick 5: the Safety agent failed and the decision is not a stop"]
    handled = trace(40, t5_10={"failed": ("safety",), "stop": True, "by": "watchdog"})
    for r in handled[5:10]:
        r["decision"]["mode"] = "minimal_risk"
    assert _unmet(handled) == []
    assert _unmet(trace(40, t5_10={"failed": ("planning",)}), agent="planning") == []
    slow = _unmet(handled, mode="hang", step_wall_ms_max=10_000.0)
    assert slow == ["a tick took 10000.0 ms (limit 100 ms)"]
    corrupt = trace(40)
    assert _unmet(corrupt, kind="checkpoint") == ["no 'fallback to PID' note after the corruption"]
    noted = trace(40, t6_40={"notes": ("fallback to PID curve: policy weights not finite",)})
    assert _unmet(noted, kind="checkpoint") == []
