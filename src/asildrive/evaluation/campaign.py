"""Campaigns: K seeded episodes in a row, one folder each, and the aggregate table."""

from __future__ import annotations

import dataclasses
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

import orjson
from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from asildrive.drivers.registry import make_driver
from asildrive.episode import run_episode
from asildrive.perception.factory import PerceptionOptions, check_options
from asildrive.world.scenario import load_scenario


@dataclasses.dataclass
class CampaignResult:
    summaries: list[dict[str, Any]]
    aggregate: dict[str, Any]

    def print_table(self, console: Console) -> None:
        table = Table(
            "seed",
            "weather",
            "outcome",
            "m",
            "coll",
            "red",
            "xwalk",
            "score",
            title=f"scenario {self.summaries[0]['scenario']}",
        )
        for s in self.summaries:
            table.add_row(
                str(s["seed"]),
                s["weather"],
                s["outcome"],
                f"{s['distance_m']:.0f}",
                str(s["collisions"]["total"]),
                str(s["red_light_violations"]),
                str(s["crosswalk_yield_failures"]),
                f"{s['driving_score']:.2f}",
            )
        console.print(table)
        a = self.aggregate
        outcomes = ", ".join(f"{k} {v}" for k, v in a["outcomes"].items())
        console.print(
            f"{a['episodes']} episode(s): {outcomes}; mean driving score "
            f"{a['mean_driving_score']:.3f}; collisions {a['collisions']}; "
            f"red-light violations {a['red_light_violations']}"
        )


def run_campaign(
    out_dir: Path,
    scenario: str,
    seed: int,
    episodes: int,
    *,
    weather: str | None = None,
    strategy: str = "base",
    steps: int | None = None,
    net: Path | None = None,
    progress: bool = True,
    policies: Path | None = None,
    perception: PerceptionOptions | None = None,
    driver: str = "stack",
) -> CampaignResult:
    """Validate every input first (no SUMO started on a mistake), then drive the episodes.
    ``strategy`` and ``policies`` configure the stack's drivers."""
    chosen = make_driver(driver, strategy=strategy, policies=policies)
    if perception is not None:
        check_options(perception)
    from asildrive.world.factory import check_world, make_world

    check_world(net=net)
    load_scenario(scenario, seed).with_overrides(weather=weather)
    world = make_world(net=net)
    summaries = []
    with Progress(disable=not progress or episodes == 1, transient=True) as bar:
        task = bar.add_task("episodes", total=episodes)
        for k in range(episodes):
            s = seed + k
            sc = load_scenario(scenario, s).with_overrides(weather=weather, steps=steps)
            folder = out_dir if episodes == 1 else out_dir / f"ep{k:03d}_seed{s}"
            summaries.append(run_episode(world, chosen, perception, sc, s, out_dir=folder).summary)
            bar.advance(task)
    aggregate = aggregate_summaries(summaries)
    if episodes > 1:
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "campaign.json").write_bytes(
            orjson.dumps(
                {"aggregate": aggregate, "episodes": summaries}, option=orjson.OPT_INDENT_2
            )
        )
    return CampaignResult(summaries, aggregate)


def aggregate_summaries(summaries: list[dict[str, Any]]) -> dict[str, Any]:
    rules: Counter = Counter()
    by_weather: dict[str, Counter] = {}
    for s in summaries:
        rules.update({int(k): v for k, v in s["rule_triggers"].items()})
        by_weather.setdefault(s["weather"], Counter()).update(
            {int(k): v for k, v in s["rule_triggers"].items()}
        )
    return {
        "episodes": len(summaries),
        "outcomes": dict(Counter(s["outcome"] for s in summaries)),
        "collisions": sum(s["collisions"]["total"] for s in summaries),
        "red_light_violations": sum(s["red_light_violations"] for s in summaries),
        "crosswalk_yield_failures": sum(s["crosswalk_yield_failures"] for s in summaries),
        "mean_driving_score": statistics.fmean(s["driving_score"] for s in summaries),
        "driving_scores": [s["driving_score"] for s in summaries],
        "distance_m": sum(s["distance_m"] for s in summaries),
        "rule_triggers": {str(k): v for k, v in sorted(rules.items())},
        "rule_triggers_by_weather": {
            w: {str(k): v for k, v in sorted(c.items())} for w, c in sorted(by_weather.items())
        },
    }
