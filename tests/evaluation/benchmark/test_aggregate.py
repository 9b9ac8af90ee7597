"""benchmark.json's ``decisions`` per driver: the shares of its ticks summed over the episodes
that have the breakdown, and the committed run's older summaries (without it) still aggregate
and still count as done for a resume."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from asildrive.evaluation.benchmark.aggregate import aggregate_benchmark
from asildrive.evaluation.benchmark.run import ROUTE_SUMMARY_SHAPE
from asildrive.serialization import shape_problem
from asildrive.world.route import select_routes

COMMITTED = Path(__file__).parents[3] / "results" / "benchmark" / "episodes" / "stack"
ROUTE = "town02_01"

RED = {
    "ticks": 100,
    "standing_ticks": 30,
    "by_cascade": {"fusion": 60, "emergency": 40},
    "by_reason": {"fusion:planning:limit": 60, "emergency:red_light": 40},
    "standing_by_reason": {"emergency:red_light": 30},
    "speed_lost_kmh_s": {"emergency:red_light": 300.0, "fusion:planning:limit": 100.0},
    "slowest_agent": {"planning": 70, "safety": 30},
    "background_kmh_s": 400.0,
    "short_of_background_kmh_s": {"emergency:red_light": 150.0, "fusion:planning:limit": -50.0},
}
VETO = {
    "ticks": 100,
    "standing_ticks": 10,
    "by_cascade": {"fusion": 50, "veto": 50},
    "by_reason": {"fusion:planning:limit": 50, "veto:safety:rule 93": 50},
    "standing_by_reason": {"veto:safety:rule 93": 10},
    "speed_lost_kmh_s": {"veto:safety:rule 93": 100.0},
    "slowest_agent": {"planning": 50, "safety": 50},
    "background_kmh_s": 200.0,
    "short_of_background_kmh_s": {"veto:safety:rule 93": 60.0, "fusion:planning:limit": 20.0},
}


def _old(seed: int) -> dict:
    """A committed episode summary of the stack, as one from before the breakdown existed
    (its ``decisions`` taken out)."""
    summary = json.loads((COMMITTED / f"{ROUTE}_seed{seed}" / "summary.json").read_text())
    summary.pop("decisions", None)
    return summary


def _as(driver: str, summary: dict, decisions: dict | None = None) -> dict:
    out = copy.deepcopy(summary)
    out["driver"] = driver
    if decisions is not None:
        out["decisions"] = decisions
    return out


def _aggregate(summaries: list[dict], drivers: list[str]) -> dict:
    routes = [r for r in select_routes(["town02"]) if r.name == ROUTE]
    lengths = {ROUTE: summaries[0]["route"]["length_m"]}
    return aggregate_benchmark(summaries, drivers, routes, lengths, 3)


def _row(reason, ticks, tick_share, standing_share, lost, lost_share, short=0.0) -> dict:
    return {
        "reason": reason,
        "ticks": ticks,
        "tick_share": tick_share,
        "standing_share": standing_share,
        "speed_lost_kmh_s": lost,
        "speed_lost_share": lost_share,
        "short_of_background_share": short,
    }


def test_the_shares_sum_over_the_episodes_that_have_the_breakdown() -> None:
    error = {"outcome": "error", "error": "boom", "driver": "new", "scenario": ROUTE}
    summaries = [
        _as("new", _old(0), RED),
        _as("new", _old(1), VETO),
        _as("new", _old(2)),  # an older episode: left out of the breakdown
        error,  # no summary to read: left out
        *(_as("old", _old(k)) for k in range(3)),
    ]
    doc = _aggregate(summaries, ["new", "old"])
    new = doc["drivers"]["new"]
    assert new["episodes"] == 4 and new["errors"] == 1
    got = new["decisions"]
    assert got["episodes"] == 2 and got["ticks"] == 200
    assert got["by_cascade"] == {"emergency": 0.2, "fusion": 0.55, "veto": 0.25}
    assert got["standing_share"] == 0.2 and got["speed_lost_kmh_s"] == 500.0
    limit = _row("fusion:planning:limit", 110, 0.55, 0.0, 100.0, 0.2, -0.05)
    red = _row("emergency:red_light", 40, 0.2, 0.15, 300.0, 0.6, 0.25)
    veto = _row("veto:safety:rule 93", 50, 0.25, 0.05, 100.0, 0.2, 0.1)
    assert got["top_by_ticks"] == [limit, veto, red]
    assert got["top_by_speed_lost"] == [red, limit, veto]  # a tie by name
    # short of the background: signed, ahead of it is no reason to show
    assert got["short_of_background_share"] == 0.3
    assert got["top_by_short_of_background"] == [red, veto]
    assert got["slowest_agent"] == {"planning": 0.6, "safety": 0.4}
    old = doc["drivers"]["old"]["decisions"]
    assert old["episodes"] == 0 and old["ticks"] == 0
    assert old["by_cascade"] == {} and old["top_by_ticks"] == old["top_by_speed_lost"] == []
    # the rest of a driver's entry does not depend on the breakdown
    with_it = _aggregate([_as("d", _old(k), RED) for k in range(3)], ["d"])["drivers"]["d"]
    without = _aggregate([_as("d", _old(k)) for k in range(3)], ["d"])["drivers"]["d"]
    assert with_it.pop("decisions")["episodes"] == 3 and without.pop("decisions")["episodes"] == 0
    assert with_it == without


def test_more_reasons_than_the_top_are_cut() -> None:
    many = {
        "ticks": 120,
        "by_cascade": {"fusion": 120},
        "by_reason": {f"fusion:rule {k}": k for k in range(1, 16)},
        "standing_by_reason": {},
        "speed_lost_kmh_s": {f"fusion:rule {k}": 16.0 - k for k in range(1, 16)},
        "slowest_agent": {},
    }
    got = _aggregate([_as("new", _old(0), many)], ["new"])["drivers"]["new"]["decisions"]
    assert [r["reason"] for r in got["top_by_ticks"]] == [
        f"fusion:rule {k}" for k in range(15, 5, -1)
    ]
    assert [r["reason"] for r in got["top_by_speed_lost"]][:2] == ["fusion:rule 1", "fusion:rule 2"]
    assert len(got["top_by_speed_lost"]) == 10


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_an_older_summary_still_counts_as_done_for_a_resume(seed: int) -> None:
    assert shape_problem(_old(seed), ROUTE_SUMMARY_SHAPE) is None
    assert "decisions" not in json.dumps(ROUTE_SUMMARY_SHAPE)


def test_pairs_by_weather_family_and_under_the_2_1_formula() -> None:
    names = [r.name for r in select_routes(["town02"])][:2]  # one clear, one at night here
    routes = [r for r in select_routes(["town02"]) if r.name in names]
    rows = []
    for name, weather in zip(names, ("ClearNoon", "ClearNight"), strict=True):
        for seed in range(3):
            base = _old(seed)
            base["scenario"], base["weather"] = name, weather
            for driver, score in (("a", 60.0 + seed), ("b", 40.0 + seed)):
                row = _as(driver, base)
                row["route"]["driving_score_20"] = score
                row["route"]["driving_score_21"] = score + (5.0 if driver == "a" else 0.0)
                rows.append(row)
    doc = aggregate_benchmark(rows, ["a", "b"], routes, {n: 300.0 for n in names}, 3)
    pair = doc["pairs"]["a - b"]
    assert pair["driving_score_difference"] == 20.0 and pair["routes"] == 2
    assert pair["lb21"]["driving_score_difference"] == 25.0 and pair["lb21"]["verdict"] == "better"
    by = doc["pairs_by_weather"]
    assert by["clear"]["a - b"]["routes"] == 1 and by["night"]["a - b"]["routes"] == 1
    assert by["rain"] == {}  # no route ran in rain


def test_the_min_speed_ratio_caps_each_checkpoint_at_the_background() -> None:
    # a checkpoint where the background stood (the ego 40x as fast) meets the minimum speed; it
    # does not lift a slow one
    row = _as("a", _old(0))
    row["route"]["min_speed_pct"] = [4000.0, 50.0]
    doc = _aggregate([row], ["a"])
    assert doc["drivers"]["a"]["min_speed_ratio"]["mean"] == pytest.approx(0.75)
