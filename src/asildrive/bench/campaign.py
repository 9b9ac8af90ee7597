"""``asildrive bench campaign``: episodes per minute of a campaign on the batch executor.

Throughput runs from the first episode's start to the last one's end (wall clock in the
workers); what comes before it (spawning the workers, their imports, each worker's SUMO start,
and for Ray its own start) is reported apart, as seconds and as seconds per episode.
"""

from __future__ import annotations

import hashlib
import tempfile
import time
from pathlib import Path

import orjson

from asildrive.evaluation.batch import Where
from asildrive.evaluation.campaign import EpisodeJob, aggregate_summaries, drive, start_worker
from asildrive.evaluation.executor import Worker


def bench_campaign(
    episodes: int = 200, workers: int = 2, executor: str = "local", steps: int | None = None
) -> dict[str, float | str]:
    """Run ``episodes`` random episodes (seeds 0..N-1) on ``workers``; the figures."""
    ray_s = 0.0
    if executor == "ray":
        from asildrive.evaluation.ray_executor import start

        t0 = time.perf_counter()
        start(workers, None)
        ray_s = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        batch = [
            EpisodeJob("random", k, Path(tmp) / f"ep{k:04d}", steps=steps, trace=False)
            for k in range(episodes)
        ]
        called = time.time()
        outcomes = Where(executor, workers).run(batch, Worker(drive, start_worker, (None,)), _quiet)
        finished = time.time()
    ran = [o for o in outcomes if o.ok]
    first, last = min(o.started for o in ran), max(o.ended for o in ran)
    aggregate = aggregate_summaries([o.value for o in ran])
    return {
        "episodes": float(episodes),
        "errors": float(episodes - len(ran)),
        "episodes_per_min": len(ran) / (last - first) * 60.0,
        "startup_s": first - called,
        "startup_s_per_episode": (first - called) / episodes,
        "ray_start_s": ray_s,
        "wall_s": finished - called,
        "aggregate_sha": hashlib.sha256(orjson.dumps(aggregate)).hexdigest()[:16],
    }


def _quiet(outcome: object) -> None:
    """No progress output: the figures are the result."""
