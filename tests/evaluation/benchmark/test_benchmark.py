"""The route benchmark (issue 14): a route episode ends at its goal with the Leaderboard's
record, the same drivers, routes and seeds give the same benchmark.json, a rerun drives
nothing, and the CLI refuses mistakes in one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.errors import UserError
from asildrive.evaluation.batch import Where
from asildrive.evaluation.benchmark.run import RouteJob, drive_route, run_benchmark
from asildrive.evaluation.table import read_episodes
from asildrive.perception.factory import PerceptionOptions
from asildrive.world.route import select_routes
from support import SHORT_ROUTE

ROUTES = SHORT_ROUTE


@pytest.fixture(scope="module")
def routes(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("routes") / "short.yaml"
    path.write_text(ROUTES)
    return path


def _run(routes: Path, out: Path) -> dict:
    run_benchmark(
        out,
        select_routes([str(routes)]),
        ["behavior-normal"],
        1,
        where=Where(workers=1),
        progress=False,
    )
    return json.loads((out / "benchmark.json").read_text())


def test_a_route_episode_and_the_same_benchmark_twice(routes: Path, tmp_path: Path) -> None:
    first = _run(routes, tmp_path / "a")
    summary = json.loads(
        (
            tmp_path / "a" / "episodes" / "behavior-normal" / "short_seed0" / "summary.json"
        ).read_text()
    )
    record = summary["route"]
    assert record["status"] == "completed" and record["completion_pct"] == 100.0
    assert 300.0 < record["length_m"] < 330.0 and len(record["min_speed_pct"]) == 4
    assert summary["driving_score"] == round(record["driving_score_20"] / 100.0, 4)
    assert summary["hazard"]["kind"] == "red_light" and summary["driver"] == "behavior-normal"
    ticks = summary["decisions"]  # a baseline: every tick its own, its one advice the slowest
    steps = summary["steps"]
    assert ticks["ticks"] == steps and ticks["by_cascade"] == {"driver": steps}
    assert ticks["by_reason"] == {"driver": steps}
    assert ticks["slowest_agent"] == {"behavior-normal": steps}
    assert 0 < ticks["standing_ticks"] < steps  # it stood at the red light, then drove on
    assert ticks["standing_by_reason"] == {"driver": ticks["standing_ticks"]}
    assert ticks["speed_lost_kmh_s"]["driver"] > 0
    assert first == _run(routes, tmp_path / "b")
    d = first["drivers"]["behavior-normal"]
    assert d["episodes"] == 1 and d["errors"] == 0 and d["route_completion"]["mean"] == 100.0
    for key in ("driving_score", "driving_score_lb21", "success_rate", "min_speed_ratio"):
        assert set(d[key]) == {"mean", "ci95"}, key
    assert set(d["infractions_per_km_all"]) == {"mean", "ci95"} and "vehicle" in d["infractions"]
    assert d["decisions"]["episodes"] == 1 and d["decisions"]["ticks"] == steps
    assert d["decisions"]["by_cascade"] == {"driver": 1.0}
    assert [r["reason"] for r in d["decisions"]["top_by_ticks"]] == ["driver"]
    rows = read_episodes(tmp_path / "a" / "episodes.parquet")
    assert [r["key"] for r in rows] == ["behavior-normal/short_seed0"]
    mtime = tmp_path / "a" / "episodes" / "behavior-normal" / "short_seed0" / "summary.json"
    before = mtime.stat().st_mtime_ns
    assert _run(routes, tmp_path / "a") == first  # resumed: nothing driven again
    assert mtime.stat().st_mtime_ns == before
    edited = routes.parent / "edited.yaml"
    edited.write_text(routes.read_text().replace("weather: ClearNoon", "weather: WetNoon"))
    with pytest.raises(UserError, match="holds another campaign"):  # an edited route
        run_benchmark(
            tmp_path / "a",
            select_routes([str(edited)]),
            ["behavior-normal"],
            1,
            where=Where(workers=1),
            progress=False,
        )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--routes", "nowhere"], "unknown route set 'nowhere'"),
        (["--routes", "town", "--drivers", "nobody"], "unknown driver 'nobody'"),
        (["--routes", "town:eval"], "unknown split 'eval'"),
        (["--routes", "town", "--perception", "lidar"], "unknown perception 'lidar'"),
        (["--routes", "town", "--perception", "sensor", "--detector", "x"], "unknown detector"),
    ],
)
def test_cli_mistakes_are_one_line(tmp_path: Path, args: list[str], message: str) -> None:
    result = CliRunner().invoke(app, ["benchmark", *args, "--out", str(tmp_path / "b")])
    assert result.exit_code == 2 and message in result.output
    assert "Traceback" not in result.output


def test_a_sensor_mode_route_episode_perceives_through_the_sensors(
    routes: Path, tmp_path: Path
) -> None:
    """``benchmark --perception sensor``: the route's episode perceives through the camera and
    the LiDAR (its first 200 ticks here: sensor mode renders every tick), which its summary and
    trace say."""
    route = select_routes([str(routes)])[0]
    job = RouteJob(
        route, 0, "stack", tmp_path / "ep", None, trace=True, steps=200,
        perception=PerceptionOptions("sensor"),
    )  # fmt: skip
    summary = drive_route(job)
    assert summary["perception"] == "sensor" and summary["steps"] == 200
    lines = (tmp_path / "ep" / "trace.jsonl").read_text().splitlines()
    assert len(lines) == 200 and all('"sensor"' in line for line in lines[1:])
    assert summary["collisions"]["total"] == 0
