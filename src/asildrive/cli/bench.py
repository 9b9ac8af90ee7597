"""``asildrive bench``: benchmarks that print figures (decision, campaign, env, replay,
perception, sim, soak)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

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


@bench_app.command("soak")
def bench_soak(
    ticks: Annotated[int, typer.Option(min=100, help="Ticks in all, across episodes.")] = 100_000,
    seed: Annotated[int, typer.Option(help="Seed of the first episode (then +1 each).")] = 0,
    sample_every: Annotated[
        int | None, typer.Option(min=10, help="Ticks between samples (default: ticks / 200).")
    ] = None,
    trace: Annotated[bool, typer.Option(help="Write each episode's trace (then remove it).")] = (
        True
    ),
    out_file: Annotated[Path | None, typer.Option("--out", help="Write the figures as JSON.")] = (
        None
    ),
    as_json: JsonOpt = False,
) -> None:
    """Leaks and drift over many ticks in one process: RSS, file descriptors, threads, children
    and tick p99 after a warm-up; exit code 1 when a criterion fails."""
    from asildrive.bench.soak import soak

    if out_file is not None and out_file.is_dir():
        from asildrive.errors import UserError

        raise UserError(f"--out {out_file} is a folder; give a FILE.json")

    def show(sample: Any) -> None:  # a bench.soak.Sample
        if not as_json:
            out.print(
                f"tick {sample.tick:>7}  episodes {sample.episode:>4}  rss {sample.rss_mb:.1f} MB"
                f"  fds {sample.fds}  threads {sample.threads}  p99 {sample.p99_ms:.2f} ms",
                highlight=False,
            )

    figures = soak(ticks, seed, sample_every, trace, progress=show)
    if out_file is not None:
        out_file.parent.mkdir(parents=True, exist_ok=True)
        out_file.write_text(json.dumps(figures, indent=2) + "\n")
    if as_json:
        out.print_json(json.dumps({k: v for k, v in figures.items() if k != "samples"}))
    else:
        _soak_table(figures)
    if not figures["pass"]:
        raise typer.Exit(1)


def _soak_table(f: dict) -> None:
    def num(value: float | None, digits: int = 1) -> str:
        return "-" if value is None else f"{value:.{digits}f}"

    def verdict(ok: bool | None) -> str:
        return {True: "pass", False: "FAIL", None: "-"}[ok]

    rss, p99 = f["rss"], f["tick_p99"]
    table = Table(
        "criterion",
        "after warm-up",
        "end",
        "figure",
        "verdict",
        title=f"soak: {f['ticks']} ticks, {f['episodes']} episodes, warm-up {f['warmup_ticks']}",
    )
    table.add_row(
        "RSS [MB]",
        num(rss["after_warmup_mb"]),
        num(rss["end_mb"]),
        f"max deviation {num(rss['max_deviation_pct'], 2)} % (<= {rss['limit_pct']:.0f} %)",
        verdict(rss["pass"]),
    )
    for name in ("fds", "threads", "children"):
        c = f[name]
        table.add_row(
            name, str(c["after_warmup"]), str(c["end"]), f"max {c['max']}", verdict(c["pass"])
        )
    table.add_row(
        "tick p99 [ms]",
        num(p99["first_ms"], 2),
        num(p99["last_ms"], 2),
        f"drift x{num(p99['drift_ratio'], 2)} (<= {p99['limit']})",
        verdict(p99["pass"]),
    )
    out.print(table)
    out.print(f"{'pass' if f['pass'] else 'FAIL'}; commit {f['commit']}")
