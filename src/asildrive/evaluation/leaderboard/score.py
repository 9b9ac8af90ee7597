"""Infraction penalty, driving score, success and infractions per km of the CARLA Leaderboard.

Sources: ``leaderboard/utils/statistics_manager.py`` of ``carla-simulator/leaderboard``, branch
leaderboard-2.0 at ``a87a3419e9d2e0d36deb25f1f26c17edee2d1420`` ("2.0" below) and branch
leaderboard-2.1 at ``cfecdc8d99f933a09b27176829ce7b8d63d66d8d`` ("2.1" below; the weights came in
commits 25bcb421 "Fiirst set of metric changes" and edaa85e8 "Added final metrics", March 2025).

Infraction kinds (keys of ``counts``): pedestrian, vehicle, static (collisions), red_light,
stop_sign, scenario_timeout, yield_emergency (penalised); route_deviation, blocked,
route_timeout, min_speed (counted, not penalised through ``counts``: the minimum-speed penalty
comes from the checkpoint percentages, outside route lanes from its percentage).

The source rounds each route's penalty and score to 6 digits in its records
(``ROUND_DIGITS_SCORE = 6``); these functions return them unrounded.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

# 2.0, PENALTY_VALUE_DICT: a multiplicative factor per infraction.
PENALTIES_20: dict[str, float] = {
    "pedestrian": 0.50,  # TrafficEventType.COLLISION_PEDESTRIAN: 0.5
    "vehicle": 0.60,  # TrafficEventType.COLLISION_VEHICLE: 0.6
    "static": 0.65,  # TrafficEventType.COLLISION_STATIC: 0.65
    "red_light": 0.70,  # TrafficEventType.TRAFFIC_LIGHT_INFRACTION: 0.7
    "stop_sign": 0.80,  # TrafficEventType.STOP_INFRACTION: 0.8
    "scenario_timeout": 0.70,  # TrafficEventType.SCENARIO_TIMEOUT: 0.7
    "yield_emergency": 0.70,  # TrafficEventType.YIELD_TO_EMERGENCY_VEHICLE: 0.7
}
# 2.0, PENALTY_PERC_DICT: MIN_SPEED_INFRACTION: [0.7, 'decreases'] -> x (1 - 0.3 (1 - pct/100))
# per checkpoint event; OUTSIDE_ROUTE_LANES_INFRACTION: [0, 'increases'] -> x (1 - pct/100).
MIN_SPEED_FACTOR_20 = 0.7

# 2.1, PENALTY_VALUE_DICT: weights summed into P = 1 / (1 + sum); min_speed is per unit of
# (1 - pct/100) per checkpoint event ("Special infraction that isn't a constant penalty").
WEIGHTS_21: dict[str, float] = {
    "pedestrian": 1.0,  # TrafficEventType.COLLISION_PEDESTRIAN: 1.0
    "vehicle": 0.7,  # TrafficEventType.COLLISION_VEHICLE: 0.7
    "static": 0.6,  # TrafficEventType.COLLISION_STATIC: 0.6
    "red_light": 0.4,  # TrafficEventType.TRAFFIC_LIGHT_INFRACTION: 0.4
    "stop_sign": 0.25,  # TrafficEventType.STOP_INFRACTION: 0.25
    "scenario_timeout": 0.4,  # TrafficEventType.SCENARIO_TIMEOUT: 0.4
    "yield_emergency": 0.4,  # TrafficEventType.YIELD_TO_EMERGENCY_VEHICLE: 0.4
    "min_speed": 0.4,  # TrafficEventType.MIN_SPEED_INFRACTION: 0.4
}

UNPENALISED = ("route_deviation", "blocked", "route_timeout", "min_speed")
KINDS = (*PENALTIES_20, *UNPENALISED)


def _check(counts: Mapping[str, int]) -> None:
    unknown = set(counts) - set(KINDS)
    if unknown:
        raise ValueError(f"unknown infraction kinds {sorted(unknown)}; known: {KINDS}")
    if any(n < 0 for n in counts.values()):
        raise ValueError("infraction counts must be >= 0")


def _min_speed_events(min_speed_pcts: Iterable[float]) -> list[float]:
    """Checkpoints below 100 % are the source's MIN_SPEED_INFRACTION events (no event at 100 or
    more: ``MinimumSpeedRouteTest._set_traffic_event``)."""
    return [p for p in min_speed_pcts if p < 100.0]


def penalty_20(
    counts: Mapping[str, int],
    outside_lanes_pct: float = 0.0,
    min_speed_pcts: Sequence[float] = (),
) -> float:
    """Leaderboard 2.0's infraction penalty (``compute_route_statistics``): the product of one
    factor per infraction, x (1 - outside_lanes_pct/100), x (1 - 0.3 (1 - pct/100)) per minimum
    speed checkpoint below 100 %."""
    _check(counts)
    p = 1.0
    for kind, factor in PENALTIES_20.items():
        p *= factor ** counts.get(kind, 0)
    for pct in _min_speed_events(min_speed_pcts):
        p *= 1 - (1 - MIN_SPEED_FACTOR_20) * (1 - pct / 100)
    return p * (1 - outside_lanes_pct / 100)


def penalty_21(
    counts: Mapping[str, int],
    outside_lanes_pct: float = 0.0,
    min_speed_pcts: Sequence[float] = (),
) -> float:
    """Leaderboard 2.1's infraction penalty (``compute_route_statistics``):
    (1 - outside_lanes_pct/100) / (1 + sum of weights), a weight per infraction and
    0.4 (1 - pct/100) per minimum speed checkpoint below 100 %."""
    _check(counts)
    total = sum(w * counts.get(k, 0) for k, w in WEIGHTS_21.items() if k != "min_speed")
    total += sum(WEIGHTS_21["min_speed"] * (1 - p / 100) for p in _min_speed_events(min_speed_pcts))
    return (1 - outside_lanes_pct / 100) / (1 + total)


def driving_score(completion_pct: float, penalty: float) -> float:
    """``score_composed = max(score_route * score_penalty, 0)`` (2.0 and 2.1), 0..100."""
    return max(completion_pct * penalty, 0.0)


def success(
    completion_pct: float, counts: Mapping[str, int], outside_lanes_pct: float = 0.0
) -> bool:
    """Bench2Drive's success (``tools/merge_route_json.py``, Thinklab-SJTU/Bench2Drive
    ``7ec25d1c``): the route completed (status Completed or Perfect: completion >= 100) and no
    infraction list other than ``min_speed_infractions`` non-empty (outside route lanes and
    route timeout included)."""
    _check(counts)
    others = any(n > 0 for k, n in counts.items() if k != "min_speed")
    return completion_pct >= 100.0 and not others and outside_lanes_pct <= 0.0


def km_driven(route_lengths_m: Sequence[float], completions_pct: Sequence[float]) -> float:
    """``compute_global_statistics``: the sum of route length x completion, in km, at least
    0.001."""
    km = sum(
        length / 1000 * c / 100 for length, c in zip(route_lengths_m, completions_pct, strict=True)
    )
    return max(km, 0.001)


def infractions_per_km(counts: Mapping[str, int], km: float) -> dict[str, float]:
    """Each count over the km driven (:func:`km_driven`; floored at 0.001 km as the source).
    The source reports outside route lanes as km driven outside, not per km: not here."""
    _check(counts)
    km = max(km, 0.001)
    return {k: counts.get(k, 0) / km for k in KINDS}
