"""Per-episode rows of a batch as Parquet (``episodes.parquet``), for pandas, Polars or DuckDB.

One row per episode, in the batch's key order, with a fixed schema (:data:`SCHEMA`): an episode
that failed has its identity, ``outcome = "error"`` and ``error``, and nulls elsewhere. The
columns are documented in ``docs/results.md`` ("Per-episode rows").
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

COLLISION_KINDS = ("vehicle", "pedestrian", "cyclist", "static")

SCHEMA = pa.schema(
    [
        ("key", pa.string()),
        ("scenario", pa.string()),
        ("seed", pa.int64()),
        ("driver", pa.string()),
        ("strategy", pa.string()),
        ("weather", pa.string()),
        ("perception", pa.string()),
        ("outcome", pa.string()),
        ("error", pa.string()),
        ("attempts", pa.int64()),
        ("steps", pa.int64()),
        ("distance_m", pa.float64()),
        ("driving_score", pa.float64()),
        ("route_completion", pa.float64()),
        ("infraction_penalty", pa.float64()),
        ("collisions", pa.int64()),
        *[(f"collisions_{kind}", pa.int64()) for kind in COLLISION_KINDS],
        ("red_light_violations", pa.int64()),
        ("stop_sign_violations", pa.int64()),
        ("crosswalk_yield_failures", pa.int64()),
        ("off_road", pa.int64()),
        ("lane_invasions", pa.int64()),
        ("mean_lane_error_m", pa.float64()),
        ("deadline_overruns", pa.int64()),
        ("tick_latency_p50_ms", pa.float64()),
        ("tick_latency_p99_ms", pa.float64()),
        ("hazard_kind", pa.string()),
        ("hazard_present", pa.bool_()),
        ("hazard_first_tick", pa.int64()),
        ("rule_triggers", pa.map_(pa.int32(), pa.int64())),
        ("safe_states", pa.map_(pa.string(), pa.int64())),
    ]
)

TIMING_COLUMNS = ("tick_latency_p50_ms", "tick_latency_p99_ms", "deadline_overruns")


def episode_row(identity: dict[str, Any], summary: dict[str, Any]) -> dict[str, Any]:
    """One row: ``identity`` (key, scenario, seed, driver, strategy, perception) and what the
    episode's summary says (an ``error`` summary fills only the outcome and the error)."""
    row: dict[str, Any] = dict.fromkeys(SCHEMA.names)
    row.update(identity)
    row["outcome"] = summary["outcome"]
    if summary["outcome"] == "error":
        row["error"], row["attempts"] = summary["error"], summary.get("attempts")
        return row
    copied = (
        "weather",
        "steps",
        "distance_m",
        "driving_score",
        "route_completion",
        "infraction_penalty",
        "red_light_violations",
        "stop_sign_violations",
        "crosswalk_yield_failures",
        "off_road",
        "lane_invasions",
        "mean_lane_error_m",
        "deadline_overruns",
    )
    row.update({name: summary.get(name) for name in copied})
    row["perception"] = summary.get("perception", row["perception"])
    collisions = summary["collisions"]
    row["collisions"] = collisions["total"]
    row.update({f"collisions_{kind}": collisions.get(kind, 0) for kind in COLLISION_KINDS})
    latency = summary.get("tick_latency_ms", {})
    row["tick_latency_p50_ms"], row["tick_latency_p99_ms"] = latency.get("p50"), latency.get("p99")
    hazard = summary.get("hazard") or {}
    row["hazard_kind"] = hazard.get("kind")
    row["hazard_present"] = hazard.get("present")
    row["hazard_first_tick"] = hazard.get("first_tick")
    row["rule_triggers"] = sorted((int(k), v) for k, v in summary["rule_triggers"].items())
    row["safe_states"] = sorted(summary.get("safe_states", {}).items())
    return row


def write_episodes(path: Path, rows: Sequence[dict[str, Any]]) -> Path:
    """``rows`` as one Parquet file with :data:`SCHEMA` (zstd); the path."""
    table = pa.Table.from_pylist(list(rows), schema=SCHEMA)
    path.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(table, path, compression="zstd")
    return path


def read_episodes(path: Path) -> list[dict[str, Any]]:
    """The rows of an ``episodes.parquet`` back as dicts (maps as lists of pairs)."""
    return pq.read_table(path).to_pylist()
