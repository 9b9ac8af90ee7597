"""``asildrive replay`` and ``asildrive report``: an episode as frames, and as HTML."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import err, out


def register(app: typer.Typer) -> None:
    app.command("replay")(replay)
    app.command("report")(report)


def replay(
    run_dir: Annotated[Path, typer.Argument(help="A run folder (trace.jsonl, meta.json).")],
    out_file: Annotated[Path, typer.Option("--out", help="FILE.gif, FILE.mp4, or FILE.png.")],
    frame: Annotated[int | None, typer.Option(help="Write this tick as a PNG.")] = None,
    rule: Annotated[
        list[int] | None,
        typer.Option(
            help="Write the first tick where these rules fire together (repeatable) as a PNG."
        ),
    ] = None,
    start_s: Annotated[float | None, typer.Option("--from", help="Start time (s).")] = None,
    end_s: Annotated[float | None, typer.Option("--to", help="End time (s).")] = None,
    every: Annotated[int, typer.Option(min=1, help="Every N-th tick.")] = 1,
    size: Annotated[int, typer.Option(min=200, max=2000, help="Frame size (px).")] = 800,
) -> None:
    """Bird's-eye replay of an episode with the decision overlay."""
    from asildrive.replay.animate import write_animation, write_frame
    from asildrive.replay.run import first_tick_of_rules, load_run

    run = load_run(run_dir)
    for notice in run.notices:
        warn(notice)
    if rule and frame is None:
        frame = run.ticks[first_tick_of_rules(run, rule)]["tick"]
    if frame is not None:
        path = write_frame(run, frame, out_file, size, tuple(rule or ()))
    else:
        path = write_animation(run, out_file, start_s, end_s, every, size)
    out.print(f"wrote {path}")


def report(
    run_dir: Annotated[Path, typer.Argument(help="A run, campaign or benchmark folder.")],
    out_file: Annotated[Path | None, typer.Option("--out", help="The HTML file.")] = None,
) -> None:
    """One self-contained HTML report of an episode, or of a campaign."""
    from asildrive.report import write_report

    path = write_report(run_dir, out_file, warn=warn)
    out.print(f"wrote {path}")


def warn(text: str) -> None:
    """One line on stderr: what a damaged or unfinished input means for the output."""
    err.print(f"warning: {text}", markup=False, soft_wrap=True)
