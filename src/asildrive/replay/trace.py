"""Reading ``trace.jsonl`` (schema ``asildrive.trace/1``, see ``episode.py``), damaged ones too.

A run that was killed leaves its trace cut inside a line (the writer's buffer goes to disk in
blocks): the last line has no newline and is not a JSON document. That is not an error: the
complete ticks before it load, and :class:`Truncation` says where the trace ends. Any other
damage (a line in the middle that is not JSON or not a tick, ticks out of order, an empty file,
binary bytes) is a :class:`TraceError` naming the file and the line.

Every line is checked against :data:`TICK_SHAPE`, the parts of a tick the replay and the report
read, so a damaged tick is refused here, not met as a traceback while drawing.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import orjson

from asildrive.episode import TRACE_SCHEMA
from asildrive.serialization import (
    BOOL,
    INT,
    LIST,
    NUMBER,
    OBJECT,
    STR,
    json_problem,
    shape_problem,
)
from asildrive.world.base import WorldError


class ReplayError(WorldError):
    """A run folder that cannot be replayed: one line, exit code 2."""


class TraceError(ReplayError):
    """A trace that cannot be read: ``<file>:<line>: <what>``, one line, exit code 2."""


@dataclasses.dataclass(frozen=True)
class Truncation:
    """Where a cut trace ends: its last line (1-based) is cut, ``last_tick`` is complete."""

    path: Path
    line: int
    last_tick: int

    def __str__(self) -> str:
        return (
            f"{self.path}:{self.line}: truncated after tick {self.last_tick} "
            "(the run did not finish)"
        )


@dataclasses.dataclass(frozen=True)
class Trace:
    path: Path
    ticks: list[dict[str, Any]]
    truncated: Truncation | None = None


# --- the shape of a tick: the keys the replay and the report read, and their JSON types ---------

_BOX = {"x": NUMBER, "y": NUMBER, "yaw": NUMBER, "length_m": NUMBER, "width_m": NUMBER}
TICK_SHAPE: dict[str, Any] = {
    "tick": INT,
    "t": NUMBER,
    "ego": _BOX,
    "perception": {
        "ego_speed_kmh": NUMBER,
        "objects": [{"kind": STR, "distance_m": (NUMBER, None), "bearing_deg": (NUMBER, None)}],
        "environment": {
            "weather_preset": STR,
            "precipitation": NUMBER,
            "fog_density": NUMBER,
            "is_night": BOOL,
        },
    },
    "decision": {
        "stop": BOOL,
        "target_speed_kmh": NUMBER,
        "mode": STR,
        "safe_state": STR,
        "odd_status": STR,
        "decided_by": STR,
        "recommendations": [{"agent": STR, "metrics": OBJECT}],
        "weights": [{"agent": STR, "weight": NUMBER, "share": NUMBER}],
        "triggered_rules": [INT],
        "governing_rule": (INT, None),
        "veto": ({"agent": STR, "asil": STR}, None),
        "emergency": [STR],
    },
    "command": OBJECT,
    "events": [OBJECT],
    "actors": [{**_BOX, "kind": STR, "parked": BOOL}],
    "lights": [{"x": NUMBER, "y": NUMBER, "state": STR}],
    "path": LIST,
}


def _tick_problem(record: Any, expected: int | None) -> str | None:
    if isinstance(record, dict) and record.get("v", TRACE_SCHEMA) != TRACE_SCHEMA:
        return f"trace schema v{record.get('v')} (this asildrive reads v{TRACE_SCHEMA})"
    problem = shape_problem(record, TICK_SHAPE, "")
    if problem:
        return f"not a trace line: {problem}"
    if expected is not None and record["tick"] != expected:
        return f"tick {record['tick']} where tick {expected} was due (lines missing or reordered)"
    return None


def read_trace(path: Path) -> Trace:
    """Every complete tick of ``path``; a cut last line becomes :attr:`Trace.truncated`."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise TraceError(f"cannot read {path}: {exc.strerror or exc}") from None
    if not raw.strip():
        raise TraceError(f"{path}: empty (no tick was recorded)")
    lines = raw.split(b"\n")
    ends_with_newline = lines[-1] == b""
    if ends_with_newline:
        lines.pop()
    ticks: list[dict[str, Any]] = []
    for n, line in enumerate(lines, start=1):
        cut = n == len(lines) and not ends_with_newline
        try:
            record = orjson.loads(line)
        except orjson.JSONDecodeError:
            if cut and ticks:  # a killed run: the complete ticks are the trace
                return Trace(path, ticks, Truncation(path, n, ticks[-1]["tick"]))
            why = "empty line" if not line.strip() else (json_problem(line) or (1, "?"))[1]
            raise TraceError(f"{path}:{n}: not a trace line: {why}") from None
        problem = _tick_problem(record, ticks[-1]["tick"] + 1 if ticks else None)
        if problem:
            raise TraceError(f"{path}:{n}: {problem}")
        ticks.append(record)
    return Trace(path, ticks)
