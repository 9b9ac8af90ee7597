"""``asildrive experiment strategies``: the paper's four control strategies (Table 2), and the
orchestrated stack with the rule base switched off (the ``stack_no_rules`` driver), on the same
seeds, grouped by weather."""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

import orjson

from asildrive.defaults import EPISODE_TICKS
from asildrive.drivers.base import Driver
from asildrive.drivers.registry import make_driver
from asildrive.episode import run_episode
from asildrive.world.scenario import random_scenario
from asildrive.world.weather import preset

CONFIGS = (  # (label, driver, strategy)
    ("base", "stack", "base"),
    ("curve", "stack", "curve"),
    ("speed", "stack", "speed"),
    ("hybrid", "stack", "hybrid"),
    ("base_no_rules", "stack_no_rules", "base"),
)


def weather_group(name: str) -> str:
    w = preset(name)
    if w.is_night:
        return "night"
    return "rain" if w.precipitation > 0 or w.precipitation_deposits > 0 else "clear"


def _episode(world: Any, seed: int, driver: Driver, steps: int) -> dict[str, Any]:
    return run_episode(world, driver, None, random_scenario(seed), seed, steps=steps).summary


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
    for label, name, strategy in CONFIGS:
        driver = make_driver(name, strategy=strategy, policies=policies)
        for seed in range(first_seed, first_seed + episodes):
            s = _episode(world, seed, driver, steps)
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
