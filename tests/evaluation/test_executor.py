"""The process pool of campaigns (issue 13): results by key whatever the order, a failing job
retried once on a fresh worker then recorded as an error, a dead worker neither hangs the batch
nor loses the other jobs; campaigns resume and give the same aggregate for any worker count."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from asildrive.errors import UserError
from asildrive.evaluation.batch import check_executor
from asildrive.evaluation.campaign import run_campaign
from asildrive.evaluation.executor import Worker, run_pool
from support import PoolJob, pool_job_work, pool_second_worker_late


def _jobs(tmp_path: Path, *names: str) -> list[PoolJob]:
    return [PoolJob(n, tmp_path / f"{n}.marker") for n in names]


def test_a_dead_worker_and_a_raising_job_do_not_stop_the_batch(tmp_path: Path) -> None:
    jobs = _jobs(tmp_path, "a", "die", "b", "raise", "die_once", "c", "raise_unpicklable")
    seen = []
    outcomes = run_pool(jobs, Worker(pool_job_work), 2, seen.append)
    by = {o.job.name: o for o in outcomes}
    names = ["a", "die", "b", "raise", "die_once", "c", "raise_unpicklable"]
    assert [o.job.name for o in outcomes] == names
    assert by["a"].value == "A" and by["b"].value == "B" and by["c"].value == "C"
    assert by["die_once"].ok and by["die_once"].value == "DIE_ONCE" and by["die_once"].attempts == 2
    assert not by["die"].ok and "worker process died" in by["die"].error
    assert by["die"].attempts == 2
    assert not by["raise"].ok and "ValueError: a bad episode" in by["raise"].error
    # the message, not "cannot pickle": the worker re-raises it as a plain error
    assert "RuntimeError: no valid route" in by["raise_unpicklable"].error
    assert sorted(o.job.name for o in seen) == sorted(by)  # every job reported once


def test_a_job_the_broken_pool_never_started_gets_its_own_two_tries(tmp_path: Path) -> None:
    # the first worker takes "die" and dies while the second is still starting: "die_once"
    # was accepted but never ran, so it goes back to the queue untried, dies on its first try
    # and succeeds on its second
    late = Worker(pool_job_work, pool_second_worker_late, (tmp_path / "first",))
    outcomes = run_pool(_jobs(tmp_path, "die", "die_once"), late, 2)
    assert [(o.job.name, o.ok, o.attempts) for o in outcomes] == [
        ("die", False, 2),
        ("die_once", True, 2),
    ]


def test_unknown_executor_names_the_choices() -> None:
    with pytest.raises(UserError, match=r"unknown executor 'warp' \(choose from: local"):
        check_executor("warp")


def _campaign(folder: Path, jobs: int, seed: int = 20) -> dict:
    run_campaign(folder, "random", seed, 3, steps=60, progress=False, jobs=jobs)
    return json.loads((folder / "campaign.json").read_text())


def _timeless(doc: dict) -> list[dict]:
    drop = ("tick_latency_ms", "deadline_overruns")
    return [{k: v for k, v in e.items() if k not in drop} for e in doc["episodes"]]


def test_one_worker_or_two_give_the_same_campaign(tmp_path: Path) -> None:
    one, two = _campaign(tmp_path / "one", 1), _campaign(tmp_path / "two", 2)
    assert _timeless(one) == _timeless(two)
    assert one["aggregate"] == two["aggregate"] and one["aggregate"]["errors"] == 0
    assert [e["seed"] for e in one["episodes"]] == [20, 21, 22]


def test_a_rerun_drives_only_the_missing_episodes(tmp_path: Path) -> None:
    folder = tmp_path / "c"
    first = _campaign(folder, 2)
    traces = {p.parent.name: p.stat().st_mtime_ns for p in folder.glob("ep*/trace.jsonl")}
    (folder / "ep001_seed21" / "summary.json").unlink()
    again = _campaign(folder, 2)
    after = {p.parent.name: p.stat().st_mtime_ns for p in folder.glob("ep*/trace.jsonl")}
    assert after["ep000_seed20"] == traces["ep000_seed20"]
    assert after["ep002_seed22"] == traces["ep002_seed22"]
    assert after["ep001_seed21"] != traces["ep001_seed21"]
    assert _timeless(again) == _timeless(first)
    with pytest.raises(UserError, match="holds another campaign"):
        run_campaign(folder, "random", 99, 3, steps=60, progress=False, jobs=1)
