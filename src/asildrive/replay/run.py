"""A recorded run folder: ``meta.json``, ``trace.jsonl``, ``summary.json`` (see episode.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import orjson

from asildrive.defaults import TICK_S
from asildrive.world.base import WorldError


class ReplayError(WorldError):
    """A run folder that cannot be replayed: one line, exit code 2."""


@dataclasses.dataclass
class Run:
    folder: Path
    meta: dict[str, Any]
    summary: dict[str, Any]
    ticks: list[dict[str, Any]]

    @property
    def dt(self) -> float:
        return TICK_S

    def index_of_tick(self, tick: int) -> int:
        """Position in ``ticks`` of trace tick ``tick``; one-line error when out of range."""
        first, last = self.ticks[0]["tick"], self.ticks[-1]["tick"]
        if not first <= tick <= last:
            raise ReplayError(f"tick {tick} is not in {self.folder} (ticks {first}..{last})")
        return tick - first


def _json(path: Path) -> Any:
    try:
        return orjson.loads(path.read_bytes())
    except OSError as exc:
        raise ReplayError(f"cannot read {path}: {exc.strerror}") from None
    except orjson.JSONDecodeError:
        raise ReplayError(f"{path}: not valid JSON") from None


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
    ticks = []
    for n, line in enumerate(trace.read_bytes().splitlines(), start=1):
        try:
            ticks.append(orjson.loads(line))
        except orjson.JSONDecodeError:
            raise ReplayError(f"{trace}:{n}: not a trace line (invalid JSON)") from None
    if not ticks:
        raise ReplayError(f"{trace} is empty")
    meta = _json(folder / "meta.json") if (folder / "meta.json").exists() else {}
    summary = _json(folder / "summary.json") if (folder / "summary.json").exists() else {}
    return Run(folder, meta, summary, ticks)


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
