"""A recorded run folder: ``meta.json``, ``trace.jsonl``, ``summary.json`` (see episode.py).

A damaged file is a one-line error naming it (and the line, see :mod:`asildrive.replay.trace`);
a run that did not finish (its trace cut in the last line, or no ``summary.json``) loads the
ticks it has, and :attr:`Run.notices` says where it ends.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.replay.trace import ReplayError, TraceError, Truncation, read_trace
from asildrive.serialization import read_json

__all__ = ["ReplayError", "Run", "TraceError", "first_tick_of_rules", "load_run"]


@dataclasses.dataclass
class Run:
    folder: Path
    meta: dict[str, Any]
    summary: dict[str, Any]
    ticks: list[dict[str, Any]]
    truncated: Truncation | None = None  # the trace is cut after its last complete tick

    @property
    def notices(self) -> list[str]:
        """What a reader should know about an unfinished run (one line each, no 'warning:')."""
        if self.truncated is not None:
            return [str(self.truncated)]
        if not (self.folder / "summary.json").exists():
            last = self.ticks[-1]["tick"]
            return [
                f"{self.folder / 'summary.json'}: missing (the run did not finish; the trace "
                f"ends after tick {last})"
            ]
        return []

    @property
    def dt(self) -> float:
        return TICK_S

    def index_of_tick(self, tick: int) -> int:
        """Position in ``ticks`` of trace tick ``tick``; one-line error when out of range."""
        first, last = self.ticks[0]["tick"], self.ticks[-1]["tick"]
        if not first <= tick <= last:
            cut = "; the trace is cut there, the run did not finish" if self.truncated else ""
            raise ReplayError(f"tick {tick} is not in {self.folder} (ticks {first}..{last}{cut})")
        return tick - first


def load_run(folder: Path) -> Run:
    """Load a run folder written by ``asildrive run``."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ReplayError(f"no such run folder: {folder}")
    trace = folder / "trace.jsonl"
    if not trace.exists():
        hint = (
            " (a campaign folder? pick one of its ep* folders)"
            if list(folder.glob("ep*/trace.jsonl"))
            else ""
        )
        raise ReplayError(f"no trace.jsonl in {folder}{hint}")
    recorded = read_trace(trace)
    meta_file, summary_file = folder / "meta.json", folder / "summary.json"
    meta = (
        read_json(meta_file, "a run's meta file", error=ReplayError) if meta_file.exists() else {}
    )
    summary = (
        read_json(summary_file, "an episode summary", error=ReplayError)
        if summary_file.exists()
        else {}
    )
    return Run(folder, meta, summary, recorded.ticks, recorded.truncated)


def first_tick_of_rules(run: Run, rule_ids: list[int]) -> int:
    """Index of the first tick where all ``rule_ids`` fire, preferring one that one of them
    governs (the Safety agent acts on it)."""
    wanted = set(rule_ids)
    firing = [i for i, t in enumerate(run.ticks) if wanted <= set(t["decision"]["triggered_rules"])]
    if not firing:
        listed = ", ".join(map(str, rule_ids))
        raise ReplayError(f"rule(s) {listed} never fired together in {run.folder}")
    governed = [i for i in firing if run.ticks[i]["decision"]["governing_rule"] in wanted]
    return (governed or firing)[0]
