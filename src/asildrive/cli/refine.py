"""``asildrive refine``: the offline LLM loop (summarize, propose, review, history, loop)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from asildrive.cli.app import out
from asildrive.cli.options import (
    AttemptsOpt,
    BaseUrlOpt,
    JsonOpt,
    ModelOpt,
    ProviderOpt,
    RecordingOpt,
    ReviewerOpt,
    StepsOpt,
    TimeoutOpt,
    VersionsDir,
    chosen_provider,
    reviewer_name,
)
from asildrive.defaults import EPISODE_TICKS
from asildrive.errors import UserError

refine_app = typer.Typer(no_args_is_help=True, help="The offline LLM loop (never at run time).")


def register(app: typer.Typer) -> None:
    app.add_typer(refine_app, name="refine")


@refine_app.command("summarize")
def refine_summarize(
    train_dir: Annotated[Path, typer.Argument(help="An 'asildrive train' output folder.")],
    out_file: Annotated[Path | None, typer.Option("--out", help="The summary JSON.")] = None,
    last: Annotated[int, typer.Option(min=1, help="Summarise the last N episodes.")] = 200,
) -> None:
    """The paper's summary of logged training episodes, as JSON."""
    from asildrive.refinement.summary import write_summary

    path = write_summary(train_dir, out_file, last)
    out.print(path.read_text(), markup=False, soft_wrap=True)
    out.print(f"wrote {path}")


@refine_app.command("propose")
def refine_propose(
    summary: Annotated[Path, typer.Argument(help="A 'refine summarize' JSON file.")],
    provider: ProviderOpt = None,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    recording: RecordingOpt = None,
    out_file: Annotated[
        Path | None, typer.Option("--out", help="The proposal (default: beside the summary).")
    ] = None,
    reward: Annotated[
        str | None, typer.Option(help="The current version (default: the summary's).")
    ] = None,
    versions_dir: VersionsDir = Path("reward_versions"),
    attempts: AttemptsOpt = 3,
    timeout: TimeoutOpt = 120.0,
) -> None:
    """Ask for a critique of the summary (the paper's prompt); writes a proposal to review."""
    from asildrive.refinement import show
    from asildrive.refinement.propose import propose
    from asildrive.refinement.review import load_review

    chosen = chosen_provider(provider, model, base_url, recording, timeout)
    path = propose(
        summary, chosen, out=out_file, reward=reward, search=(versions_dir,), attempts=attempts
    )
    review = load_review(path)
    show.review(review, out)
    out.print(f"wrote {path}; next: asildrive refine review {path}", markup=False, soft_wrap=True)


def _decide(review: Any, edits: dict[str, float]) -> Any:
    """Ask the engineer: approve, edit or reject."""
    from asildrive.refinement import show
    from asildrive.refinement.review import Decision, edited, parse_edits

    choice = ""
    while choice not in ("approve", "edit", "reject"):
        answer = typer.prompt("approve, edit or reject?").strip().lower()
        choice = {"a": "approve", "e": "edit", "r": "reject"}.get(answer, answer)
    if choice == "reject":
        return Decision("reject", reason=typer.prompt("reason", default="", show_default=False))
    if choice == "edit":
        for group, _old, new in edited(review, edits).weight_rows():
            value = typer.prompt(f"  {group}", default=new, type=float)
            if value != new:
                edits[group] = value
        more = typer.prompt("  TERM.PARAM=VALUE ... (empty: none)", default="", show_default=False)
        edits |= parse_edits(more.split())
        show.review(edited(review, edits), out)
        if not typer.confirm("approve this?"):
            return Decision("reject", edits, "rejected after editing")
    return Decision("approve", edits)


@refine_app.command("review")
def refine_review(
    proposal: Annotated[Path, typer.Argument(help="A 'refine propose' file.")],
    approve: Annotated[bool, typer.Option("--approve", help="Approve (for scripts).")] = False,
    reject: Annotated[bool, typer.Option("--reject", help="Reject (for scripts).")] = False,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="Edit before approving: GROUP=W or TERM.PARAM=V (repeatable)."),
    ] = None,
    reason: Annotated[str, typer.Option(help="Why (recorded with a rejection).")] = "",
    reviewer: ReviewerOpt = None,
    versions_dir: VersionsDir = Path("reward_versions"),
) -> None:
    """The human gate: show the change, then approve / edit / reject; approval writes a version."""
    from asildrive.refinement import show
    from asildrive.refinement.review import Decision, edited, load_review, parse_edits

    if approve and reject:
        raise UserError("give --approve or --reject, not both")
    review = load_review(proposal)
    edits = parse_edits(set_ or [])
    show.review(edited(review, edits), out)
    if approve or reject:
        decision = Decision("approve" if approve else "reject", edits, reason)
    else:
        decision = _decide(review, edits)
    _apply(review, decision, reviewer_name(reviewer), versions_dir)


def _apply(review: Any, decision: Any, reviewer: str, versions_dir: Path) -> None:
    from asildrive.refinement.review import approve, reject

    if decision.verdict != "approve":
        reject(review, reviewer, versions_dir, decision.reason)
        out.print(
            f"rejected: nothing written (recorded in {versions_dir}/reviews.jsonl)",
            markup=False,
            soft_wrap=True,
        )
        return
    path = approve(review, reviewer, versions_dir, decision.edits)
    out.print(f"approved: wrote {path} (parent {review.parent.name})", markup=False, soft_wrap=True)
    out.print(
        f"next: asildrive train --controller curve --reward {path.stem} "
        f"--versions-dir {versions_dir} --out runs/{path.stem}",
        markup=False,
        soft_wrap=True,
    )


@refine_app.command("history")
def refine_history(
    versions_dir: VersionsDir = Path("reward_versions"),
    as_json: JsonOpt = False,
) -> None:
    """The lineage of reward versions: v0 -> v1 -> ..., and every approved one with provenance."""
    from asildrive.refinement import show
    from asildrive.refinement.lineage import history

    data = history((versions_dir,))
    if as_json:
        out.print_json(json.dumps(data))
        return
    show.history(data, out)


@refine_app.command("loop")
def refine_loop(
    train_dir: Annotated[Path, typer.Argument(help="The train folder to start from.")],
    iterations: Annotated[int, typer.Option(min=1, max=20, help="Rounds.")] = 1,
    provider: ProviderOpt = None,
    model: ModelOpt = None,
    base_url: BaseUrlOpt = None,
    recording: RecordingOpt = None,
    approve: Annotated[
        bool, typer.Option("--approve", help="Approve every proposal unseen (scripts only).")
    ] = False,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Where to train (default: beside TRAIN_DIR).")
    ] = None,
    episodes: Annotated[
        int | None, typer.Option(min=1, help="Episodes per retraining (default: TRAIN_DIR's).")
    ] = None,
    steps: StepsOpt = EPISODE_TICKS,
    reviewer: ReviewerOpt = None,
    versions_dir: VersionsDir = Path("reward_versions"),
    timeout: TimeoutOpt = 120.0,
) -> None:
    """summarize -> propose -> review -> train -> evaluate, K rounds; before/after figures."""
    from asildrive.refinement import show
    from asildrive.refinement.loop import LoopSettings, run_loop
    from asildrive.refinement.review import Decision

    def decide(review: Any) -> Any:
        show.review(review, out)
        return Decision("approve") if approve else _decide(review, {})

    if not train_dir.is_dir():
        raise UserError(f"no such train folder: {train_dir}")
    chosen = chosen_provider(provider, model, base_url, recording, timeout)
    settings = LoopSettings(
        out_dir or train_dir.parent, versions_dir, reviewer_name(reviewer), episodes, steps
    )
    run_loop(train_dir, iterations, chosen, decide, settings, lambda r: show.loop_round(r, out))
