"""Executable rule actions: what a triggered rule asks the Safety agent to do.

Only actions the simulator can carry out exist here. Rules the LLM proposed with actions such as
the horn or flashing lights are rejected by the checker (paper, section 4.2: "Rules involving
actions that were not supported or observable in the simulator ... were excluded").

Every action turns the facts of a tick into an :class:`Effect`: a target speed (km/h), whether
to stop (and whether as an emergency), a lateral offset (m, > 0 left) and a driving mode.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.frozen import frozen
from asildrive.knowledge.fields import FIELDS, NUMBER
from asildrive.knowledge.following import time_gap_speed_kmh
from asildrive.messages import DrivingMode

UNKNOWN_GAP_FACTOR = 0.5  # time-gap action with an unknown gap: half the limit
STOP_BELOW_KMH = 1.0  # a graded stop whose profile speed falls below this is a stop


@frozen
class Effect:
    target_speed_kmh: float
    stop: bool = False
    emergency: bool = False
    offset_m: float = 0.0
    mode: DrivingMode = DrivingMode.CAUTIOUS


@dataclasses.dataclass(frozen=True, slots=True)
class ActionSpec:
    """Parameters an action type takes: name -> default (``None`` = required)."""

    params: Mapping[str, Any]
    mode: DrivingMode
    is_stop: bool = False
    doc: str = ""


NO_CAP_KMH = 1000.0  # an approach's default cap: none

ACTIONS: dict[str, ActionSpec] = {
    "emergency_stop": ActionSpec({}, DrivingMode.EMERGENCY, True, "brake at full force now"),
    "stop": ActionSpec({}, DrivingMode.DEFENSIVE, True, "controlled stop"),
    "stop_before": ActionSpec(
        {"distance": None, "margin_m": 2.0, "decel_mps2": 2.5},
        DrivingMode.DEFENSIVE,
        True,
        "graded stop: speed profile sqrt(2 a (d - margin)) reaching 0 before the line",
    ),
    "approach": ActionSpec(
        {"distance": None, "factor": None, "decel_mps2": 2.0, "cap_kmh": NO_CAP_KMH},
        DrivingMode.CAUTIOUS,
        False,
        "reach min(factor x limit, cap_kmh) at the point: speed profile sqrt(v^2 + 2 a d), "
        "never a stop",
    ),
    "speed_factor": ActionSpec(
        {"factor": None}, DrivingMode.CAUTIOUS, False, "target = factor x speed limit"
    ),
    "speed_cap": ActionSpec({"kmh": None}, DrivingMode.CAUTIOUS, False, "target <= kmh"),
    "time_gap": ActionSpec(
        {"time_gap_s": None, "standstill_m": 4.0},
        DrivingMode.DEFENSIVE,
        False,
        "increase the following gap: constant time-gap law on the lead distance",
    ),
    "yield": ActionSpec(
        {"speed_kmh": 10.0}, DrivingMode.DEFENSIVE, False, "give way: creep at speed_kmh"
    ),
    "lateral_offset": ActionSpec(
        {"offset_m": None, "factor": 1.0},
        DrivingMode.CAUTIOUS,
        False,
        "keep clear laterally, optionally slower",
    ),
}

UNSUPPORTED_ACTIONS = frozenset(
    {
        "horn",
        "honk",
        "sound_horn",
        "flash_lights",
        "flash_headlights",
        "headlights",
        "high_beams",
        "hazard_lights",
        "turn_signal",
        "indicator",
        "wipers",
        "wave",
        "eye_contact",
    }
)

ParamCheck = Callable[[str, Any], str | None]


def _positive(name: str, value: Any) -> str | None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return None if ok and value > 0 else f"'{name}' must be a positive number"


def _factor(name: str, value: Any) -> str | None:
    problem = _positive(name, value)
    return problem or (None if value <= 1.0 else f"'{name}' must be in (0, 1]")


def _distance_field(name: str, value: Any) -> str | None:
    field = FIELDS.get(value) if isinstance(value, str) else None
    if field is None or field.kind != NUMBER or field.unit != "m":
        return f"'{name}' must name a distance field (m), got {value!r}"
    return None


def _offset(name: str, value: Any) -> str | None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return None if ok and abs(value) <= 1.5 else f"'{name}' must be a number in [-1.5, 1.5] m"


_CHECKS: dict[str, ParamCheck] = {
    "distance": _distance_field,
    "factor": _factor,
    "offset_m": _offset,
}


@dataclasses.dataclass(frozen=True, slots=True)
class Action:
    type: str
    params: Mapping[str, Any]
    mode: DrivingMode

    @property
    def is_stop(self) -> bool:
        return ACTIONS[self.type].is_stop

    def fields(self) -> set[str]:
        """Registry fields this action reads."""
        names = {"speed_limit_kmh"}
        if self.type == "time_gap":
            names.add("lead_distance_m")
        if self.type in ("stop_before", "approach"):
            names.add(self.params["distance"])
        return names

    def canonical(self) -> str:
        return f"{self.type}{sorted(self.params.items())}{self.mode.value}"


def parse_action(raw: Any) -> tuple[Action | None, list[str]]:
    """An :class:`Action` from YAML (``{type: ..., param: ...}`` or a bare type name)."""
    if isinstance(raw, str):
        raw = {"type": raw}
    if not isinstance(raw, Mapping) or not isinstance(raw.get("type"), str):
        return None, ["action must be a mapping with a 'type'"]
    kind = raw["type"]
    if kind in UNSUPPORTED_ACTIONS:
        return None, [
            f"unsupported action {kind!r}: not executable in the simulator "
            f"(supported: {', '.join(ACTIONS)})"
        ]
    spec = ACTIONS.get(kind)
    if spec is None:
        return None, [f"unknown action type {kind!r} (supported: {', '.join(ACTIONS)})"]
    params, problems = _params(kind, spec, raw)
    mode = _mode(raw.get("mode"), spec.mode, problems)
    return (Action(kind, params, mode) if not problems else None), problems


def _params(kind: str, spec: ActionSpec, raw: Mapping[str, Any]) -> tuple[dict, list[str]]:
    problems = [
        f"action {kind!r} has no parameter {k!r} (takes: {', '.join(spec.params) or '-'})"
        for k in raw
        if k not in spec.params and k not in ("type", "mode")
    ]
    params: dict[str, Any] = {}
    for name, default in spec.params.items():
        value = raw.get(name, default)
        if value is None:
            problems.append(f"action {kind!r} needs {name!r}")
            continue
        problem = _CHECKS.get(name, _positive)(name, value)
        if problem:
            problems.append(problem)
        params[name] = value
    return params, problems


def _mode(raw: Any, default: DrivingMode, problems: list[str]) -> DrivingMode:
    if raw is None:
        return default
    for mode in DrivingMode:
        if mode.value == raw:
            return mode
    problems.append(
        f"unknown mode {raw!r} (choose from: {', '.join(m.value for m in DrivingMode)})"
    )
    return default


EffectFn = Callable[[Sequence[Any]], Effect]


def compile_action(action: Action, index: Mapping[str, int]) -> EffectFn:
    """A callable ``facts -> Effect`` for ``action``; unknown inputs resolve conservatively."""
    limit_slot = index["speed_limit_kmh"]
    p, mode = action.params, action.mode

    def limit(facts: Sequence[Any]) -> float:
        value = facts[limit_slot]
        return UNKNOWN_SPEED_LIMIT_KMH if value is None or not math.isfinite(value) else value

    if action.type == "emergency_stop":
        effect = Effect(0.0, stop=True, emergency=True, mode=mode)
        return lambda _facts: effect
    if action.type == "stop":
        effect = Effect(0.0, stop=True, mode=mode)
        return lambda _facts: effect
    if action.type == "stop_before":
        return _stop_before(index[p["distance"]], p["margin_m"], p["decel_mps2"], mode)
    if action.type == "approach":
        return _approach(
            index[p["distance"]], p["factor"], p["decel_mps2"], mode, limit, p["cap_kmh"]
        )
    if action.type == "time_gap":
        return _time_gap(index["lead_distance_m"], p["time_gap_s"], p["standstill_m"], mode, limit)
    if action.type == "speed_cap":
        return lambda facts: Effect(min(p["kmh"], limit(facts)), mode=mode)
    if action.type == "yield":
        return lambda facts: Effect(min(p["speed_kmh"], limit(facts)), mode=mode)
    if action.type == "lateral_offset":
        return lambda facts: Effect(p["factor"] * limit(facts), offset_m=p["offset_m"], mode=mode)
    return lambda facts: Effect(p["factor"] * limit(facts), mode=mode)  # speed_factor


def _stop_before(slot: int, margin_m: float, decel: float, mode: DrivingMode) -> EffectFn:
    stop = Effect(0.0, stop=True, mode=mode)

    def effect(facts: Sequence[Any]) -> Effect:
        distance = facts[slot]
        if distance is None:
            return stop  # unknown distance to the line: stop now
        room = max(distance - margin_m, 0.0)
        speed_kmh = math.sqrt(2.0 * decel * room) * 3.6 if room < math.inf else math.inf
        return stop if speed_kmh < STOP_BELOW_KMH else Effect(speed_kmh, mode=mode)

    return effect


def _approach(
    slot: int,
    factor: float,
    decel: float,
    mode: DrivingMode,
    limit: Callable[[Sequence[Any]], float],
    cap_kmh: float = NO_CAP_KMH,
) -> EffectFn:
    """At most ``factor`` x the limit (and ``cap_kmh``) at the point ``slot`` names, and on the
    way there no faster than a ``decel`` braking can bring down to it (an unknown distance: at
    the point)."""

    def effect(facts: Sequence[Any]) -> Effect:
        at_point = min(factor * limit(facts), cap_kmh) / 3.6
        distance = facts[slot]
        room = 0.0 if distance is None else max(distance, 0.0)
        speed_kmh = math.sqrt(at_point * at_point + 2.0 * decel * room) * 3.6
        return Effect(min(speed_kmh, limit(facts)), mode=mode)

    return effect


def _time_gap(
    slot: int,
    gap_s: float,
    standstill_m: float,
    mode: DrivingMode,
    limit: Callable[[Sequence[Any]], float],
) -> EffectFn:
    def effect(facts: Sequence[Any]) -> Effect:
        gap = facts[slot]
        if gap is None:
            return Effect(UNKNOWN_GAP_FACTOR * limit(facts), mode=mode)
        if gap == math.inf:
            return Effect(limit(facts), mode=mode)
        return Effect(min(time_gap_speed_kmh(gap, standstill_m, gap_s), limit(facts)), mode=mode)

    return effect
