"""``asildrive world``: world maps (import a CARLA OpenDRIVE town)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out

world_app = typer.Typer(
    no_args_is_help=True, help="World maps: import a CARLA OpenDRIVE town or an OSM extract."
)


def register(app: typer.Typer) -> None:
    app.add_typer(world_app, name="world")


@world_app.command("import")
def world_import(
    out_net: Annotated[Path, typer.Option("--out", help="The SUMO network to write.")],
    opendrive: Annotated[Path | None, typer.Option(help="A CARLA OpenDRIVE town (.xodr).")] = None,
    osm: Annotated[
        Path | None, typer.Option(help="An OpenStreetMap extract (.osm); its buildings too.")
    ] = None,
) -> None:
    """Convert an OpenDRIVE town or an OpenStreetMap extract into a SUMO network (sidewalks,
    crossings, signals guessed where the map has none; an extract's buildings beside it)."""
    from asildrive.errors import UserError
    from asildrive.world.factory import import_map, import_osm_map

    if (opendrive is None) == (osm is None):
        raise UserError("give one map to import: --opendrive FILE.xodr or --osm FILE.osm")
    if osm is not None:
        path, buildings = import_osm_map(osm, out_net)
        out.print(f"wrote {path} and its buildings {buildings}")
        return
    path = import_map(opendrive, out_net)
    out.print(f"wrote {path}")
