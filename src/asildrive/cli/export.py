"""``asildrive export``: a run folder in the field's log formats."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out
from asildrive.errors import UserError

FORMATS = ("mcap",)


def register(app: typer.Typer) -> None:
    app.command("export")(export)


def export(
    run_dir: Annotated[Path, typer.Argument(help="A run folder (trace.jsonl, meta.json).")],
    out_file: Annotated[Path, typer.Option("--out", help="The file to write (FILE.mcap).")],
    fmt: Annotated[str, typer.Option("--format", help="mcap (Foxglove).")] = "mcap",
) -> None:
    """An episode as a log Foxglove opens (MCAP: scene, ego pose, decisions, commands)."""
    if fmt not in FORMATS:
        raise UserError(f"unknown format {fmt!r} (choose from: {', '.join(FORMATS)})")
    from asildrive.export.mcap import export_mcap

    start = time.perf_counter()
    written = export_mcap(run_dir, out_file)
    seconds = time.perf_counter() - start
    out.print(
        f"wrote {out_file}: {written['ticks']} ticks, {written['messages']} messages, "
        f"{written['bytes'] / 1e6:.2f} MB in {seconds:.2f} s"
    )
