"""``asildrive experiment strategies``: the paper's four control strategies (Table 2), and the
orchestrated stack with the rule base switched off (the ``stack_no_rules`` driver), on the same
seeds, grouped by weather."""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

import orjson

from asildrive.defaults import EPISODE_TICKS
from asildrive.drivers.registry import make_driver
from asildrive.evaluation.batch import Where
from asildrive.evaluation.campaign import EpisodeJob, run_batch
from asildrive.evaluation.executor import default_jobs
from asildrive.world.weather import weather_family

CONFIGS = (  # (label, driver, strategy)
    ("base", "stack", "base"),
    ("curve", "stack", "curve"),
    ("speed", "stack", "speed"),
    ("hybrid", "stack", "hybrid"),
    ("base_no_rules", "stack_no_rules", "base"),
)


weather_group = weather_family  # clear, rain or night


def run_strategies(
    out: Path,
    policies: Path | None,
    episodes: int = 50,
    first_seed: int = 1000,
    steps: int = EPISODE_TICKS,
    where: Where | None = None,
    progress: bool = False,
) -> dict[str, Any]:
    """Every (strategy, seed) an episode of one batch (``where``: the process pool by default),
    each episode's summary in ``out/episodes/<strategy>/`` (resumable), no traces."""
    for _, name, strategy in CONFIGS:
        make_driver(name, strategy=strategy, policies=policies)  # fail before any SUMO starts
    batch = [
        EpisodeJob(
            "random",
            seed,
            out / "episodes" / label / f"seed{seed}",
            driver=name,
            strategy=strategy,
            policies=policies,
            steps=steps,
            trace=False,
        )
        for label, name, strategy in CONFIGS
        for seed in range(first_seed, first_seed + episodes)
    ]
    where = where or Where(workers=default_jobs())
    summaries = run_batch(out, batch, None, where, progress)
    rows = [_row(job.folder.parent.name, s) for job, s in zip(batch, summaries, strict=True)]
    out.mkdir(parents=True, exist_ok=True)
    (out / "episodes.json").write_bytes(orjson.dumps(rows, option=orjson.OPT_INDENT_2))
    table = strategy_table(rows)
    (out / "table.md").write_text(table)
    return {"rows": len(rows), "table": table, "errors": sum("error" in r for r in rows)}


def _row(label: str, s: dict[str, Any]) -> dict[str, Any]:
    if s["outcome"] == "error":
        return {"config": label, "seed": s["seed"], "error": s["error"]}
    return {
        "config": label,
        "seed": s["seed"],
        "group": weather_group(s["weather"]),
        "collisions": s["collisions"]["total"],
        "red_light_violations": s["red_light_violations"],
        "mean_lane_error_m": s["mean_lane_error_m"],
        "driving_score": s["driving_score"],
    }


def strategy_table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| strategy | weather | episodes | collisions | red-light violations | "
        "mean lane error [m] | mean driving score |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, _, _ in CONFIGS:
        for group in ("clear", "rain", "night", "all"):
            sel = [
                r
                for r in rows
                if r["config"] == label and "error" not in r and group in (r["group"], "all")
            ]
            if not sel:
                continue
            lines.append(
                f"| {label} | {group} | {len(sel)} | {sum(r['collisions'] for r in sel)} "
                f"| {sum(r['red_light_violations'] for r in sel)} "
                f"| {statistics.fmean(r['mean_lane_error_m'] for r in sel):.3f} "
                f"| {statistics.fmean(r['driving_score'] for r in sel):.3f} |"
            )
    return "\n".join(lines) + "\n"
