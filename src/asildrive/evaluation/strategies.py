"""``asildrive experiment strategies``: the paper's four control strategies (Table 2), and the
orchestrated stack with the rule base switched off, on the same seeds, grouped by weather."""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

import orjson

from asildrive.defaults import EPISODE_TICKS
from asildrive.episode import Episode
from asildrive.world.scenario import random_scenario
from asildrive.world.weather import preset

CONFIGS = (
    ("base", "base", True),
    ("curve", "curve", True),
    ("speed", "speed", True),
    ("hybrid", "hybrid", True),
    ("base_no_rules", "base", False),
)


def weather_group(name: str) -> str:
    w = preset(name)
    if w.is_night:
        return "night"
    return "rain" if w.precipitation > 0 or w.precipitation_deposits > 0 else "clear"


def _episode(
    world: Any, seed: int, strategy: str, rules: bool, steps: int, policies: Path | None
) -> dict[str, Any]:
    scenario = random_scenario(seed)
    episode = Episode(world, scenario, seed, strategy=strategy, steps=steps, policies=policies)
    if not rules:
        from asildrive.knowledge.engine import RuleEngine

        episode.stack.orchestrator.safety.engine = RuleEngine([])
    episode.reset()
    done = False
    while not done:
        decision, command = episode.decide()
        done = episode.act(command, decision)
    return episode.finish().summary


def run_strategies(
    out: Path,
    policies: Path | None,
    episodes: int = 50,
    first_seed: int = 1000,
    steps: int = EPISODE_TICKS,
) -> dict[str, Any]:
    from asildrive.world.factory import make_world

    world = make_world()
    rows: list[dict[str, Any]] = []
    for label, strategy, rules in CONFIGS:
        for seed in range(first_seed, first_seed + episodes):
            s = _episode(world, seed, strategy, rules, steps, policies)
            rows.append(
                {
                    "config": label,
                    "seed": seed,
                    "group": weather_group(s["weather"]),
                    "collisions": s["collisions"]["total"],
                    "red_light_violations": s["red_light_violations"],
                    "mean_lane_error_m": s["mean_lane_error_m"],
                    "driving_score": s["driving_score"],
                }
            )
    out.mkdir(parents=True, exist_ok=True)
    (out / "episodes.json").write_bytes(orjson.dumps(rows, option=orjson.OPT_INDENT_2))
    table = strategy_table(rows)
    (out / "table.md").write_text(table)
    return {"rows": len(rows), "table": table}


def strategy_table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| strategy | weather | episodes | collisions | red-light violations | "
        "mean lane error [m] | mean driving score |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, _, _ in CONFIGS:
        for group in ("clear", "rain", "night", "all"):
            sel = [r for r in rows if r["config"] == label and group in (r["group"], "all")]
            if not sel:
                continue
            lines.append(
                f"| {label} | {group} | {len(sel)} | {sum(r['collisions'] for r in sel)} "
                f"| {sum(r['red_light_violations'] for r in sel)} "
                f"| {statistics.fmean(r['mean_lane_error_m'] for r in sel):.3f} "
                f"| {statistics.fmean(r['driving_score'] for r in sel):.3f} |"
            )
    return "\n".join(lines) + "\n"
