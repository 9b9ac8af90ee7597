"""The terminal progress bar of every batch: jobs done / total, jobs per minute, ETA, failures."""

from __future__ import annotations

import time

from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeRemainingColumn,
)

from asildrive.evaluation.executor import Outcome


class BatchProgress:
    """A bar over ``total`` jobs of which ``already`` were done before (a resumed batch); the
    rate counts only the jobs run now. ``update`` is the executor's ``on_done``."""

    def __init__(self, total: int, already: int, enabled: bool, unit: str = "episodes") -> None:
        self.failed = 0
        self.unit = unit
        self._bar = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[rate]}"),
            TimeRemainingColumn(),
            disable=not enabled,
            transient=True,
        )
        self._task = self._bar.add_task(unit, total=total, completed=already, rate="")
        self._start = time.perf_counter()
        self._new = 0

    def __enter__(self) -> BatchProgress:
        self._bar.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self._bar.__exit__(*exc)

    def update(self, outcome: Outcome) -> None:
        self._new += 1
        self.failed += not outcome.ok
        minutes = (time.perf_counter() - self._start) / 60.0
        rate = f"{self._new / minutes:.1f}/min" if minutes > 0 else ""
        failed = f" ({self.failed} failed)" if self.failed else ""
        self._bar.update(self._task, advance=1, rate=rate, description=f"{self.unit}{failed}")
