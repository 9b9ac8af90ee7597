"""Input checks: is a PerceptionState finite, in range and fresh? And a clean copy when it is not.

A bad value (non-finite, out of range, not a number) is read at its worst for the decision it
feeds (docs/safety.md): an unknown distance is 0 m, an unknown weather value 100, an unknown
visibility 0 m, an unknown lane confidence 0, an unknown limit at most the unknown-limit default;
only the values a controller needs to stay continuous (the ego speed, the lane geometry, the
time) take the last valid state's value. An object with a bad number is kept with that number at
its worst (an unknown distance 0 m, an unknown bearing dead ahead and in the ego lane, an
unknown closing speed the fastest approach), so the rules and the emergency checks still see it.
The problems are reported to the watchdog and the trace. The check is a flat list of attribute
getters; the all-clear case runs as one function generated from that list, every tick.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from operator import attrgetter

from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.messages import DetectedObject, LaneRelation, PerceptionState
from asildrive.serialization import short_repr


def _last(last: float) -> float:
    return last  # the last valid state's value


def _limit(last: float) -> float:
    return min(last, UNKNOWN_SPEED_LIMIT_KMH)


Worst = float | Callable[[float], float]

# (dotted path, low, high, worst) for every number of a PerceptionState; ``worst`` replaces a
# bad value: a number, or a function of the last valid value
RANGES: tuple[tuple[str, float, float, Worst], ...] = (
    ("timestamp_s", 0.0, 1e9, _last),
    ("ego_speed_kmh", 0.0, 400.0, _last),  # control withholds throttle while it is unknown
    ("front_distance_m", 0.0, 1e4, 0.0),
    ("front_left_distance_m", 0.0, 1e4, 0.0),
    ("front_right_distance_m", 0.0, 1e4, 0.0),
    ("lane.center_offset_m", -20.0, 20.0, _last),
    ("lane.curvature_1pm", -1.0, 1.0, _last),
    ("lane.heading_error_rad", -math.pi, math.pi, _last),
    ("lane.lane_width_m", 0.5, 10.0, _last),
    ("lane.confidence", 0.0, 1.0, 0.0),
    ("intersection.distance_m", 0.0, 1e4, 0.0),
    ("intersection.crosswalk_distance_m", 0.0, 1e4, 0.0),
    ("traffic_light.distance_m", 0.0, 1e4, 0.0),
    ("environment.precipitation", 0.0, 100.0, 100.0),
    ("environment.fog_density", 0.0, 100.0, 100.0),
    ("environment.fog_distance_m", 0.0, 1e6, 0.0),  # the fog at the car
    ("environment.wetness", 0.0, 100.0, 100.0),
    ("environment.cloudiness", 0.0, 100.0, 100.0),
    ("environment.sun_altitude_deg", -90.0, 90.0, -90.0),  # night
    ("visibility.range_m", 0.0, 1e5, 0.0),
    ("road.speed_limit_kmh", 0.0, 300.0, _limit),
    ("road.traffic_density", 0.0, 1.0, 1.0),
    ("sensors.perception_limitation", 0.0, 1.0, 1.0),
)
# (name, low, high, worst) for every number of a DetectedObject
OBJECT_RANGES: tuple[tuple[str, float, float, float], ...] = (
    ("confidence", 0.0, 1.0, 1.0),  # certainly there
    ("distance_m", 0.0, 1e4, 0.0),  # at the bumper
    ("closing_speed_mps", -200.0, 200.0, 200.0),  # approaching as fast as anything can
    ("bearing_deg", -180.0, 180.0, 0.0),  # dead ahead (and in the ego lane, see below)
    ("speed_mps", 0.0, 200.0, 0.0),  # standing in the way
)
# numbers an object may leave unknown (None); when given they must be in range, a bad one
# becomes None (unknown)
OPTIONAL_OBJECT_RANGES: tuple[tuple[str, float, float], ...] = (("heading_deg", -180.0, 180.0),)

_CHECKS: tuple[tuple[str, Callable, float, float, Worst], ...] = tuple(
    (path, attrgetter(path), lo, hi, worst) for path, lo, hi, worst in RANGES
)


def _bad(value: object, lo: float, hi: float) -> bool:
    try:
        return not lo <= value <= hi  # False for NaN, so NaN is bad
    except TypeError:
        return True


def _bad_object(obj: DetectedObject) -> str | None:
    for name, lo, hi, _ in OBJECT_RANGES:
        if _bad(getattr(obj, name), lo, hi):
            return name
    for name, lo, hi in OPTIONAL_OBJECT_RANGES:
        value = getattr(obj, name)
        if value is not None and _bad(value, lo, hi):
            return name
    return None


def _compile_in_range() -> Callable[[PerceptionState], bool]:
    """One generated function: every number of the state, its objects and its exits in range
    (the common case, checked once a tick without building the report). Paths and bounds come
    from the tables above only."""
    bounds: dict[str, float] = {}

    def bound(value: float) -> str:
        name = f"_b{len(bounds)}"
        bounds[name] = value
        return name

    state_terms = [f"{bound(lo)} <= s.{path} <= {bound(hi)}" for path, lo, hi, _ in RANGES]
    object_terms = [f"{bound(lo)} <= o.{name} <= {bound(hi)}" for name, lo, hi, _ in OBJECT_RANGES]
    object_terms += [
        f"(o.{name} is None or {bound(lo)} <= o.{name} <= {bound(hi)})"
        for name, lo, hi in OPTIONAL_OBJECT_RANGES
    ]
    source = (
        "def in_range(s):\n"
        f"    if not ({' and '.join(state_terms)}):\n        return False\n"
        "    for o in s.objects:\n"
        f"        if not ({' and '.join(object_terms)}):\n            return False\n"
        "    for e in s.intersection.exits:\n"
        f"        if not ({bound(0.0)} <= e.free_length_m <= {bound(1e7)}):\n"
        "            return False\n"
        "    return True\n"
    )
    namespace: dict = {"__builtins__": {}, **bounds}  # "is None" needs no builtins
    exec(compile(source, "<validation>", "exec"), namespace)  # tables only, no input text
    return namespace["in_range"]


_in_range = _compile_in_range()


def problems_of(state: PerceptionState) -> list[str]:
    """Every out-of-range or non-finite number of ``state``, as ``path=value`` strings."""
    try:
        if _in_range(state):
            return []
    except TypeError:
        pass  # a value that does not compare (None, a string): the report below names it
    problems = [
        f"{path}={_short(get(state))}"
        for path, get, lo, hi, _ in _CHECKS
        if _bad(get(state), lo, hi)
    ]
    for i, obj in enumerate(state.objects):
        name = _bad_object(obj)
        if name is not None:
            problems.append(f"objects[{i}].{name}={_short(getattr(obj, name))}")
    problems += [
        f"intersection.exits[{i}].free_length_m={_short(e.free_length_m)}"
        for i, e in enumerate(state.intersection.exits)
        if _bad(e.free_length_m, 0.0, 1e7)
    ]
    return problems


def _short(value: object) -> str:
    return short_repr(value, 40)


def sanitize(
    state: PerceptionState, fallback: PerceptionState | None
) -> tuple[PerceptionState, list[str]]:
    """``(state, [])`` when valid, else a copy with every bad value read at its worst (see the
    tables above; ``fallback`` is the last valid state, for the values that take it)."""
    problems = problems_of(state)
    if not problems:
        return state, problems
    source = fallback or PerceptionState()
    clean = state
    for path, get, lo, hi, worst in _CHECKS:
        if _bad(get(clean), lo, hi):
            value = worst(get(source)) if callable(worst) else worst
            clean = _replace_path(clean, path, value)
    objects = tuple(o if _bad_object(o) is None else worst_object(o) for o in clean.objects)
    exits = tuple(e for e in clean.intersection.exits if not _bad(e.free_length_m, 0.0, 1e7))
    intersection = dataclasses.replace(clean.intersection, exits=exits)
    return dataclasses.replace(clean, objects=objects, intersection=intersection), problems


def worst_object(obj: DetectedObject) -> DetectedObject:
    """``obj`` with each bad number at its worst; an unknown bearing also puts it in the ego
    lane (it may be anywhere, the path included)."""
    changes: dict[str, object] = {
        name: worst for name, lo, hi, worst in OBJECT_RANGES if _bad(getattr(obj, name), lo, hi)
    }
    for name, lo, hi in OPTIONAL_OBJECT_RANGES:
        value = getattr(obj, name)
        if value is not None and _bad(value, lo, hi):
            changes[name] = None
    if "bearing_deg" in changes:
        changes["lane"] = LaneRelation.EGO_LANE
    return dataclasses.replace(obj, **changes)


def _replace_path(state: object, path: str, value: object) -> object:
    head, _, rest = path.partition(".")
    if not rest:
        return dataclasses.replace(state, **{head: value})
    return dataclasses.replace(state, **{head: _replace_path(getattr(state, head), rest, value)})
