"""``asildrive world``: world maps (import a CARLA OpenDRIVE town)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out

world_app = typer.Typer(no_args_is_help=True, help="World maps: import a CARLA OpenDRIVE town.")


def register(app: typer.Typer) -> None:
    app.add_typer(world_app, name="world")


@world_app.command("import")
def world_import(
    opendrive: Annotated[Path, typer.Option(help="A CARLA OpenDRIVE town (.xodr).")],
    out_net: Annotated[Path, typer.Option("--out", help="The SUMO network to write.")],
) -> None:
    """Convert an OpenDRIVE town into a SUMO network (sidewalks, crossings, signals guessed)."""
    from asildrive.world.factory import import_map

    path = import_map(opendrive, out_net)
    out.print(f"wrote {path}")
