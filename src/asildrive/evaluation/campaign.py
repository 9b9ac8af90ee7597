"""Campaigns: K seeded episodes in a row, one folder each, and the aggregate table."""

from __future__ import annotations

import dataclasses
import statistics
from collections import Counter
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import orjson
from rich.console import Console
from rich.table import Table

from asildrive.drivers.registry import make_driver
from asildrive.episode import run_episode
from asildrive.errors import UserError
from asildrive.evaluation.batch import Where, check_executor
from asildrive.evaluation.executor import Outcome, Worker, default_jobs
from asildrive.evaluation.progress import BatchProgress
from asildrive.evaluation.table import episode_row, write_episodes
from asildrive.perception.factory import PerceptionOptions, check_options
from asildrive.serialization import INT, LIST, NUMBER, OBJECT, STR, DataError, read_json
from asildrive.world.scenario import load_scenario

# what a finished episode's summary.json must hold to be aggregated (the rest is read with .get)
SUMMARY_SHAPE = {
    "outcome": STR,
    "weather": STR,
    "distance_m": (NUMBER, None),
    "driving_score": (NUMBER, None),
    "collisions": {"total": INT},
    "red_light_violations": INT,
    "crosswalk_yield_failures": INT,
    "rule_triggers": OBJECT,
}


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
            if s["outcome"] == "error":
                table.add_row(str(s["seed"]), "-", "error", "", "", "", "", s["error"])
                continue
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
            + (f"; {a['errors']} episode(s) failed (see campaign.json)" if a["errors"] else "")
        )


@dataclasses.dataclass(frozen=True)
class EpisodeJob:
    """One episode of a campaign, seeded by its own key: everything a worker needs to drive it."""

    scenario: str
    seed: int
    folder: Path
    driver: str = "stack"
    strategy: str = "base"
    policies: Any = None
    weather: str | None = None
    steps: int | None = None
    perception: PerceptionOptions | None = None
    trace: bool = True  # off: meta.json and summary.json only (large experiments)

    @property
    def key(self) -> str:
        return f"{self.folder.parent.name}/{self.folder.name}"


_WORLD: dict[str, Any] = {}  # the one simulation of this worker process


def start_worker(world: Path | Mapping[str, Any] | None) -> None:
    """Worker initializer: the process's simulation, built once and reused for every episode
    (``world``: a SUMO network file, None for our town, or :func:`make_world`'s options)."""
    from asildrive.world.factory import make_world

    options = dict(world) if isinstance(world, Mapping) else {"net": world}
    _WORLD["world"] = make_world(**options)


def drive(job: EpisodeJob) -> dict[str, Any]:
    """Run one job in this process's world; its summary."""
    driver = make_driver(job.driver, strategy=job.strategy, policies=job.policies)
    sc = load_scenario(job.scenario, job.seed).with_overrides(weather=job.weather, steps=job.steps)
    result = run_episode(
        _WORLD["world"], driver, job.perception, sc, job.seed, out_dir=job.folder, trace=job.trace
    )
    return result.summary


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
    jobs: int | None = None,
    executor: str = "local",
    address: str | None = None,
    backend: str = "sumo",
    host: str | None = None,
    port: int | None = None,
) -> CampaignResult:
    """Validate every input first (no SUMO started on a mistake), then drive the episodes: one
    in this process, several on ``jobs`` worker processes (default: all cores), resuming a
    folder that holds part of the same campaign. ``strategy`` and ``policies`` configure the
    stack's drivers."""
    check_executor(executor)
    make_driver(driver, strategy=strategy, policies=policies)
    if perception is not None:
        check_options(perception)
    from asildrive.world.factory import check_world, make_world, scenario_network

    named = load_scenario(scenario, seed).with_overrides(weather=weather)
    if net is None and named.network is not None and backend == "sumo":
        net = scenario_network(named.network)  # the scenario's own map (an imported .xosc)
    world: dict[str, Any] = {"backend": backend, "net": net}
    if backend != "sumo":
        sensors = perception is not None and perception.mode == "sensor"  # CARLA's own
        world = {"backend": backend, "net": net, "host": host, "port": port, "sensors": sensors}
    check_world(**world)
    options = dict(
        driver=driver,
        strategy=strategy,
        policies=policies,
        weather=weather,
        steps=steps,
        perception=perception,
    )
    if episodes == 1:
        _WORLD["world"] = make_world(**world)
        summary = drive(EpisodeJob(scenario, seed, out_dir, **options))
        return CampaignResult([summary], aggregate_summaries([summary]))
    batch = [
        EpisodeJob(scenario, seed + k, out_dir / f"ep{k:03d}_seed{seed + k}", **options)
        for k in range(episodes)
    ]
    where = Where(executor, jobs or default_jobs(), address)
    worker = Worker(drive, start_worker, (world,))
    summaries = run_batch(out_dir, batch, net, where, progress, worker)
    aggregate = aggregate_summaries(summaries)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "campaign.json").write_bytes(
        orjson.dumps({"aggregate": aggregate, "episodes": summaries}, option=orjson.OPT_INDENT_2)
    )
    return CampaignResult(summaries, aggregate)


def run_batch(
    out_dir: Path,
    batch: list[Any],
    net: Path | None,
    where: Where,
    progress: bool,
    worker: Worker | None = None,
) -> list[dict[str, Any]]:
    """The summaries of ``batch`` in its order: done episodes read back, the rest driven (by
    ``worker``: :func:`drive` in a world on ``net`` by default); the per-episode rows in
    ``out_dir/episodes.parquet``. A job has ``key``, ``folder`` and the fields of
    :class:`EpisodeJob` that identify it."""
    _manifest(out_dir, batch, net)
    done = {j.key: _done(j.folder, getattr(j, "summary_shape", SUMMARY_SHAPE)) for j in batch}
    todo = [j for j in batch if done[j.key] is None]
    with BatchProgress(len(batch), len(batch) - len(todo), progress) as bar:
        worker = worker or Worker(drive, start_worker, (net,))
        for outcome in where.run(todo, worker, bar.update):
            done[outcome.job.key] = outcome.value if outcome.ok else _error(outcome)
    summaries = [done[j.key] for j in batch]
    rows = [episode_row(_identity(j), s) for j, s in zip(batch, summaries, strict=True)]
    write_episodes(out_dir / "episodes.parquet", rows)
    return summaries


def _identity(job: Any) -> dict[str, Any]:
    return {
        "key": job.key,
        "scenario": job.scenario,
        "seed": job.seed,
        "driver": job.driver,
        "strategy": job.strategy,
        "weather": job.weather,
        "perception": perception_label(job.perception),
    }


def perception_label(options: PerceptionOptions | None) -> str:
    """How a job perceives, as its manifest and tables name it: ``privileged``, ``sensor``, or
    ``sensor+<detector>`` for another detector than the simulated one (another campaign)."""
    if options is None:
        return "privileged"
    if options.mode != "sensor" or options.detector == "simulated":
        return options.mode
    return f"sensor+{options.detector}"


def _done(folder: Path, shape: dict[str, Any] = SUMMARY_SHAPE) -> dict[str, Any] | None:
    """The summary of an episode that finished (its ``summary.json`` is written last). A damaged
    one is an error before anything is driven: nothing in the folder is overwritten."""
    path = folder / "summary.json"
    if not path.is_file():
        return None
    try:
        return read_json(path, "an episode summary", shape=shape)
    except DataError as exc:
        raise DataError(
            f"{exc} (nothing was changed; move {folder} away to drive that episode again)"
        ) from None


def _error(outcome: Outcome) -> dict[str, Any]:
    job = outcome.job
    return {
        "scenario": job.scenario,
        "seed": job.seed,
        "outcome": "error",
        "error": outcome.error,
        "attempts": outcome.attempts,
    }


def _manifest_data(batch: list[Any], net: Path | None) -> dict[str, Any]:
    def described(j: Any) -> dict[str, Any]:
        extra = {"route": j.spec} if hasattr(j, "spec") else {}  # a route job: the route itself
        return {
            **_identity(j),
            "policies": None if j.policies is None else str(j.policies),
            "steps": j.steps,
            **extra,
        }

    return {"net": str(net) if net else None, "episodes": [described(j) for j in batch]}


def _manifest(out_dir: Path, batch: list[Any], net: Path | None) -> None:
    """``jobs.json``: what the campaign in ``out_dir`` is; a different one there is refused."""
    path = out_dir / "jobs.json"
    want = _manifest_data(batch, net)
    if path.is_file():
        try:
            have = read_json(path, "a batch manifest", shape={"episodes": LIST})
        except DataError as exc:
            raise DataError(
                f"{exc} (it says what {out_dir} holds: nothing was changed; give another --out)"
            ) from None
        if have != orjson.loads(orjson.dumps(want)):
            raise UserError(
                f"{out_dir} holds another campaign ({path.name} differs); "
                "rerun the same command to resume it, or give another --out"
            )
        return  # the same campaign: its manifest stays as it is
    out_dir.mkdir(parents=True, exist_ok=True)
    path.write_bytes(orjson.dumps(want, option=orjson.OPT_INDENT_2))


def aggregate_summaries(all_summaries: list[dict[str, Any]]) -> dict[str, Any]:
    """Totals over the episodes that ran; ``errors`` counts those that failed twice."""
    summaries = [s for s in all_summaries if s["outcome"] != "error"]
    rules: Counter = Counter()
    by_weather: dict[str, Counter] = {}
    for s in summaries:
        rules.update({int(k): v for k, v in s["rule_triggers"].items()})
        by_weather.setdefault(s["weather"], Counter()).update(
            {int(k): v for k, v in s["rule_triggers"].items()}
        )
    scores = [s["driving_score"] for s in summaries]
    return {
        "episodes": len(all_summaries),
        "errors": len(all_summaries) - len(summaries),
        "outcomes": dict(Counter(s["outcome"] for s in all_summaries)),
        "collisions": sum(s["collisions"]["total"] for s in summaries),
        "red_light_violations": sum(s["red_light_violations"] for s in summaries),
        "crosswalk_yield_failures": sum(s["crosswalk_yield_failures"] for s in summaries),
        "mean_driving_score": statistics.fmean(scores) if scores else float("nan"),
        "driving_scores": scores,
        "distance_m": sum(s["distance_m"] for s in summaries),
        "rule_triggers": {str(k): v for k, v in sorted(rules.items())},
        "rule_triggers_by_weather": {
            w: {str(k): v for k, v in sorted(c.items())} for w, c in sorted(by_weather.items())
        },
    }
