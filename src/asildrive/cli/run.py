"""``asildrive scenarios`` and ``asildrive run``: closed-loop episodes in the embedded world."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Column, Table

from asildrive.cli.app import out
from asildrive.cli.options import (
    DetectorOpt,
    HostOpt,
    PerceptionOpt,
    PortOpt,
    WorldOpt,
    YoloWeightsOpt,
)


def register(app: typer.Typer) -> None:
    app.command("scenarios")(scenarios)
    app.command("drivers")(drivers)
    app.command("run")(run)


def scenarios() -> None:
    """List the scenarios: random and the named templates."""
    from asildrive.world.scenario import load_scenario, scenario_names

    table = Table("weather", "hazard", "description")
    table.columns.insert(0, Column("scenario", no_wrap=True))
    for name in scenario_names():
        sc = load_scenario(name, 0)
        table.add_row(
            name,
            "drawn from the seed" if name == "random" else sc.weather,
            sc.hazard,
            sc.description,
        )
    out.print(table)


def drivers() -> None:
    """List the drivers (``run --driver NAME``): the decision stack and its variants."""
    from asildrive.drivers.registry import DRIVERS

    table = Table(Column("driver", no_wrap=True), "what it is")
    for name, entry in DRIVERS.items():
        table.add_row(name, entry.summary)
    out.print(table)


def run(
    out_dir: Annotated[
        Path, typer.Option("--out", help="Folder for trace.jsonl and summary.json.")
    ],
    scenario: Annotated[str, typer.Option(help="random, a template name, or a .yaml file.")] = (
        "random"
    ),
    seed: Annotated[int, typer.Option(help="Seed of the episode (first of a campaign).")] = 0,
    weather: Annotated[str | None, typer.Option(help="Override the weather preset.")] = None,
    driver: Annotated[str, typer.Option(help="A driver (asildrive drivers lists them).")] = (
        "stack"
    ),
    strategy: Annotated[str, typer.Option(help="The stack's control strategy.")] = "base",
    steps: Annotated[int | None, typer.Option(min=1, help="Ticks (default: the scenario's).")] = (
        None
    ),
    net: Annotated[Path | None, typer.Option(help="Another SUMO network (.net.xml).")] = None,
    world: WorldOpt = "sumo",
    host: HostOpt = None,
    port: PortOpt = None,
    episodes: Annotated[int, typer.Option(min=1, help="Run K seeds (a campaign).")] = 1,
    jobs: Annotated[
        int | None, typer.Option(min=1, help="Worker processes (default: all cores).")
    ] = None,
    executor: Annotated[
        str, typer.Option(help="Where a campaign runs: local (processes) or ray.")
    ] = "local",
    address: Annotated[
        str | None, typer.Option(help="A Ray cluster to join (--executor ray).")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
    with_report: Annotated[bool, typer.Option("--report", help="Write report.html too.")] = False,
    policy: Annotated[
        list[Path] | None,
        typer.Option(help="A train folder or policy.npz (repeatable; default: results/policies)."),
    ] = None,
    perception: PerceptionOpt = "privileged",
    detector: DetectorOpt = "simulated",
    yolo_weights: YoloWeightsOpt = None,
    record_sensors: Annotated[
        bool,
        typer.Option(
            "--record-sensors",
            help="Sensor mode: keep each tick's camera JPEG and LiDAR cloud in sensors/.",
        ),
    ] = False,
) -> None:
    """Drive closed-loop episodes in the embedded SUMO world (or on a CARLA server, --world
    carla) with a driver (default: the stack)."""
    from asildrive.control.rl_strategies import resolve_policies
    from asildrive.evaluation.campaign import run_campaign
    from asildrive.perception.factory import PerceptionOptions

    result = run_campaign(
        out_dir,
        scenario,
        seed,
        episodes,
        weather=weather,
        strategy=strategy,
        driver=driver,
        jobs=jobs,
        executor=executor,
        address=address,
        steps=steps,
        net=net,
        progress=not as_json,
        policies=resolve_policies(policy) if policy else None,
        perception=PerceptionOptions(perception, detector, yolo_weights, record_sensors),
        backend=world,
        host=host,
        port=port,
    )
    report_path = None
    if with_report:
        from asildrive.report import write_report

        report_path = write_report(out_dir)
    if as_json:
        data = result.summaries[0] if episodes == 1 else result.aggregate
        out.print_json(json.dumps(data))
        return
    result.print_table(out)
    if report_path is not None:
        out.print(f"report: {report_path}")
    if result.aggregate.get("errors"):
        raise typer.Exit(1)  # the table's last line says how many failed
