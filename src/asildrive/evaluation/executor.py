"""Run a batch of independent jobs on a pool of worker processes, each job retried once on a
fresh worker when it fails, results by key whatever the order they finished in.

libsumo allows one simulation per process, so parallel episodes need processes: each worker
builds its simulation once (``initializer``) and keeps it for every job it runs. The pool is the
standard library's ``ProcessPoolExecutor`` (spawned workers, so no parent state such as a
running SUMO is inherited). At most one job per worker is in flight, and each worker says
when it starts a job, so when a worker dies (killed, out of memory) the jobs that broke the pool
are known: the ones that had started, each rerun alone on a fresh one-worker pool; a job that
fails there too is recorded as an error with its message. Jobs the broken pool had accepted but
not started go back to the queue untried. The rest of the batch goes on. A job that raises is
treated the same way.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Generic, Protocol, TypeVar

J = TypeVar("J", bound="Job")
_DIED = "its worker process died"


class Job(Protocol):
    """A unit of work: a unique, sortable ``key`` and picklable fields."""

    @property
    def key(self) -> str: ...


@dataclasses.dataclass(frozen=True)
class Outcome(Generic[J]):
    """What became of one job: its value, or the error of its last attempt."""

    job: J
    value: Any = None
    error: str | None = None
    attempts: int = 1
    started: float = 0.0  # [s] wall clock (time.time) when the last attempt began in its worker
    ended: float = 0.0  # [s] ... and when it returned

    @property
    def ok(self) -> bool:
        return self.error is None


@dataclasses.dataclass(frozen=True)
class Worker:
    """What runs in each worker process: ``initializer(*initargs)`` once, ``work(job)`` per job.
    Both must be module-level functions (they are pickled into spawned processes)."""

    work: Callable[[Any], Any]
    initializer: Callable[..., None] | None = None
    initargs: tuple[Any, ...] = ()


_STARTS: Any = None  # in a worker: the queue on which it says which job it starts


def _begin_worker(starts: Any, initializer: Callable[..., None] | None, initargs: tuple) -> None:
    """A worker's initializer: keep the start queue, then the worker's own initializer."""
    global _STARTS
    _STARTS = starts
    if initializer is not None:
        initializer(*initargs)


def timed(work: Callable[[Any], Any], job: Any) -> tuple[Any, float, float]:
    """``work(job)`` with the wall-clock times it began and ended (in the worker). An error is
    re-raised as a plain ``RuntimeError`` with its message: some (libsumo's) do not pickle, and
    the parent would report "cannot pickle" instead of what went wrong."""
    if _STARTS is not None:  # written before the job runs, so it is there if the worker dies
        _STARTS.put(job.key)
    started = time.time()
    try:
        value = work(job)
    except Exception as exc:
        raise RuntimeError(error_message(exc)) from None
    return value, started, time.time()


def default_jobs() -> int:
    """All cores this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def run_pool(
    jobs: Sequence[J],
    worker: Worker,
    workers: int,
    on_done: Callable[[Outcome[J]], None] = lambda outcome: None,
) -> list[Outcome[J]]:
    """Run ``jobs`` on ``workers`` processes; the outcomes in the order of ``jobs``."""
    outcomes: dict[str, Outcome[J]] = {}

    def record(outcome: Outcome[J]) -> None:
        outcomes[outcome.job.key] = outcome
        on_done(outcome)

    queue = list(jobs)
    while queue:
        suspects, queue = _window(queue, worker, max(1, min(workers, len(queue))), record)
        for job, _ in suspects:  # each alone on a fresh worker, once more
            record(_retry(job, worker))
    return [outcomes[j.key] for j in jobs]


def _window(
    queue: Sequence[J], worker: Worker, size: int, record: Callable[[Outcome[J]], None]
) -> tuple[list[tuple[J, str]], list[J]]:
    """Keep ``size`` jobs in flight until the queue is empty or the pool breaks. Finished jobs
    go to ``record``; returns the suspects (a job that raised, or had started when the pool
    broke, with why) and the jobs not started."""
    pending = list(queue)
    suspects: list[tuple[J, str]] = []
    context = multiprocessing.get_context("spawn")
    starts = context.SimpleQueue()  # unbuffered: a key put before a worker dies is readable
    initargs = (starts, worker.initializer, worker.initargs)
    with ProcessPoolExecutor(size, context, _begin_worker, initargs) as pool:
        flight: dict[Future, J] = {}
        began: set[str] = set()  # keys of the jobs in flight that a worker has started
        while pending or flight:
            while pending and len(flight) < size:
                job = pending.pop(0)
                flight[pool.submit(timed, worker.work, job)] = job
            finished, _ = wait(flight, return_when=FIRST_COMPLETED)
            began |= _drained(starts)
            broke: list[J] = []
            for future in finished:
                job = flight.pop(future)
                try:
                    value, started, ended = future.result()
                    record(Outcome(job, value, started=started, ended=ended))
                except BrokenProcessPool:
                    broke.append(job)
                    continue
                except Exception as exc:  # the job raised in its worker
                    suspects.append((job, error_message(exc)))
                began.discard(job.key)
            if broke:  # the jobs that had started are suspects, the others go back untried
                began |= _drained(starts)
                hit = broke + list(flight.values())
                if not began & {j.key for j in hit}:  # none started: the workers cannot start
                    began = {j.key for j in hit}
                suspects += [(j, _DIED) for j in hit if j.key in began]
                pending = [j for j in hit if j.key not in began] + pending
                break
    return suspects, pending


def _drained(starts: Any) -> set[str]:
    """The keys waiting on the start queue (never blocks: the workers write whole messages)."""
    keys = set()
    while not starts.empty():
        keys.add(starts.get())
    return keys


def _retry(job: J, worker: Worker) -> Outcome[J]:
    """The second and last attempt of a job, alone on a fresh worker."""
    result: list[Outcome[J]] = []
    suspects, _ = _window([job], worker, 1, result.append)
    if result:
        return dataclasses.replace(result[0], attempts=2)
    return Outcome(job, error=f"failed twice, last: {suspects[0][1]}", attempts=2)


def error_message(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")
