"""``asildrive perception``: sensor perception datasets (camera frames with YOLO labels)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out

perception_app = typer.Typer(no_args_is_help=True, help="Sensor perception: datasets.")


def register(app: typer.Typer) -> None:
    app.add_typer(perception_app, name="perception")


@perception_app.command("dataset")
def perception_dataset(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for images/, labels/, data.yaml.")],
    scenario: Annotated[str, typer.Option(help="random, a template name, or a .yaml file.")] = (
        "random"
    ),
    seed: Annotated[int, typer.Option(help="First seed.")] = 0,
    episodes: Annotated[int, typer.Option(min=1, help="Episodes (seeds) to drive.")] = 1,
    steps: Annotated[int, typer.Option(min=1, help="Ticks per episode.")] = 400,
    every: Annotated[int, typer.Option(min=1, help="Keep every N-th tick's frame.")] = 10,
) -> None:
    """Camera frames with YOLO-format labels from the embedded world (to train YOLO11)."""
    from asildrive.evaluation.dataset import export_dataset

    result = export_dataset(out_dir, scenario, seed, episodes, steps, every)
    boxes = ", ".join(f"{k} {v}" for k, v in result.labels.items())
    out.print(f"{result.frames} frames ({boxes}) -> {result.out_dir / 'data.yaml'}", soft_wrap=True)
