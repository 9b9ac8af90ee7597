"""``asildrive rules``: check, list, generate, accept and cover the common-sense rule base."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from asildrive.cli.app import err, out
from asildrive.cli.options import (
    AttemptsOpt,
    BaseUrlOpt,
    JsonOpt,
    ModelOpt,
    ProviderOpt,
    RecordingOpt,
    ReviewerOpt,
    TimeoutOpt,
    chosen_provider,
    reviewer_name,
)
from asildrive.errors import UserError

rules_app = typer.Typer(no_args_is_help=True, help="The common-sense rule base.")


def register(app: typer.Typer) -> None:
    app.add_typer(rules_app, name="rules")


def _rule_paths(files: list[Path] | None) -> list[Path]:
    from asildrive.knowledge.rules import default_rule_files

    if not files:
        return default_rule_files()
    paths: list[Path] = []
    for f in files:
        if f.is_dir():
            paths += sorted(f.glob("*.yaml"))
        elif f.exists():
            paths.append(f)
        else:
            raise UserError(f"no such rules file: {f}")
    if not paths:
        raise UserError(f"no .yaml rule files in {', '.join(map(str, files))}")
    return paths


@rules_app.command("check")
def rules_check(
    files: Annotated[
        list[Path] | None, typer.Argument(help="Rule files or folders (default: the shipped base).")
    ] = None,
) -> None:
    """Validate rules (fields, actions, ids, expressions) and run every rule's examples."""
    from asildrive.knowledge.rules import check_rule_files

    paths = _rule_paths(files)
    rules, problems = check_rule_files(paths)
    for problem in problems:
        out.print(str(problem), markup=False, soft_wrap=True)
    if problems:
        err.print(f"{len(problems)} problem(s) in {len(paths)} file(s)")
        raise typer.Exit(1)
    examples = sum(len(r.fires) + len(r.quiet) for r in rules)
    out.print(f"{len(rules)} rules OK in {len(paths)} file(s); {examples} examples behave")


@rules_app.command("list")
def rules_list(
    files: Annotated[list[Path] | None, typer.Argument(help="Rule files or folders.")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Show the rules: id, category, severity, action, rationale."""
    from asildrive.knowledge.rules import RuleBaseError, load_rules

    try:
        rules = sorted(load_rules(_rule_paths(files)), key=lambda r: r.id)
    except RuleBaseError as exc:
        raise UserError(f"{exc.problems[0]} (run 'asildrive rules check')") from None
    if as_json:
        rows = [
            {
                "id": r.id,
                "name": r.name,
                "category": r.category.value,
                "severity": r.severity.value,
                "condition": r.condition,
                "action": {"type": r.action.type, **r.action.params},
                "rationale": r.rationale,
            }
            for r in rules
        ]
        out.print_json(json.dumps(rows))
        return
    table = Table("id", "category", "severity", "action", "rationale", title=f"{len(rules)} rules")
    for r in rules:
        params = " ".join(f"{k}={v}" for k, v in r.action.params.items())
        table.add_row(
            str(r.id),
            r.category.value,
            r.severity.value,
            f"{r.action.type} {params}".strip(),
            r.rationale,
        )
    out.print(table)


@rules_app.command("generate")
def rules_generate(
    provider: ProviderOpt = None,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    recording: RecordingOpt = None,
    category: Annotated[str | None, typer.Option(help="One category (default: all).")] = None,
    count: Annotated[int, typer.Option(min=1, max=50, help="Rules asked for.")] = 10,
    out_file: Annotated[Path, typer.Option("--out", help="The candidates file.")] = Path(
        "rules_candidates.yaml"
    ),
    attempts: AttemptsOpt = 3,
    timeout: TimeoutOpt = 120.0,
) -> None:
    """Ask an LLM for candidate rules; keep the executable ones, list the dropped with reasons."""
    from asildrive.knowledge.rules import default_rule_files
    from asildrive.refinement import show
    from asildrive.refinement.providers import default_provider
    from asildrive.refinement.rulegen import generate, write_candidates

    name = provider or default_provider()
    name = "replay" if provider is None and name == "offline" else name  # no offline rules
    chosen = chosen_provider(name, model, base_url, recording, timeout)
    mapped, info = generate(
        chosen, default_rule_files(), category=category, count=count, attempts=attempts
    )
    path = write_candidates(mapped, info, out_file)
    show.mapped(mapped, out)
    out.print(
        f"wrote {path}; review it, then: asildrive rules accept {path}",
        markup=False,
        soft_wrap=True,
    )


@rules_app.command("accept")
def rules_accept(
    candidates: Annotated[Path, typer.Argument(help="A reviewed 'rules generate' file.")],
    into: Annotated[
        Path | None, typer.Option(help="The rule folder (default: the shipped base).")
    ] = None,
    reviewer: ReviewerOpt = None,
) -> None:
    """Merge reviewed candidates into the rule base, after 'rules check' passes on both."""
    from asildrive.knowledge.rules import default_rule_files
    from asildrive.refinement.rulegen import accept

    folder = into or default_rule_files()[0].parent
    result = accept(candidates, folder, reviewer_name(reviewer))
    for problem in result.problems:
        out.print(str(problem), markup=False, soft_wrap=True)
    if result.problems:
        err.print(f"{len(result.problems)} problem(s): nothing merged")
        raise typer.Exit(1)
    files = ", ".join(str(f) for f in result.files)
    out.print(
        f"merged rules {', '.join(map(str, result.ids))} into {files}", markup=False, soft_wrap=True
    )


@rules_app.command("coverage")
def rules_coverage(
    run_dirs: Annotated[list[Path], typer.Argument(help="Run or campaign folders.")],
    as_json: JsonOpt = False,
) -> None:
    """Which rules fired how often across runs, and why the rest did not."""
    from asildrive.evaluation.coverage import rule_coverage

    report = rule_coverage(run_dirs)
    if as_json:
        out.print_json(json.dumps(report))
        return
    out.print(
        f"{report['fired']} of {report['rules']} rules fired "
        f"({report['coverage']:.0%}) across {report['episodes']} episode(s)"
    )
    table = Table("rule", "category", "fired", "reason if never")
    for row in report["per_rule"]:
        table.add_row(str(row["id"]), row["category"], str(row["count"]), row.get("reason", ""))
    out.print(table)
