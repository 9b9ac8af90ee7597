"""Time series of one run, pulled out of the trace ticks (missing values become NaN)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

AGENTS = ("safety", "situation", "planning", "behavior")
SAFE_STATES = ("normal", "degraded", "minimal_risk", "safe_stop")
ODD_STATUSES = ("normal", "edge_case", "degraded", "out_of_odd")
TTC_CLIP_S = 10.0


@dataclasses.dataclass
class Series:
    t: np.ndarray
    tick: np.ndarray
    speed_kmh: np.ndarray
    target_kmh: np.ndarray
    stop: np.ndarray
    ttc_s: np.ndarray  # clipped at TTC_CLIP_S (infinite TTC -> the clip)
    holistic_risk: np.ndarray
    r_collision: np.ndarray
    shares: dict[str, np.ndarray]
    safe_state: list[str]
    odd_status: list[str]
    rules: list[list[int]]
    events: list[tuple[int, dict[str, Any]]]  # (index into ticks, event)


def _num(value: Any) -> float:
    return (
        float(value) if isinstance(value, int | float) and not isinstance(value, bool) else math.nan
    )


def _speed_kmh(tick: dict[str, Any]) -> float:
    ego = tick.get("ego") or {}
    if isinstance(ego.get("speed_mps"), int | float):
        return ego["speed_mps"] * 3.6
    return _num((tick.get("perception") or {}).get("ego_speed_kmh"))


def safety_metrics(decision: dict[str, Any]) -> dict[str, Any]:
    """The Safety agent's metrics of one decision ({} when absent)."""
    for rec in decision.get("recommendations") or ():
        if rec.get("agent") == "safety":
            return rec.get("metrics") or {}
    return {}


def _ttc(metrics: dict[str, Any]) -> float:
    if "ttc_s" not in metrics:
        return math.nan
    ttc = metrics["ttc_s"]
    return TTC_CLIP_S if ttc is None else min(_num(ttc), TTC_CLIP_S)


def _shares(decisions: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    out = {a: np.full(len(decisions), np.nan) for a in AGENTS}
    for i, d in enumerate(decisions):
        for w in d.get("weights") or ():
            if w.get("agent") in out:
                out[w["agent"]][i] = _num(w.get("share"))
    return out


def series(ticks: list[dict[str, Any]]) -> Series:
    """All plotted quantities of a run, one entry per trace tick."""
    decisions = [t.get("decision") or {} for t in ticks]
    metrics = [safety_metrics(d) for d in decisions]
    return Series(
        t=np.array([_num(t.get("t")) for t in ticks]),
        tick=np.array([int(t.get("tick", i)) for i, t in enumerate(ticks)]),
        speed_kmh=np.array([_speed_kmh(t) for t in ticks]),
        target_kmh=np.array([_num(d.get("target_speed_kmh")) for d in decisions]),
        stop=np.array([bool(d.get("stop")) for d in decisions]),
        ttc_s=np.array([_ttc(m) for m in metrics]),
        holistic_risk=np.array([_num(m.get("holistic_risk")) for m in metrics]),
        r_collision=np.array([_num(m.get("r_collision")) for m in metrics]),
        shares=_shares(decisions),
        safe_state=[str(d.get("safe_state", "normal")) for d in decisions],
        odd_status=[str(d.get("odd_status", "normal")) for d in decisions],
        rules=[[int(r) for r in d.get("triggered_rules") or ()] for d in decisions],
        events=[(i, e) for i, t in enumerate(ticks) for e in t.get("events") or ()],
    )


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, length) of each run of True in a boolean array."""
    padded = np.concatenate(([False], mask.astype(bool), [False]))
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return [(int(a), int(b - a)) for a, b in zip(edges[::2], edges[1::2], strict=True)]
