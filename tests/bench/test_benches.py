"""The benchmark commands run and report their keys (figures are measured, never asserted)."""

from __future__ import annotations

import json
import os

from typer.testing import CliRunner

from asildrive.cli import app


def _json(*args: str) -> dict:
    result = CliRunner().invoke(app, list(args))
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_bench_sim_keys_and_core_affinity_restored() -> None:
    before = os.sched_getaffinity(0)
    figures = _json("bench", "sim", "--ticks", "50", "--json")
    assert {"ticks_per_s", "sumo_steps_per_s", "ratio"} <= figures.keys()
    assert figures["actors_in_range"] > 0
    assert os.sched_getaffinity(0) == before


def test_bench_replay_and_env_keys() -> None:
    replay = _json("bench", "replay", "--frames", "10", "--json")
    assert {"frame_p50_ms", "frame_p99_ms", "gif_encode_ms_per_frame"} <= replay.keys()
    env = _json("bench", "env", "--steps", "50", "--json")
    assert {"curve_steps_per_s", "curve_respawn_reset_ms", "speed_reload_reset_ms"} <= env.keys()


def test_bench_campaign_keys_and_the_same_aggregate_for_any_worker_count() -> None:
    one = _json("bench", "campaign", "--episodes", "4", "--jobs", "1", "--steps", "40", "--json")
    two = _json("bench", "campaign", "--episodes", "4", "--jobs", "2", "--steps", "40", "--json")
    keys = {"episodes_per_min", "startup_s", "startup_s_per_episode", "ray_start_s", "wall_s"}
    assert keys <= one.keys() and one["errors"] == 0 and two["errors"] == 0
    assert one["aggregate_sha"] == two["aggregate_sha"]
    assert one["episodes_per_min"] > 0 and two["startup_s"] > 0


def test_bench_soak_writes_its_figures(tmp_path) -> None:
    out = tmp_path / "soak.json"
    result = CliRunner().invoke(
        app, ["bench", "soak", "--ticks", "400", "--sample-every", "50", "--out", str(out)]
    )
    assert result.exit_code in (0, 1), result.output  # 1: a criterion failed (not asserted)
    doc = json.loads(out.read_text())
    assert doc["ticks"] == 400 and doc["episodes"] >= 1 and doc["seeds"][0] == 0
    assert doc["command"].startswith("asildrive ") and "commit" in doc
    assert doc["warmup_ticks"] == 50 and len(doc["samples"]) == 400 // 50 + 1
    for name in ("rss", "fds", "threads", "children", "tick_p99"):
        assert isinstance(doc[name]["pass"], bool), name
    assert doc["rss"]["max_deviation_pct"] >= 0 and doc["fds"]["end"] > 0
    assert doc["tick_p99"]["drift_ratio"] > 0 and isinstance(doc["pass"], bool)
    assert ("FAIL" in result.output) == (result.exit_code == 1)
