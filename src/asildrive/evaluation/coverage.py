"""Rule coverage across runs: which rules fired how often, and why the others did not."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

from asildrive.knowledge.rules import default_engine
from asildrive.serialization import read_json
from asildrive.world.base import WorldError

# facts the embedded world never varies, and what that means for a rule that needs them
STATIC_FACTS = {
    "road_type": "the embedded town has only urban roads",
    "speed_limit_kmh": "every road of the town has the same 30 km/h limit",
    "speed_over_limit_kmh": "the stack never drives above the 30 km/h limit",
    "data_delayed": "no shipped scenario injects delayed data",
    "junction_control": "needs a junction control the route did not meet",
    "lane_width_m": "every lane of the town is 3.5 m wide",
    "visibility_m": "needs a visibility no CARLA preset gives (the thickest fog leaves ~20 m)",
}


def summaries_under(paths: list[Path]) -> list[dict[str, Any]]:
    found = []
    for path in paths:
        if not path.exists():
            raise WorldError(f"no such run folder: {path}")
        files = [path] if path.is_file() else sorted(path.rglob("summary.json"))
        if not files:
            raise WorldError(f"no summary.json under {path}")
        for f in files:
            found.append(read_json(f, "an episode summary", error=WorldError))
    return found


def rule_coverage(paths: list[Path]) -> dict[str, Any]:
    summaries = summaries_under(paths)
    counts: Counter = Counter()
    for s in summaries:
        counts.update({int(k): v for k, v in s.get("rule_triggers", {}).items()})
    rows = []
    for rule in sorted(default_engine().rules, key=lambda r: r.id):
        row: dict[str, Any] = {
            "id": rule.id,
            "category": rule.category.value,
            "count": counts.get(rule.id, 0),
        }
        if not row["count"]:
            row["reason"] = _reason(rule)
        rows.append(row)
    fired = sum(1 for r in rows if r["count"])
    return {
        "episodes": len(summaries),
        "rules": len(rows),
        "fired": fired,
        "coverage": fired / len(rows) if rows else 0.0,
        "per_rule": rows,
    }


def _reason(rule: Any) -> str:
    for name in sorted(rule.tree.fields()):
        if name in STATIC_FACTS:
            return f"reads {name}: {STATIC_FACTS[name]}"
    return "its condition did not occur in these runs"
