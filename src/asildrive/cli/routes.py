"""``asildrive routes``: route sets for the benchmark (generate, list)."""

from __future__ import annotations

import os
import shlex
import sys
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out
from asildrive.cli.options import HostOpt, PortOpt, WorldOpt

routes_app = typer.Typer(no_args_is_help=True, help="Route sets for the benchmark.")

Town02Opt = Annotated[
    Path | None,
    typer.Option(
        "--town02", help="CARLA's Town02.xodr for the town02 routes (or $ASILDRIVE_TOWN02)."
    ),
]


def register(app: typer.Typer) -> None:
    app.add_typer(routes_app, name="routes")


@routes_app.command("generate")
def routes_generate(
    net: Annotated[
        str | None, typer.Option(help="A SUMO network (.net.xml), or town / town02.")
    ] = None,
    count: Annotated[int, typer.Option(min=1, max=500, help="Routes to make.")] = 24,
    seed: Annotated[int, typer.Option(help="Seed of the generator.")] = 0,
    out_file: Annotated[Path, typer.Option("--out", help="The route file to write.")] = Path(
        "routes.yaml"
    ),
    prefix: Annotated[str | None, typer.Option(help="Route name prefix (default: the net's).")] = (
        None
    ),
    town02: Town02Opt = None,
    world: WorldOpt = "sumo",
    xodr: Annotated[
        Path | None, typer.Option(help="--world carla: the map's OpenDRIVE (no server needed).")
    ] = None,
    map_name: Annotated[str, typer.Option("--map", help="--world carla: the map.")] = "Town02",
    host: HostOpt = None,
    port: PortOpt = None,
) -> None:
    """Seeded routes (300 m - 2 km, >= 3 junctions, every signal and stop junction crossed,
    the named hazards and weather families in turn), split into dev and test halves."""

    from asildrive.errors import UserError
    from asildrive.world.factory import (
        check_world,
        generate_carla_routes,
        generate_routes,
        make_world,
        network_file,
    )

    if world != "carla":
        check_world(world)
    if world == "carla":
        label = prefix if prefix is not None else f"carla_{map_name.lower()}_"
        routes = generate_carla_routes(
            count, seed, map_name, xodr=xodr, host=host, port=port, prefix=label
        )
        _write(routes, f"carla:{map_name}", out_file)
        return
    if net is None:
        raise UserError("give the network: --net FILE.net.xml, town or town02 (or --world carla)")
    with tempfile.TemporaryDirectory() as tmp:
        path = network_file(net, town02, Path(tmp))
        name = net if path is None or net == "town02" else _relative(Path(net), out_file)
        label = prefix if prefix is not None else (Path(net).name.split(".")[0] + "_")
        routes = generate_routes(make_world(net=path), count, seed, name, label)
    _write(routes, name, out_file)


def _write(routes: list, network: str, out_file: Path) -> None:
    """The route set file, with the command that made it."""
    import yaml

    from asildrive.world.route import routes_document

    command = "asildrive " + shlex.join(sys.argv[1:])
    doc = routes_document(routes, network, command)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    out_file.write_text(yaml.safe_dump(doc, sort_keys=False, width=100))
    out.print(f"wrote {len(routes)} routes to {out_file}")


@routes_app.command("list")
def routes_list(
    routes: Annotated[str, typer.Argument(help="A route set (town, town02:test) or FILE.yaml.")],
    town02: Town02Opt = None,
) -> None:
    """The routes of a set: split, length, junctions, hazards, weather."""
    from rich.table import Table

    from asildrive.world.factory import make_world, network_file
    from asildrive.world.route import select_routes

    chosen = select_routes([routes])
    table = Table("route", "split", "m", "junctions", "hazards", "weather", title=routes)
    with tempfile.TemporaryDirectory() as tmp:
        worlds: dict[str, object] = {}
        for r in chosen:
            if r.network not in worlds:
                worlds[r.network] = make_world(net=network_file(r.network, town02, Path(tmp)))
            plan = worlds[r.network].plan_route(r)
            hazards = ", ".join(h.kind for h in r.hazards) or "-"
            table.add_row(
                r.name,
                r.split,
                f"{plan.length_m:.0f}",
                str(len(plan.junctions)),
                hazards,
                r.weather,
            )
    out.print(table)


def _relative(net: Path, out_file: Path) -> str:
    """The network as the route file names it: relative to the file's folder."""
    return os.path.relpath(net.resolve(), out_file.resolve().parent)
