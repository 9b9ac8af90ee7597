"""Input checks: is a PerceptionState finite, in range and fresh? And a clean copy when it is not.

A bad value is replaced by the last valid state's value (or the default state's), so the agents'
arithmetic always runs on finite numbers; the problems are reported to the watchdog and the
trace. Objects with a bad number are dropped. The check is a flat list of attribute getters;
the all-clear case runs as one function generated from that list, every tick.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from operator import attrgetter

from asildrive.messages import DetectedObject, PerceptionState

# (dotted path, low, high) for every number of a PerceptionState
RANGES: tuple[tuple[str, float, float], ...] = (
    ("timestamp_s", 0.0, 1e9),
    ("ego_speed_kmh", 0.0, 400.0),
    ("front_distance_m", 0.0, 1e4),
    ("front_left_distance_m", 0.0, 1e4),
    ("front_right_distance_m", 0.0, 1e4),
    ("lane.center_offset_m", -20.0, 20.0),
    ("lane.curvature_1pm", -1.0, 1.0),
    ("lane.heading_error_rad", -math.pi, math.pi),
    ("lane.lane_width_m", 0.5, 10.0),
    ("lane.confidence", 0.0, 1.0),
    ("intersection.distance_m", 0.0, 1e4),
    ("intersection.crosswalk_distance_m", 0.0, 1e4),
    ("traffic_light.distance_m", 0.0, 1e4),
    ("environment.precipitation", 0.0, 100.0),
    ("environment.fog_density", 0.0, 100.0),
    ("environment.wetness", 0.0, 100.0),
    ("environment.cloudiness", 0.0, 100.0),
    ("environment.sun_altitude_deg", -90.0, 90.0),
    ("visibility.range_m", 0.0, 1e5),
    ("road.speed_limit_kmh", 0.0, 300.0),
    ("road.traffic_density", 0.0, 1.0),
    ("sensors.perception_limitation", 0.0, 1.0),
)
OBJECT_RANGES: tuple[tuple[str, float, float], ...] = (
    ("confidence", 0.0, 1.0),
    ("distance_m", 0.0, 1e4),
    ("closing_speed_mps", -200.0, 200.0),
    ("bearing_deg", -180.0, 180.0),
    ("speed_mps", 0.0, 200.0),
)
# numbers an object may leave unknown (None); when given they must be in range
OPTIONAL_OBJECT_RANGES: tuple[tuple[str, float, float], ...] = (("heading_deg", -180.0, 180.0),)

_CHECKS: tuple[tuple[str, Callable, float, float], ...] = tuple(
    (path, attrgetter(path), lo, hi) for path, lo, hi in RANGES
)


def _bad(value: object, lo: float, hi: float) -> bool:
    try:
        return not lo <= value <= hi  # False for NaN, so NaN is bad
    except TypeError:
        return True


def _bad_object(obj: DetectedObject) -> str | None:
    for name, lo, hi in OBJECT_RANGES:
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

    state_terms = [f"{bound(lo)} <= s.{path} <= {bound(hi)}" for path, lo, hi in RANGES]
    object_terms = [f"{bound(lo)} <= o.{name} <= {bound(hi)}" for name, lo, hi in OBJECT_RANGES]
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
        f"{path}={get(state)!r}" for path, get, lo, hi in _CHECKS if _bad(get(state), lo, hi)
    ]
    for i, obj in enumerate(state.objects):
        name = _bad_object(obj)
        if name is not None:
            problems.append(f"objects[{i}].{name}={getattr(obj, name)!r}")
    problems += [
        f"intersection.exits[{i}].free_length_m={e.free_length_m!r}"
        for i, e in enumerate(state.intersection.exits)
        if _bad(e.free_length_m, 0.0, 1e7)
    ]
    return problems


def sanitize(
    state: PerceptionState, fallback: PerceptionState | None
) -> tuple[PerceptionState, list[str]]:
    """``(state, [])`` when valid, else a copy with bad values taken from ``fallback``."""
    problems = problems_of(state)
    if not problems:
        return state, problems
    source = fallback or PerceptionState()
    clean = state
    for path, get, lo, hi in _CHECKS:
        if _bad(get(clean), lo, hi):
            clean = _replace_path(clean, path, get(source))
    objects = tuple(o for o in clean.objects if _bad_object(o) is None)
    exits = tuple(e for e in clean.intersection.exits if not _bad(e.free_length_m, 0.0, 1e7))
    intersection = dataclasses.replace(clean.intersection, exits=exits)
    return dataclasses.replace(clean, objects=objects, intersection=intersection), problems


def _replace_path(state: object, path: str, value: object) -> object:
    head, _, rest = path.partition(".")
    if not rest:
        return dataclasses.replace(state, **{head: value})
    return dataclasses.replace(state, **{head: _replace_path(getattr(state, head), rest, value)})
