"""``asildrive fuzz``: search the scenario templates' parameters for infractions, shrink each
distinct failure to a minimal scenario YAML (see ``evaluation/fuzz``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out
from asildrive.cli.options import AddressOpt, ExecutorOpt, JobsOpt, where
from asildrive.errors import UserError


def register(app: typer.Typer) -> None:
    app.command("fuzz")(fuzz)


def fuzz(
    budget: Annotated[int, typer.Option(help="Search episodes, >= 1 (shrinking runs extra).")],
    out_dir: Annotated[Path, typer.Option("--out", help="The fuzz folder.")],
    seed: Annotated[int, typer.Option(help="Seed of the search.")] = 0,
    search: Annotated[
        str, typer.Option(help="guided (driving-quality score, novelty) or uniform sampling.")
    ] = "guided",
    templates: Annotated[
        str | None,
        typer.Option(help="Comma-separated scenario templates (default: every shipped one)."),
    ] = None,
    steps: Annotated[
        int | None, typer.Option(help="Cap every episode at this many ticks (>= 10).")
    ] = None,
    shrink_budget: Annotated[
        int, typer.Option(min=0, max=200, help="Shrinking episodes at most per failure.")
    ] = 24,
    net: Annotated[Path | None, typer.Option(help="Another SUMO network (.net.xml).")] = None,
    jobs: JobsOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """Fuzz the scenario templates for Leaderboard infractions; fuzz.json and findings/."""
    from asildrive.cli.benchmark import _provenance
    from asildrive.evaluation.fuzz.run import DEFAULT_TEMPLATES, check_templates, run_fuzz

    if budget < 1:
        raise UserError(f"--budget must be at least 1, got {budget}")
    if steps is not None and steps < 10:
        raise UserError(f"--steps must be at least 10, got {steps}")
    chosen = check_templates(templates.split(",") if templates else DEFAULT_TEMPLATES)
    batch = where(executor, jobs, address)
    doc = run_fuzz(
        out_dir,
        budget=budget,
        seed=seed,
        search=search,
        templates=chosen,
        where=batch,
        steps=steps,
        net=net,
        progress=not as_json,
        shrink_budget=shrink_budget,
        provenance=_provenance(),
    )
    s = doc["summary"]
    if as_json:
        import json

        out.print_json(json.dumps(s))
        return
    out.print(
        f"{s['episodes']} episodes ({search}), {s['failing_episodes']} failing, "
        f"{s['distinct_failures']} distinct failure(s); {s['shrink_episodes']} shrinking "
        f"episode(s); {doc['timing']['episodes_per_min']} episodes/min"
    )
    for f in doc["distinct_failures"]:
        changed = ", ".join(f"{k}={v}" for k, v in f["shrunk"]["changed"].items()) or "-"
        out.print(f"  {f['key']}  ({f['episodes']} ep)  {changed}")
    out.print(f"fuzz.json and findings/ in {out_dir}")
    if s["errors"]:
        out.print(f"{s['errors']} episode(s) failed (see fuzz.json)")
        raise typer.Exit(1)
