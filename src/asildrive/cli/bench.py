"""``asildrive bench``: benchmarks that print figures (decision, campaign, env, replay,
perception, sim)."""

from __future__ import annotations

import json
from typing import Annotated

import typer
from rich.table import Table

from asildrive.cli.app import out
from asildrive.cli.options import JsonOpt

bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks that print figures.")


def register(app: typer.Typer) -> None:
    app.add_typer(bench_app, name="bench")


@bench_app.command("decision")
def bench_decision(
    states: Annotated[int, typer.Option(min=100, help="Number of varied states.")] = 10_000,
    seed: Annotated[int, typer.Option(help="Seed of the state generator.")] = 0,
    as_json: JsonOpt = False,
) -> None:
    """Latency of one full decision tick: rules, four agents, orchestrator, PID, clamp."""
    from asildrive.bench.decision import bench_decision as run

    figures = run(states, seed)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title=f"decision tick over {int(figures['ticks'])} states")
    for key in ("p50_ms", "p99_ms", "max_ms", "mean_ms"):
        table.add_row(key, f"{figures[key]:.3f}")
    table.add_row("ticks_per_s", f"{figures['ticks_per_s']:.0f}")
    out.print(table)


@bench_app.command("campaign")
def bench_campaign(
    episodes: Annotated[int, typer.Option(min=2, help="Random episodes (seeds 0..N-1).")] = 200,
    jobs: Annotated[int, typer.Option(min=1, help="Workers.")] = 2,
    executor: Annotated[str, typer.Option(help="local (processes) or ray.")] = "local",
    steps: Annotated[int | None, typer.Option(min=1, help="Ticks per episode.")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Episodes per minute of a campaign on the batch executor, start-up apart."""
    from asildrive.bench.campaign import bench_campaign as run_bench
    from asildrive.evaluation.batch import check_executor

    check_executor(executor)
    figures = run_bench(episodes, jobs, executor, steps)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title=f"campaign on {executor}, {jobs} worker(s)")
    for key, value in figures.items():
        table.add_row(key, value if isinstance(value, str) else f"{value:.2f}")
    out.print(table)


@bench_app.command("env")
def bench_env(
    steps: Annotated[int, typer.Option(min=50, help="Environment steps to time.")] = 1000,
    as_json: JsonOpt = False,
) -> None:
    """RL environments: reset time (reload vs respawn) and environment steps per second."""
    from asildrive.bench.env import bench_env as run_bench

    figures = run_bench(steps)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="RL environments")
    for key, value in figures.items():
        table.add_row(key, f"{value:.1f}")
    out.print(table)


@bench_app.command("replay")
def bench_replay(
    frames: Annotated[int, typer.Option(min=10, help="Frames to time.")] = 200,
    as_json: JsonOpt = False,
) -> None:
    """Milliseconds per 800x800 replay frame, with encoding timed separately."""
    from asildrive.bench.replay import bench_replay as run_bench

    figures = run_bench(frames)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="replay frames (800 x 800)")
    for key, value in figures.items():
        table.add_row(key, f"{value:.2f}")
    out.print(table)


@bench_app.command("perception")
def bench_perception(
    ticks: Annotated[int, typer.Option(min=20, help="Ticks per bench episode.")] = 300,
    as_json: JsonOpt = False,
) -> None:
    """Sensor mode per tick: rendering the camera and LiDAR, and perception, timed apart."""
    from asildrive.bench.perception import bench_perception as run_bench

    figures = run_bench(ticks)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="sensor perception per tick")
    for key, value in figures.items():
        table.add_row(key, f"{value:.2f}")
    out.print(table)


@bench_app.command("sim")
def bench_sim(
    ticks: Annotated[int, typer.Option(min=50, help="Ticks to time.")] = 2000,
    seed: Annotated[int, typer.Option(help="Seed.")] = 0,
    as_json: JsonOpt = False,
) -> None:
    """Closed-loop ticks/s (world + perception + stack + PID + trace) vs bare SUMO steps/s."""
    from asildrive.bench.sim import bench_sim as run_bench

    figures = run_bench(ticks, seed)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="closed loop on one core")
    for key, value in figures.items():
        table.add_row(key, f"{value:.1f}" if isinstance(value, float) else str(value))
    out.print(table)
