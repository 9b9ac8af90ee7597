"""``asildrive benchmark``: drivers side by side on routes, with the CARLA Leaderboard's
metrics (see ``evaluation/benchmark``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out
from asildrive.cli.options import (
    AddressOpt,
    DetectorOpt,
    ExecutorOpt,
    HostOpt,
    JobsOpt,
    PerceptionOpt,
    PortOpt,
    YoloWeightsOpt,
    where,
)
from asildrive.cli.routes import Town02Opt


def register(app: typer.Typer) -> None:
    app.command("benchmark")(benchmark)


def benchmark(
    routes: Annotated[
        list[str],
        typer.Option(
            help="Route sets: town, town02, town:dev, town02:test, FILE.yaml (repeat or ,)."
        ),
    ],
    drivers: Annotated[
        str, typer.Option(help="Comma-separated drivers (asildrive drivers).")
    ] = "stack,behavior-normal,pdm-lite,idm",
    seeds: Annotated[int, typer.Option(min=1, max=1000, help="Seeds 0..N-1 of every route.")] = 1,
    out_dir: Annotated[Path, typer.Option("--out", help="The benchmark folder.")] = Path(
        "runs/benchmark"
    ),
    jobs: JobsOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
    town02: Town02Opt = None,
    policies: Annotated[
        Path | None, typer.Option(help="PPO policies (curve/ and speed/) of the RL drivers.")
    ] = None,
    trace: Annotated[bool, typer.Option("--trace", help="Keep every episode's trace.")] = False,
    host: HostOpt = None,
    port: PortOpt = None,
    perception: PerceptionOpt = "privileged",
    detector: DetectorOpt = "simulated",
    yolo_weights: YoloWeightsOpt = None,
) -> None:
    """Every driver on the same routes, seeds and worlds; benchmark.json and episodes.parquet."""
    from asildrive.evaluation.batch import check_executor
    from asildrive.evaluation.benchmark.run import run_benchmark
    from asildrive.perception.factory import PerceptionOptions, check_options
    from asildrive.world.route import select_routes

    check_executor(executor)
    sensing = check_options(PerceptionOptions(perception, detector, yolo_weights))
    chosen = select_routes(routes)
    names = [d.strip() for d in drivers.split(",") if d.strip()]
    batch = where(executor, jobs, address)
    provenance = _provenance()  # the commit the run starts on
    doc = run_benchmark(
        out_dir,
        chosen,
        names,
        seeds,
        where=batch,
        town02=town02,
        policies=policies,
        trace=trace,
        carla={"host": host, "port": port},
        perception=None if sensing.mode == "privileged" else sensing,
    )
    doc = {"provenance": provenance, **doc}
    (out_dir / "benchmark.json").write_text(json.dumps(doc, indent=2) + "\n")
    _print(doc)
    errors = sum(d["errors"] for d in doc["drivers"].values())
    out.print(f"benchmark.json and episodes.parquet in {out_dir}")
    if errors:
        out.print(f"{errors} episode(s) failed (see episodes.parquet)")
        raise typer.Exit(1)


def _print(doc: dict) -> None:
    from rich.table import Table

    table = Table(
        "driver",
        "DS 2.0",
        "95 % CI",
        "DS 2.1",
        "RC %",
        "success",
        "coll",
        "red",
        "stop",
        "km/h",
        title=f"{len(doc['routes'])} routes x {len(doc['seeds'])} seeds",
    )
    for name, d in doc["drivers"].items():
        ds, ci = d["driving_score"], d["driving_score"]["ci95"]
        inf = d["infractions"]
        table.add_row(
            name,
            _f(ds["mean"]),
            f"{ci[0]:.1f}-{ci[1]:.1f}" if ci else "-",
            _f(d["driving_score_lb21"]["mean"]),
            _f(d["route_completion"]["mean"]),
            _f(d["success_rate"]["mean"], 2),
            str(inf["pedestrian"] + inf["vehicle"] + inf["static"]),
            str(inf["red_light"]),
            str(inf["stop_sign"]),
            _f(d["mean_speed_kmh"]["mean"]),
        )
    out.print(table)


def _f(value: float | None, digits: int = 1) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _provenance() -> dict:
    """The command and the commit a committed result was made with."""
    import shlex
    import subprocess
    import sys

    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10, check=True
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = None
    return {"command": "asildrive " + shlex.join(sys.argv[1:]), "commit": commit}
