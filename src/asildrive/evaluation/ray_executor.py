"""The same batches on Ray (``--executor ray [--address ADDR]``, the optional extra
``asildrive[ray]``): each worker a Ray actor that builds its simulation once and keeps it.

Without an address a local Ray starts on this machine (dashboard off, ``workers`` CPUs); with
one the batch joins that cluster. At most one job per actor is in flight; an actor that dies
(killed, out of memory) is replaced by a fresh one, and its job, like a job that raised, is run
once more on a fresh actor, then recorded as an error with its message. Ray schedules the
actors; nothing here is a scheduler of its own.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

from asildrive.errors import UserError
from asildrive.evaluation.executor import J, Outcome, Worker, error_message, timed


class RayMissingError(UserError):
    """``--executor ray`` without the extra installed."""


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise RayMissingError(
            "--executor ray needs Ray: pip install 'asildrive[ray]' (or -c constraints.txt ray)"
        ) from None
    return ray


def start(workers: int, address: str | None) -> Any:
    """Join ``address`` or start a local Ray with ``workers`` CPUs; the ``ray`` module."""
    ray = _ray()
    if not ray.is_initialized():
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    return ray


class _Actors:
    """A fixed number of actors, each running one job at a time."""

    def __init__(self, ray: Any, worker: Worker) -> None:
        self.ray, self.worker = ray, worker
        self.remote = ray.remote(num_cpus=1, max_restarts=0)(BatchWorker)

    def new(self) -> Any:
        return self.remote.remote(self.worker)

    def run(self, actor: Any, job: Any) -> Any:
        return actor.run.options(name=task_name(self.worker, job)).remote(job)


def task_name(worker: Worker, job: Any) -> str:
    """The name of a job's task in the Ray dashboard's task view: the work and the job's key
    (``drive strategies/seed1000``, ``train_one v2``)."""
    return f"{worker.work.__name__} {job.key}"


class BatchWorker:
    """The body of one actor: the worker's initializer once, then its work per job."""

    def __init__(self, worker: Worker) -> None:
        if worker.initializer is not None:
            worker.initializer(*worker.initargs)
        self.work = worker.work

    def run(self, job: Any) -> Any:
        return timed(self.work, job)


def run_ray(
    jobs: Sequence[J],
    worker: Worker,
    workers: int,
    on_done: Callable[[Outcome[J]], None] = lambda outcome: None,
    address: str | None = None,
) -> list[Outcome[J]]:
    """Run ``jobs`` on ``workers`` Ray actors; the outcomes in the order of ``jobs``."""
    ray = start(workers, address)
    workers = max(1, min(workers, int(ray.cluster_resources().get("CPU", 1))))
    actors = _Actors(ray, worker)
    outcomes: dict[str, Outcome[J]] = {}

    def record(outcome: Outcome[J]) -> None:
        outcomes[outcome.job.key] = outcome
        on_done(outcome)

    suspects = _window(ray, actors, list(jobs), max(1, min(workers, len(jobs))), record)
    retried: list[Outcome[J]] = []
    again = [job for job, _ in suspects]  # each on a fresh actor, never more actors than CPUs
    last = _window(ray, actors, again, max(1, min(workers, len(again))), retried.append)
    why = dict((job.key, message) for job, message in last)
    for job, _ in suspects:
        done = next((o for o in retried if o.job.key == job.key), None)
        if done is not None:
            record(dataclasses.replace(done, attempts=2))
        else:
            record(Outcome(job, error=f"failed twice, last: {why[job.key]}", attempts=2))
    return [outcomes[j.key] for j in jobs]


def _window(
    ray: Any, actors: _Actors, queue: list[J], size: int, record: Callable[[Outcome[J]], None]
) -> list[tuple[J, str]]:
    """Keep ``size`` fresh actors busy until the queue is empty (``size`` must not exceed the
    CPUs the actors may use: an actor waiting for a CPU would hold its job forever); the jobs
    that failed, with why. The actors are killed at the end."""
    free = [actors.new() for _ in range(min(size, len(queue)))]
    flight: dict[Any, tuple[J, Any]] = {}
    suspects: list[tuple[J, str]] = []
    while queue or flight:
        while queue and free:
            actor, job = free.pop(), queue.pop(0)
            flight[actors.run(actor, job)] = (job, actor)
        ready, _ = ray.wait(list(flight), num_returns=1)
        job, actor = flight.pop(ready[0])
        try:
            value, started, ended = ray.get(ready[0])
            record(Outcome(job, value, started=started, ended=ended))
        except ray.exceptions.RayActorError:
            suspects.append((job, "its worker (a Ray actor) died"))
            actor = actors.new()  # a fresh actor takes the dead one's place
        except ray.exceptions.RayTaskError as exc:
            suspects.append((job, error_message(exc.cause or exc)))
        free.append(actor)
    for actor in free:
        ray.kill(actor)
    return suspects
