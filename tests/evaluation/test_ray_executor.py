"""The same campaign on a local Ray (issue 13): identical results to the process pool; an actor
that dies or a job that raises is retried once on a fresh actor, then recorded as an error.

Each test runs Ray in a subprocess of its own (a local Ray limited to 2 CPUs), as a user would:
pytest's output capture and its worker processes are no place for a Ray driver."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("ray", reason="the ray extra is not installed")

TESTS = Path(__file__).resolve().parents[1]
CLI = str(Path(sys.executable).with_name("asildrive"))

ACTORS = """
import sys
from pathlib import Path
sys.path.insert(0, {tests!r})
import ray, support
from asildrive.evaluation.executor import Worker
from asildrive.evaluation.ray_executor import run_ray
ray.cloudpickle.register_pickle_by_value(support)
tmp = Path({tmp!r})
jobs = [support.PoolJob(n, tmp / (n + ".marker")) for n in ("a", "die", "raise", "die_once", "b")]
for o in run_ray(jobs, Worker(support.pool_job_work), 2):
    print(o.job.name, o.ok, o.value, o.attempts, o.error, sep="|")
ray.shutdown()
"""


def test_actors_survive_a_dead_worker_and_a_raising_job(tmp_path: Path) -> None:
    script = ACTORS.format(tests=str(TESTS), tmp=str(tmp_path))
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=240
    )
    assert done.returncode == 0, done.stderr[-2000:]
    rows = dict(line.split("|", 1) for line in done.stdout.splitlines() if "|" in line)
    assert rows["a"].startswith("True|A|1") and rows["b"].startswith("True|B|1")
    assert rows["die_once"].startswith("True|DIE_ONCE|2")
    assert rows["die"].startswith("False|None|2") and "died" in rows["die"]
    assert rows["raise"].startswith("False|None|2") and "a bad episode" in rows["raise"]


def _campaign(folder: Path, *executor: str) -> dict:
    command = [CLI, "run", "--scenario", "random", "--seed", "30", "--episodes", "3"]
    command += ["--steps", "60", "--jobs", "2", "--json", "--out", str(folder), *executor]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    doc = json.loads((folder / "campaign.json").read_text())
    drop = ("tick_latency_ms", "deadline_overruns")
    return {
        "aggregate": doc["aggregate"],
        "episodes": [{k: v for k, v in e.items() if k not in drop} for e in doc["episodes"]],
    }


def test_ray_and_the_pool_give_the_same_campaign(tmp_path: Path) -> None:
    on_ray = _campaign(tmp_path / "ray", "--executor", "ray")
    assert on_ray == _campaign(tmp_path / "pool")
    assert on_ray["aggregate"]["errors"] == 0 and len(on_ray["episodes"]) == 3


def test_tasks_are_named_by_their_job_for_the_dashboard(tmp_path: Path) -> None:
    from asildrive.evaluation.campaign import EpisodeJob, drive
    from asildrive.evaluation.executor import Worker
    from asildrive.evaluation.ray_executor import task_name

    job = EpisodeJob("random", 7, tmp_path / "c" / "ep007_seed7")
    assert task_name(Worker(drive), job) == "drive c/ep007_seed7"
