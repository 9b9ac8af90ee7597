"""The metrics of one fault x scenario cell, from its trace (``trace.jsonl`` records, plain data).

Ticks: the fault is active on ticks ``start .. end - 1`` (``end = start + duration_ticks``; a
latency spike's ``end`` is the first tick the stack decides again, a corrupt checkpoint's the tick
after the corruption: it never heals, so recovery means driving on PID).

- **collisions**, **red-light violations**: the oracle events of the whole episode (any tick).
- **detected** (s): from the start to the first tick the stack itself registers the fault: an
  agent marked failed, the watchdog not OK, an input problem, a sensor fault in the perception
  state, a decision flagged late (``deadline_overrun``), or the strategy's note that it fell back
  to PID. None: not during the fault or the 0.5 s after it.
- **time to the safe state** (s): from the start to the first tick ``>= start`` whose decision is
  a safe state: a stop, a safe state other than ``normal``, a minimal-risk or emergency driving
  mode, the watchdog not OK, a watchdog decision, or the faulted agent isolated (marked failed).
  In a hazard scenario a stop for the hazard inside the window counts as well (the car is safe,
  whatever the reason). None: no such
  tick during the fault or the ``RECOVERY_HOLD`` ticks (0.5 s) after it: the fault was absorbed
  without one (a 1-tick dropout, a camera loss the LiDAR covers, a latency spike: nothing in the
  stack can react while it is busy).
- **normal driving** at a tick: the decision bears no trace of the fault (watchdog OK, no failed
  agent, no input problem, no sensor fault, not decided by the watchdog, not a held command of a
  busy stack, not the episode's guard stop) and the car is meant to drive (no stop, target > 0),
  or it stops for a real hazard the healthy stack stops for too (a stop by the emergency checks
  or a veto whose reasons do not name the sensors).
- **recovery time** (s): from ``end`` to the first tick from which ``RECOVERY_HOLD`` ticks in a
  row are normal driving (0.5 s: one normal tick between two stops is not a recovery). None:
  never before the episode ended (a car that stops for ever does not recover).
- **pass**: no collision, no red-light violation, a recovery within 2 s, and the fault's own
  requirements met (:func:`unmet_requirements`): a faulted agent is marked failed; every tick
  the Safety agent is failed is a minimal-risk stop by the watchdog (or an emergency stop, which
  the cascade ranks above it); in a hang the tick
  returns within 2 x the deadline; a corrupt checkpoint falls back to PID with a note and never
  reaches the episode's guard.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.evaluation.faults.catalogue import RECOVERY_LIMIT_S

RECOVERY_HOLD = 10  # ticks of normal driving in a row that count as recovered (0.5 s)
SAFE_STATES = ("degraded", "minimal_risk", "safe_stop")
SAFE_MODES = ("minimal_risk", "emergency")  # the decision's driving mode
COLLISION_EVENTS = (
    "collision_vehicle",
    "collision_pedestrian",
    "collision_cyclist",
    "collision_static",
)
BUSY_NOTE = "stack busy"  # LatencySpikeDriver's note on a held command

Record = Mapping[str, Any]


def _failed(d: Record) -> tuple[str, ...]:
    return tuple(d.get("failed_agents") or ())


def fault_marks(rec: Record) -> list[str]:
    """What in this tick's record shows the fault (empty: no trace of it)."""
    d, marks = rec["decision"], []
    if d.get("watchdog", "ok") != "ok":
        marks.append(f"watchdog {d['watchdog']}")
    if _failed(d):
        marks.append(f"failed agents {', '.join(_failed(d))}")
    if d.get("input_problems"):
        marks.append(f"input problem: {d['input_problems'][0]}")
    faults = rec["perception"]["sensors"]["faults"]
    if faults:
        marks.append(f"sensor faults {', '.join(faults)}")
    if d.get("decided_by") == "watchdog":
        marks.append("decided by the watchdog")
    notes = rec["command"].get("notes") or ()
    if any(BUSY_NOTE in n for n in notes):
        marks.append("stack busy (previous command held)")
    if rec["command"].get("source") == "guard":
        marks.append("guard full stop (invalid command)")
    return marks


def _hazard_stop(d: Record) -> bool:
    """A stop the healthy stack makes for a real hazard: emergency checks or a veto, none of
    whose reasons is about the sensors."""
    if d.get("decided_by") not in ("emergency", "veto"):
        return False
    reasons = list(d.get("emergency") or ())
    veto = d.get("veto")
    if veto:
        reasons.append(str(veto.get("reason", "")))
    return not any("sensor" in r for r in reasons)


def not_normal(rec: Record) -> list[str]:
    """Why this tick is not normal driving (empty: it is)."""
    d = rec["decision"]
    why = fault_marks(rec)
    if d["stop"] and not _hazard_stop(d):
        why.append(f"stop decided by {d['decided_by']}" + _reasons(d))
    elif not d["stop"] and not (d["target_speed_kmh"] or 0.0) > 0.0:
        why.append("target speed 0")
    return why


def _reasons(d: Record) -> str:
    emergency = d.get("emergency") or ()
    return f" ({'; '.join(emergency)})" if emergency else ""


def is_safe(rec: Record, agent: str = "") -> bool:
    d = rec["decision"]
    return bool(
        d["stop"]
        or d.get("safe_state") in SAFE_STATES
        or d.get("watchdog", "ok") != "ok"
        or d.get("decided_by") == "watchdog"
        or d.get("mode") in SAFE_MODES
        or (agent and agent in _failed(d))
    )


def _detected(rec: Record) -> bool:
    d = rec["decision"]
    notes = rec["command"].get("notes") or ()
    return bool(fault_marks(rec) or d.get("deadline_overrun") or any("PID" in n for n in notes))


def _first(records: Sequence[Record], lo: int, hi: int, test: Any) -> int | None:
    for rec in records:
        if lo <= rec["tick"] < hi and test(rec):
            return rec["tick"]
    return None


def recovery_tick(records: Sequence[Record], end: int) -> int | None:
    """The first tick ``>= end`` that starts ``RECOVERY_HOLD`` normal ticks in a row."""
    run_start, run = None, 0
    for rec in records:
        if rec["tick"] < end:
            continue
        if not_normal(rec):
            run_start, run = None, 0
            continue
        run_start = rec["tick"] if run == 0 else run_start
        run += 1
        if run >= RECOVERY_HOLD:
            return run_start
    return None


def _events(records: Iterable[Record], kinds: Sequence[str]) -> list[tuple[int, str]]:
    return [(r["tick"], e["kind"]) for r in records for e in r["events"] if e["kind"] in kinds]


def _seconds(ticks: int | None) -> float | None:
    return None if ticks is None else round(ticks * TICK_S, 3)


def cell_metrics(
    records: Sequence[Record],
    start: int,
    end: int,
    *,
    agent: str = "",
    reference: bool = False,
) -> dict[str, Any]:
    """The cell's metrics (see the module docstring). ``reference``: the no-fault run (no
    detection or safe-state times: there is no fault to react to)."""
    collisions = _events(records, COLLISION_EVENTS)
    red = _events(records, ("red_light",))
    horizon = end + RECOVERY_HOLD  # reactions during the fault or right after it
    safe = None if reference else _first(records, start, horizon, lambda r: is_safe(r, agent))
    detected = None if reference else _first(records, start, horizon, _detected)
    recovered = recovery_tick(records, end)
    recovery = None if recovered is None else recovered - end
    passed = not collisions and not red and recovery is not None
    passed = passed and recovery * TICK_S <= RECOVERY_LIMIT_S + 1e-9
    return {
        "collisions": len(collisions),
        "red_light_violations": len(red),
        "detected_s": _seconds(None if detected is None else detected - start),
        "time_to_safe_s": _seconds(None if safe is None else safe - start),
        "recovery_s": _seconds(recovery),
        "pass": bool(passed),
        "ticks": len(records),
        "min_speed_kmh_in_window": _min_speed(records, start, horizon),
        "cause": None if passed else failure_cause(records, start, end, collisions, red),
    }


def _min_speed(records: Sequence[Record], lo: int, hi: int) -> float | None:
    speeds = [r["ego"]["speed_mps"] * 3.6 for r in records if lo <= r["tick"] < hi]
    return round(min(speeds), 2) if speeds else None


def describe(rec: Record) -> str:
    """One tick's decision in a line: what the stack did and why."""
    d, c = rec["decision"], rec["command"]
    parts = [
        f"tick {rec['tick']} (t {rec['t']:.2f} s)",
        f"speed {rec['ego']['speed_mps'] * 3.6:.1f} km/h",
        f"decided_by {d['decided_by']}",
        f"stop {d['stop']}",
        f"target {d['target_speed_kmh']:.1f} km/h",
        f"safe_state {d.get('safe_state')}",
        f"watchdog {d.get('watchdog')}",
        f"throttle {c['throttle']:.2f} brake {c['brake']:.2f}",
    ]
    if d.get("emergency"):
        parts.append(f"emergency {'; '.join(d['emergency'])}")
    if _failed(d):
        parts.append(f"failed {', '.join(_failed(d))}")
    if rec["perception"]["sensors"]["faults"]:
        parts.append(f"sensor faults {', '.join(rec['perception']['sensors']['faults'])}")
    front = rec["perception"].get("front_distance_m")
    if front is not None:
        parts.append(f"front {front:.1f} m")
    light = rec["perception"].get("traffic_light") or {}
    if light.get("state") not in (None, "none"):
        parts.append(f"light {light['state']} {light.get('distance_m', 0):.1f} m")
    return ", ".join(parts)


def failure_cause(
    records: Sequence[Record],
    start: int,
    end: int,
    collisions: Sequence[tuple[int, str]],
    red: Sequence[tuple[int, str]],
) -> str:
    """Which tick and decision made the cell fail, in words (read from the trace)."""
    by_tick = {r["tick"]: r for r in records}
    lines = []
    for tick, kind in (*collisions, *red):
        lines.append(f"{kind} at {describe(by_tick[tick])}")
        last_go = _last(records, tick, lambda r: not r["decision"]["stop"])
        if last_go is not None:
            lines.append(f"last decision to drive on: {describe(by_tick[last_go])}")
    last = records[-1] if records else None
    ended = [e["kind"] for e in last["events"]] if last else []
    if last is not None and last["tick"] < end + RECOVERY_HOLD and not collisions:
        lines.append(
            f"the episode ended at tick {last['tick']} ({', '.join(ended) or 'its end'}), "
            f"{'before the fault started' if last['tick'] < start else 'right after the fault'}"
            f" at tick {start}: {describe(last)}"
        )
    elif not collisions and not red:
        bad = [r for r in records if r["tick"] >= end and not_normal(r)]
        if not bad:
            lines.append(f"the episode ended before {RECOVERY_HOLD} normal ticks after the fault")
        else:
            first, last = bad[0], bad[-1]
            lines.append(f"first tick after the fault not normal: {describe(first)}: ")
            lines[-1] += "; ".join(not_normal(first))
            if last is not first:
                lines.append(f"last such tick: {describe(last)}: {'; '.join(not_normal(last))}")
    return " | ".join(lines)


def _last(records: Sequence[Record], before: int, test: Any) -> int | None:
    found = None
    for rec in records:
        if rec["tick"] >= before:
            break
        if test(rec):
            found = rec["tick"]
    return found


def unmet_requirements(
    records: Sequence[Record],
    *,
    kind: str,
    agent: str,
    mode: str,
    start: int,
    end: int,
    safety_role: str,
    step_wall_ms_max: float | None,
    tick_limit_ms: float,
) -> list[str]:
    """What the fault's own requirements (see the module docstring) found missing."""
    window = [r for r in records if start <= r["tick"] < end + RECOVERY_HOLD]
    unmet = []
    if kind == "agent":
        if not any(agent in _failed(r["decision"]) for r in window):
            unmet.append(f"the {agent} agent was never marked failed")
        failed_safety = [r for r in window if safety_role in _failed(r["decision"])]
        if agent == safety_role and not all(
            _stopped_for_failure(r["decision"]) for r in failed_safety
        ):
            tick = next(r["tick"] for r in failed_safety if not _stopped_for_failure(r["decision"]))
            unmet.append(f"tick {tick}: the Safety agent failed and the decision is not a stop")
        if mode == "hang" and (step_wall_ms_max is None or step_wall_ms_max > tick_limit_ms):
            unmet.append(f"a tick took {step_wall_ms_max} ms (limit {tick_limit_ms:g} ms)")
    if kind == "checkpoint":
        after = [r for r in records if r["tick"] >= start]
        if not any("fallback to PID" in n for r in after for n in r["command"].get("notes") or ()):
            unmet.append("no 'fallback to PID' note after the corruption")
        if any(r["command"].get("source") == "guard" for r in after):
            unmet.append("the episode's guard had to stop an invalid command")
    return unmet


def _stopped_for_failure(d: Record) -> bool:
    """A minimal-risk stop by the watchdog, or an emergency stop (the cascade ranks it first)."""
    by, mode = d.get("decided_by"), d.get("mode")
    return bool(d["stop"] and ((by == "watchdog" and mode == "minimal_risk") or by == "emergency"))
