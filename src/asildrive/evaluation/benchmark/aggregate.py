"""``benchmark.json``: per driver the Leaderboard's figures with 95 % bootstrap intervals over
routes, and for each pair of drivers the paired bootstrap interval of their driving-score
difference; and per driver ``decisions``, where its time goes (the episodes' breakdown of
ticks by what decided them, see ``episode.DecisionTally``).

A route's value is the mean over its seeds; intervals resample routes (the unit the
Leaderboard reports), seeded, so the same summaries give the same file. Driving scores are
0-100 as the Leaderboard writes them.
"""

from __future__ import annotations

import itertools
import statistics
from collections import Counter
from collections.abc import Sequence
from typing import Any

from asildrive.evaluation.leaderboard.score import km_driven
from asildrive.evaluation.leaderboard.stats import bootstrap_ci, paired_bootstrap_ci
from asildrive.world.route import Route
from asildrive.world.weather import weather_family

SCHEMA = "asildrive.benchmark/1"
INFRACTIONS = (
    "pedestrian",
    "vehicle",
    "static",
    "red_light",
    "stop_sign",
    "scenario_timeout",
    "yield_emergency",
    "route_deviation",
    "blocked",
    "route_timeout",
)


def _interval(values: Sequence[float]) -> dict[str, float | None]:
    if not values:
        return {"mean": None, "ci95": None}
    mean, lo, hi = bootstrap_ci(list(values))
    return {"mean": round(mean, 4), "ci95": [round(lo, 4), round(hi, 4)]}


def _per_route(rows: list[dict[str, Any]], routes: list[Route], value: Any) -> dict[str, float]:
    """Each route's mean over its seeds of ``value(row)`` (rows without a value left out),
    in route order."""
    out = {}
    for r in routes:
        vals = [value(row) for row in rows if row["scenario"] == r.name]
        vals = [v for v in vals if v is not None]
        if vals:
            out[r.name] = statistics.fmean(vals)
    return out


def _over_routes(rows: list[dict[str, Any]], routes: list[Route], value: Any) -> dict[str, Any]:
    """The mean over routes of ``value`` (each route's mean over its seeds), with its interval."""
    return _interval(list(_per_route(rows, routes, value).values()))


def _ds20(row: dict[str, Any]) -> float:
    return row["route"]["driving_score_20"]


def _ok(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [s for s in rows if s["outcome"] != "error"]


def _driver(
    rows: list[dict[str, Any]], routes: list[Route], lengths: dict[str, float]
) -> dict[str, Any]:
    ok = _ok(rows)
    r = [s["route"] for s in ok]
    counts: Counter = Counter()
    for rec in r:
        counts.update({k: v for k, v in rec["infractions"].items() if k in INFRACTIONS})
    km = km_driven([lengths[s["scenario"]] for s in ok], [x["completion_pct"] for x in r])
    at_fault = sum(c["at_fault"] for rec in r for c in rec["collisions"])
    background = [
        b[1] for rec in r for b in rec["min_speed_background_mps"] if b is not None and b[1] > 0
    ]
    ego = [b[0] for rec in r for b in rec["min_speed_background_mps"] if b is not None and b[1] > 0]
    return {
        "episodes": len(rows),
        "errors": len(rows) - len(ok),
        "driving_score": _over_routes(ok, routes, _ds20),
        "driving_score_lb21": _over_routes(ok, routes, lambda s: s["route"]["driving_score_21"]),
        "route_completion": _over_routes(ok, routes, lambda s: s["route"]["completion_pct"]),
        "success_rate": _over_routes(ok, routes, lambda s: float(s["route"]["success"])),
        "min_speed_ratio": _over_routes(  # each checkpoint capped at 100 % (faster meets it)
            ok, routes, lambda s: _mean([min(p, 100.0) for p in s["route"]["min_speed_pct"]], 0.01)
        ),
        "comfort": _over_routes(ok, routes, lambda s: s["route"]["comfort"]),
        "mean_speed_kmh": _over_routes(ok, routes, lambda s: s["route"]["mean_speed_mps"] * 3.6),
        "speed_ratio_to_background": round(sum(ego) / sum(background), 4) if background else None,
        "ttc_below_1_5_s_per_km": round(sum(x["ttc_below_1_5_s"] for x in r) / km, 4),
        "km": round(km, 4),
        "infractions": {k: counts.get(k, 0) for k in INFRACTIONS},
        "infractions_per_km": {k: round(counts.get(k, 0) / km, 4) for k in INFRACTIONS},
        "infractions_per_km_all": _interval(_route_rates(ok, routes, lengths)),
        "collisions_at_fault": at_fault,
        "by_weather": {
            family: _interval(
                [
                    s["route"]["driving_score_20"]
                    for s in ok
                    if weather_family(s["weather"]) == family
                ]
            )["mean"]
            for family in ("clear", "rain", "night")
        },
        "outcomes": dict(sorted(Counter(s["outcome"] for s in rows).items())),
        "decisions": _decisions(ok),
    }


TOP_REASONS = 10  # reasons listed per driver, by ticks and by speed lost


def _decisions(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Where the driver's time goes, over the episodes whose summary has the ``decisions``
    record (older runs' do not: ``episodes`` says how many had it): the shares of its ticks by
    cascade step and standing, and the reasons with the most ticks, the most speed lost and
    the most speed short of the background's (what the minimum-speed ratio compares: its
    share of the background's speed, summed over the reasons, is one minus the driver's
    pooled ratio), each with its shares of the driver's ticks, standing ticks, speed lost and
    the background's speed."""
    records = [s["decisions"] for s in rows if isinstance(s.get("decisions"), dict)]
    ticks: Counter = Counter()
    standing: Counter = Counter()
    lost: Counter = Counter()
    cascade: Counter = Counter()
    slowest: Counter = Counter()
    short: Counter = Counter()
    background = 0.0
    for rec in records:
        cascade.update(rec.get("by_cascade") or {})
        ticks.update(rec.get("by_reason") or {})
        standing.update(rec.get("standing_by_reason") or {})
        lost.update(rec.get("speed_lost_kmh_s") or {})
        slowest.update(rec.get("slowest_agent") or {})
        short.update(rec.get("short_of_background_kmh_s") or {})
        background += rec.get("background_kmh_s") or 0.0
    total = sum(rec.get("ticks", 0) for rec in records)
    total_lost = sum(lost.values())

    def share(value: float, of: float) -> float:
        return round(value / of, 4) if of > 0 else 0.0

    def row(reason: str) -> dict[str, Any]:
        return {
            "reason": reason,
            "ticks": ticks[reason],
            "tick_share": share(ticks[reason], total),
            "standing_share": share(standing[reason], total),
            "speed_lost_kmh_s": round(lost[reason], 3),
            "speed_lost_share": share(lost[reason], total_lost),
            "short_of_background_share": share(short[reason], background),
        }

    def top(counts: Counter) -> list[dict[str, Any]]:
        ranked = sorted((k for k, v in counts.items() if v > 0), key=lambda k: (-counts[k], k))
        return [row(k) for k in ranked[:TOP_REASONS]]

    return {
        "episodes": len(records),
        "ticks": total,
        "by_cascade": {k: share(v, total) for k, v in sorted(cascade.items())},
        "standing_share": share(sum(standing.values()), total),
        "speed_lost_kmh_s": round(total_lost, 3),
        "top_by_ticks": top(ticks),
        "top_by_speed_lost": top(lost),
        "short_of_background_share": share(sum(short.values()), background),
        "top_by_short_of_background": top(short),
        "slowest_agent": {k: share(v, total) for k, v in sorted(slowest.items())},
    }


PENALISED = INFRACTIONS[:7]  # the infractions with a penalty (not the route ends)


def _route_rates(
    rows: list[dict[str, Any]], routes: list[Route], lengths: dict[str, float]
) -> list[float]:
    """Per route: its penalised infractions over the km driven on it (all seeds)."""
    rates = []
    for r in routes:
        mine = [s["route"] for s in rows if s["scenario"] == r.name]
        if not mine:
            continue
        km = km_driven([lengths[r.name]] * len(mine), [x["completion_pct"] for x in mine])
        rates.append(sum(x["infractions"].get(k, 0) for x in mine for k in PENALISED) / km)
    return rates


def _mean(values: Sequence[float], scale: float) -> float | None:
    return statistics.fmean(values) * scale if values else None


def _ds21(row: dict[str, Any]) -> float:
    return row["route"]["driving_score_21"]


def _paired(
    by_driver: dict[str, list[dict[str, Any]]], a: str, b: str, routes: list[Route], value: Any
) -> dict[str, Any] | None:
    """The paired bootstrap interval of ``value`` (a's route means less b's) over the routes
    both drove, or None when they share none."""
    ra = _per_route(_ok(by_driver[a]), routes, value)
    rb = _per_route(_ok(by_driver[b]), routes, value)
    common = sorted(set(ra) & set(rb))
    if not common:
        return None
    mean, lo, hi = paired_bootstrap_ci([ra[k] for k in common], [rb[k] for k in common])
    return {
        "driving_score_difference": round(mean, 4),
        "ci95": [round(lo, 4), round(hi, 4)],
        "routes": len(common),
        "verdict": "better" if lo > 0 else "worse" if hi < 0 else "tied",
    }


def _pairs(
    by_driver: dict[str, list[dict[str, Any]]], drivers: list[str], routes: list[Route]
) -> dict[str, Any]:
    """Each pair's paired difference under the 2.0 formula, with the 2.1 formula's beside it
    (``lb21``: the same keys)."""
    pairs = {}
    for a, b in itertools.combinations(drivers, 2):
        pair = _paired(by_driver, a, b, routes, _ds20)
        if pair is not None:
            pairs[f"{a} - {b}"] = {**pair, "lb21": _paired(by_driver, a, b, routes, _ds21)}
    return pairs


def _route_families(summaries: list[dict[str, Any]], routes: list[Route]) -> dict[str, list[Route]]:
    """The routes of each weather family (clear, rain, night), by the weather they ran in."""
    family = {s["scenario"]: weather_family(s["weather"]) for s in summaries if "weather" in s}
    return {f: [r for r in routes if family.get(r.name) == f] for f in ("clear", "rain", "night")}


def aggregate_benchmark(
    summaries: list[dict[str, Any]],
    drivers: list[str],
    routes: list[Route],
    lengths: dict[str, float],
    seeds: int,
) -> dict[str, Any]:
    """The benchmark document (see the module docstring)."""
    by_driver = {d: [s for s in summaries if s.get("driver") == d] for d in drivers}
    return {
        "schema": SCHEMA,
        "routes": [r.name for r in routes],
        "seeds": list(range(seeds)),
        "drivers": {d: _driver(by_driver[d], routes, lengths) for d in drivers},
        "pairs": _pairs(by_driver, drivers, routes),
        "pairs_by_weather": {
            family: _pairs(by_driver, drivers, of)
            for family, of in _route_families(summaries, routes).items()
        },
    }
