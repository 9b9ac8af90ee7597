"""Where a batch of jobs runs: ``--executor local`` (a process pool on this machine, ``--jobs``
workers) or ``--executor ray`` (Ray actors, a local Ray or a cluster at ``--address``). Every
batch command (campaigns, experiments) goes through :class:`Where`."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

from asildrive.errors import UserError
from asildrive.evaluation.executor import J, Outcome, Worker, run_pool

EXECUTORS = ("local", "ray")  # a process pool on this machine; Ray (a local one or a cluster)


def check_executor(name: str) -> None:
    if name not in EXECUTORS:
        raise UserError(f"unknown executor {name!r} (choose from: {', '.join(EXECUTORS)})")


@dataclasses.dataclass(frozen=True)
class Where:
    """Where a batch runs: ``executor`` (local or ray), ``workers``, a Ray cluster's address."""

    executor: str = "local"
    workers: int = 1
    address: str | None = None

    def run(
        self, jobs: Sequence[J], worker: Worker, on_done: Callable[[Outcome[J]], None]
    ) -> list[Outcome[J]]:
        check_executor(self.executor)
        if self.executor == "ray":
            from asildrive.evaluation.ray_executor import run_ray

            return run_ray(jobs, worker, self.workers, on_done, self.address)
        return run_pool(jobs, worker, self.workers, on_done)
