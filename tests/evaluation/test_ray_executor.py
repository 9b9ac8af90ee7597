"""The same campaign on a local Ray (issue 13): identical results to the process pool; an actor
that dies or a job that raises is retried once on a fresh actor, then recorded as an error."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import support
from asildrive.evaluation.campaign import run_campaign
from asildrive.evaluation.executor import Worker
from support import PoolJob, pool_job_work

ray = pytest.importorskip("ray", reason="the ray extra is not installed")


@pytest.fixture(scope="module")
def local_ray():
    from asildrive.evaluation.ray_executor import start

    ray.cloudpickle.register_pickle_by_value(support)  # the test jobs travel by value
    yield start(2, None)
    ray.shutdown()


def test_actors_survive_a_dead_worker_and_a_raising_job(local_ray, tmp_path: Path) -> None:
    from asildrive.evaluation.ray_executor import run_ray

    jobs = [PoolJob(n, tmp_path / f"{n}.marker") for n in ("a", "die", "raise", "die_once", "b")]
    by = {o.job.name: o for o in run_ray(jobs, Worker(pool_job_work), 2)}
    assert by["a"].value == "A" and by["b"].value == "B"
    assert by["die_once"].ok and by["die_once"].attempts == 2
    assert not by["die"].ok and "died" in by["die"].error
    assert not by["raise"].ok and "a bad episode" in by["raise"].error


def test_ray_and_the_pool_give_the_same_campaign(local_ray, tmp_path: Path) -> None:
    def campaign(folder: Path, executor: str) -> dict:
        run_campaign(folder, "random", 30, 3, steps=60, progress=False, jobs=2, executor=executor)
        doc = json.loads((folder / "campaign.json").read_text())
        drop = ("tick_latency_ms", "deadline_overruns")
        return {
            "aggregate": doc["aggregate"],
            "episodes": [{k: v for k, v in e.items() if k not in drop} for e in doc["episodes"]],
        }

    assert campaign(tmp_path / "ray", "ray") == campaign(tmp_path / "pool", "local")
