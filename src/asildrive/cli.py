"""``asildrive``: the one command, thin over the packages.

Every user mistake (a missing file, malformed YAML, an unknown name) ends in one line on stderr
naming the problem (and the valid choices) and exit code 2; a rule base with problems lists each
as ``file:line: message`` and exits 1. No traceback reaches the user for an input mistake.
"""

from __future__ import annotations

import contextlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.table import Column, Table

from asildrive.defaults import EPISODE_TICKS
from asildrive.errors import UserError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="asildrive: a multi-agent, ASIL-prioritised driving stack (research code).",
)
rules_app = typer.Typer(no_args_is_help=True, help="The common-sense rule base.")
bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks that print figures.")
world_app = typer.Typer(no_args_is_help=True, help="World maps: import a CARLA OpenDRIVE town.")
app.add_typer(rules_app, name="rules")
app.add_typer(bench_app, name="bench")
app.add_typer(world_app, name="world")

out = Console(highlight=False)
err = Console(stderr=True, highlight=False)


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Turn input mistakes into one line on stderr and exit code 2."""
    try:
        yield
    except (UserError, FileNotFoundError) as exc:
        err.print(f"error: {exc}", markup=False, soft_wrap=True)
        raise typer.Exit(2) from None
    except UnicodeDecodeError as exc:  # a user's file that is not text, not named by its reader
        err.print(f"error: not a text file (byte {exc.start} is not UTF-8)", soft_wrap=True)
        raise typer.Exit(2) from None


# --------------------------------------------------------------------------------- rules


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

    with user_errors():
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
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Show the rules: id, category, severity, action, rationale."""
    from asildrive.knowledge.rules import RuleBaseError, load_rules

    with user_errors():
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

    with user_errors():
        name = provider or default_provider()
        name = "replay" if provider is None and name == "offline" else name  # no offline rules
        chosen = _provider(name, model, base_url, recording, timeout)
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

    with user_errors():
        folder = into or default_rule_files()[0].parent
        result = accept(candidates, folder, _reviewer(reviewer))
    for problem in result.problems:
        out.print(str(problem), markup=False, soft_wrap=True)
    if result.problems:
        err.print(f"{len(result.problems)} problem(s): nothing merged")
        raise typer.Exit(1)
    files = ", ".join(str(f) for f in result.files)
    out.print(
        f"merged rules {', '.join(map(str, result.ids))} into {files}", markup=False, soft_wrap=True
    )


# --------------------------------------------------------------------------------- bench


@bench_app.command("decision")
def bench_decision(
    states: Annotated[int, typer.Option(min=100, help="Number of varied states.")] = 10_000,
    seed: Annotated[int, typer.Option(help="Seed of the state generator.")] = 0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Latency of one full decision tick: rules, four agents, orchestrator, PID, clamp."""
    from asildrive.bench.decision import bench_decision as run

    figures = run(states, seed)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title=f"decision tick over {int(figures['ticks'])} states")
    for key in ("p50_ms", "p99_ms", "max_ms", "mean_ms"):
        table.add_row(key, f"{figures[key]:.3f}")
    table.add_row("ticks_per_s", f"{figures['ticks_per_s']:.0f}")
    out.print(table)


# --------------------------------------------------------------------------------- decide


def _load_states(path: Path) -> list[Any]:
    import yaml

    from asildrive.messages import PerceptionState
    from asildrive.serialization import from_data

    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UserError(f"cannot read {path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise UserError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        raise UserError(f"{path}{line}: malformed YAML") from None
    items = data if isinstance(data, list) else [data]
    return [from_data(PerceptionState, item, f"{path.name}[{i}]") for i, item in enumerate(items)]


@app.command("decide")
def decide(
    state_file: Annotated[
        Path | None, typer.Argument(help="YAML/JSON perception state(s).")
    ] = None,
    example: Annotated[str | None, typer.Option(help="A shipped example state by name.")] = None,
    strategy: Annotated[str, typer.Option(help="Control strategy.")] = "base",
    as_json: Annotated[bool, typer.Option("--json", help="Print the last tick as JSON.")] = False,
) -> None:
    """Run the decision stack on perception state(s) and explain the last decision."""
    from asildrive.examples import example_path
    from asildrive.explain import explain
    from asildrive.messages import to_jsonable
    from asildrive.stack import DecisionStack

    with user_errors():
        if (state_file is None) == (example is None):
            raise UserError("give a STATE_FILE or --example NAME (not both)")
        path = state_file if state_file is not None else example_path(example or "")
        if not path.exists():
            raise UserError(f"no such state file: {path}")
        states = _load_states(path)
        stack = DecisionStack(strategy=strategy)
        for state in states:
            decision, command = stack.step(state)
    if as_json:
        out.print_json(
            json.dumps({"decision": to_jsonable(decision), "command": to_jsonable(command)})
        )
        return
    explain(decision, command, out)


# --------------------------------------------------------------------------------- train


@app.command("train")
def train(
    controller: Annotated[str, typer.Option(help="curve or speed.")],
    out_dir: Annotated[Path, typer.Option("--out", help="The train folder (resumable).")],
    reward: Annotated[
        str, typer.Option(help="Reward version v0..v3, an approved one (v0.r1) or a YAML file.")
    ] = "v0",
    episodes: Annotated[int, typer.Option(min=1, help="Training episodes.")] = 1000,
    seed: Annotated[int, typer.Option(help="Seed of the first episode.")] = 0,
    steps: Annotated[
        int, typer.Option(min=10, max=EPISODE_TICKS, help="Ticks per episode.")
    ] = EPISODE_TICKS,
    envs: Annotated[
        int, typer.Option(min=1, max=16, help="Parallel environments (processes).")
    ] = 1,
    versions_dir: Annotated[
        Path,
        typer.Option(
            "--versions-dir",
            envvar="ASILDRIVE_REWARD_VERSIONS",
            help="Folder of approved reward versions (e.g. v0.r1), searched after v0..v3.",
        ),
    ] = Path("reward_versions"),
) -> None:
    """Train a PPO controller (stable-baselines3) in randomised worlds; resumes a folder."""
    from asildrive.rl.rewards.version import load_version
    from asildrive.rl.train import CONTROLLERS, TrainError
    from asildrive.rl.train import train as run_training

    with user_errors():
        if controller not in CONTROLLERS:
            raise TrainError(
                f"unknown controller {controller!r} (choose from: {', '.join(CONTROLLERS)})"
            )
        load_version(reward, (versions_dir,))  # validate before any import of torch
        figures = run_training(
            controller,
            reward,
            episodes,
            out_dir,
            seed=seed,
            steps_per_episode=steps,
            envs=envs,
            versions=(versions_dir,),
        )
    out.print_json(json.dumps(figures))


experiment_app = typer.Typer(no_args_is_help=True, help="The paper's experiments.")
app.add_typer(experiment_app, name="experiment")


@experiment_app.command("curve-rewards")
def experiment_curve_rewards(
    out_dir: Annotated[Path, typer.Option("--out", help="Results folder.")] = Path(
        "results/curve_rewards"
    ),
    episodes: Annotated[int, typer.Option(min=1, help="Episodes per version.")] = 1000,
    versions: Annotated[str, typer.Option(help="Comma-separated versions.")] = "v0,v1,v2,v3",
    seed: Annotated[int, typer.Option(help="Seed of the first episode.")] = 0,
    jobs: Annotated[int, typer.Option(min=1, max=8, help="Versions trained at once.")] = 2,
    steps: Annotated[
        int, typer.Option(min=10, max=EPISODE_TICKS, help="Ticks per episode.")
    ] = EPISODE_TICKS,
    plot_only: Annotated[bool, typer.Option("--plot-only", help="Figures from the CSVs.")] = (
        False
    ),
) -> None:
    """Train the curve controller with V0-V3, then the paper's two figures and a table."""
    from asildrive.rl.experiment import plot_curve_rewards, run_curve_rewards
    from asildrive.rl.rewards.version import load_version

    with user_errors():
        names = tuple(v.strip() for v in versions.split(",") if v.strip())
        for name in names:
            load_version(name)
        if plot_only:
            if not out_dir.is_dir():
                raise UserError(f"no such results folder: {out_dir}")
            result = plot_curve_rewards(out_dir, names)
        else:
            run_curve_rewards(out_dir, episodes, versions=names, seed=seed, jobs=jobs, steps=steps)
            result = plot_curve_rewards(out_dir, names)
    out.print(result["table"], markup=False)
    out.print(f"figures and table in {out_dir}")


@experiment_app.command("strategies")
def experiment_strategies(
    out_dir: Annotated[Path, typer.Option("--out", help="Results folder.")] = Path(
        "results/strategies"
    ),
    policies: Annotated[
        Path | None, typer.Option(help="Folder with curve/ and speed/ train outputs.")
    ] = None,
    episodes: Annotated[int, typer.Option(min=1, help="Seeds per strategy.")] = 50,
    seed: Annotated[int, typer.Option(help="First seed.")] = 1000,
    steps: Annotated[
        int, typer.Option(min=10, max=EPISODE_TICKS, help="Ticks per episode.")
    ] = EPISODE_TICKS,
) -> None:
    """Base, Curve, Speed, Hybrid and the stack without rules, on the same seeds by weather."""
    from asildrive.evaluation.strategies import run_strategies

    with user_errors():
        if policies is not None and not policies.is_dir():
            raise UserError(f"no such policies folder: {policies}")
        result = run_strategies(out_dir, policies, episodes, seed, steps)
    out.print(result["table"], markup=False)
    out.print(f"table in {out_dir}")


refine_app = typer.Typer(no_args_is_help=True, help="The offline LLM loop (never at run time).")
app.add_typer(refine_app, name="refine")


@refine_app.command("summarize")
def refine_summarize(
    train_dir: Annotated[Path, typer.Argument(help="An 'asildrive train' output folder.")],
    out_file: Annotated[Path | None, typer.Option("--out", help="The summary JSON.")] = None,
    last: Annotated[int, typer.Option(min=1, help="Summarise the last N episodes.")] = 200,
) -> None:
    """The paper's summary of logged training episodes, as JSON."""
    from asildrive.refinement.summary import write_summary

    with user_errors():
        path = write_summary(train_dir, out_file, last)
    out.print(path.read_text(), markup=False, soft_wrap=True)
    out.print(f"wrote {path}")


VersionsDir = Annotated[
    Path,
    typer.Option(
        "--versions-dir",
        envvar="ASILDRIVE_REWARD_VERSIONS",
        help="Folder of approved reward versions (the shipped v0..v3 stay read-only).",
    ),
]
ProviderOpt = Annotated[
    str | None,
    typer.Option(help="offline, replay, openai or anthropic (default: by the keys set)."),
]
ModelOpt = Annotated[str | None, typer.Option(help="The model (default: the provider's).")]
BaseUrlOpt = Annotated[
    str | None, typer.Option(help="Endpoint (default: OPENAI_BASE_URL / ANTHROPIC_BASE_URL).")
]
RecordingOpt = Annotated[
    Path | None, typer.Option(help="replay: serve this recording instead of the shipped ones.")
]
AttemptsOpt = Annotated[int, typer.Option(min=1, max=10, help="Answers asked for at most.")]
TimeoutOpt = Annotated[float, typer.Option(min=1, help="Seconds per HTTP request.")]
ReviewerOpt = Annotated[str | None, typer.Option(help="Who reviews (default: the user).")]


def _provider(
    name: str | None,
    model: str | None,
    base_url: str | None,
    recording: Path | None,
    timeout: float,
) -> Any:
    from asildrive.refinement.providers import make_provider

    return make_provider(name, model=model, base_url=base_url, recording=recording, timeout=timeout)


def _reviewer(name: str | None) -> str:
    import getpass

    try:
        return name or getpass.getuser()
    except (KeyError, OSError):
        return "human"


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

    with user_errors():
        chosen = _provider(provider, model, base_url, recording, timeout)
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

    with user_errors():
        if approve and reject:
            raise UserError("give --approve or --reject, not both")
        review = load_review(proposal)
        edits = parse_edits(set_ or [])
        show.review(edited(review, edits), out)
    if approve or reject:
        decision = Decision("approve" if approve else "reject", edits, reason)
    else:
        decision = _decide(review, edits)
    with user_errors():
        _apply(review, decision, _reviewer(reviewer), versions_dir)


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
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """The lineage of reward versions: v0 -> v1 -> ..., and every approved one with provenance."""
    from asildrive.refinement import show
    from asildrive.refinement.lineage import history

    with user_errors():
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
    steps: Annotated[
        int, typer.Option(min=10, max=EPISODE_TICKS, help="Ticks per episode.")
    ] = EPISODE_TICKS,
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

    with user_errors():
        if not train_dir.is_dir():
            raise UserError(f"no such train folder: {train_dir}")
        chosen = _provider(provider, model, base_url, recording, timeout)
        settings = LoopSettings(
            out_dir or train_dir.parent, versions_dir, _reviewer(reviewer), episodes, steps
        )
        run_loop(train_dir, iterations, chosen, decide, settings, lambda r: show.loop_round(r, out))


# --------------------------------------------------------------------------------- replay


@app.command("replay")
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

    with user_errors():
        run = load_run(run_dir)
        if rule and frame is None:
            frame = run.ticks[first_tick_of_rules(run, rule)]["tick"]
        if frame is not None:
            path = write_frame(run, frame, out_file, size, tuple(rule or ()))
        else:
            path = write_animation(run, out_file, start_s, end_s, every, size)
    out.print(f"wrote {path}")


@app.command("report")
def report(
    run_dir: Annotated[Path, typer.Argument(help="A run or campaign folder.")],
    out_file: Annotated[Path | None, typer.Option("--out", help="The HTML file.")] = None,
) -> None:
    """One self-contained HTML report of an episode, or of a campaign."""
    from asildrive.report import write_report

    with user_errors():
        path = write_report(run_dir, out_file)
    out.print(f"wrote {path}")


@bench_app.command("env")
def bench_env(
    steps: Annotated[int, typer.Option(min=50, help="Environment steps to time.")] = 1000,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """RL environments: reset time (reload vs respawn) and environment steps per second."""
    from asildrive.bench.env import bench_env as run_bench

    with user_errors():
        figures = run_bench(steps)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="RL environments")
    for key, value in figures.items():
        table.add_row(key, f"{value:.1f}")
    out.print(table)


@bench_app.command("replay")
def bench_replay(
    frames: Annotated[int, typer.Option(min=10, help="Frames to time.")] = 200,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Milliseconds per 800x800 replay frame, with encoding timed separately."""
    from asildrive.bench.replay import bench_replay as run_bench

    with user_errors():
        figures = run_bench(frames)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="replay frames (800 x 800)")
    for key, value in figures.items():
        table.add_row(key, f"{value:.2f}")
    out.print(table)


@bench_app.command("perception")
def bench_perception(
    ticks: Annotated[int, typer.Option(min=20, help="Ticks per bench episode.")] = 300,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Sensor mode per tick: rendering the camera and LiDAR, and perception, timed apart."""
    from asildrive.bench.perception import bench_perception as run_bench

    with user_errors():
        figures = run_bench(ticks)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="sensor perception per tick")
    for key, value in figures.items():
        table.add_row(key, f"{value:.2f}")
    out.print(table)


perception_app = typer.Typer(no_args_is_help=True, help="Sensor perception: datasets.")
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
    from asildrive.perception.sensor.dataset import export_dataset

    with user_errors():
        result = export_dataset(out_dir, scenario, seed, episodes, steps, every)
    boxes = ", ".join(f"{k} {v}" for k, v in result.labels.items())
    out.print(f"{result.frames} frames ({boxes}) -> {result.out_dir / 'data.yaml'}", soft_wrap=True)


# --------------------------------------------------------------------------------- world


@app.command("scenarios")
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


@app.command("run")
def run(
    out_dir: Annotated[
        Path, typer.Option("--out", help="Folder for trace.jsonl and summary.json.")
    ],
    scenario: Annotated[str, typer.Option(help="random, a template name, or a .yaml file.")] = (
        "random"
    ),
    seed: Annotated[int, typer.Option(help="Seed of the episode (first of a campaign).")] = 0,
    weather: Annotated[str | None, typer.Option(help="Override the weather preset.")] = None,
    strategy: Annotated[str, typer.Option(help="Control strategy.")] = "base",
    steps: Annotated[int | None, typer.Option(min=1, help="Ticks (default: the scenario's).")] = (
        None
    ),
    net: Annotated[Path | None, typer.Option(help="Another SUMO network (.net.xml).")] = None,
    episodes: Annotated[int, typer.Option(min=1, help="Run K seeds in a row.")] = 1,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
    with_report: Annotated[bool, typer.Option("--report", help="Write report.html too.")] = False,
    policy: Annotated[
        list[Path] | None,
        typer.Option(help="A train folder or policy.npz (repeatable; default: results/policies)."),
    ] = None,
    perception: Annotated[
        str, typer.Option(help="privileged (ground truth + noise) or sensor (camera + LiDAR).")
    ] = "privileged",
    detector: Annotated[
        str, typer.Option(help="Sensor mode's object detector: simulated or yolo.")
    ] = "simulated",
    yolo_weights: Annotated[
        Path | None, typer.Option(help="YOLO11 weights (.pt) for --detector yolo.")
    ] = None,
) -> None:
    """Drive closed-loop episodes in the embedded SUMO world."""
    from asildrive.control.rl_strategies import resolve_policies
    from asildrive.evaluation.campaign import run_campaign
    from asildrive.perception.factory import PerceptionOptions

    with user_errors():
        result = run_campaign(
            out_dir,
            scenario,
            seed,
            episodes,
            weather=weather,
            strategy=strategy,
            steps=steps,
            net=net,
            progress=not as_json,
            policies=resolve_policies(policy) if policy else None,
            perception=PerceptionOptions(perception, detector, yolo_weights),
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


@world_app.command("import")
def world_import(
    opendrive: Annotated[Path, typer.Option(help="A CARLA OpenDRIVE town (.xodr).")],
    out_net: Annotated[Path, typer.Option("--out", help="The SUMO network to write.")],
) -> None:
    """Convert an OpenDRIVE town into a SUMO network (sidewalks, crossings, signals guessed)."""
    from asildrive.world.sumo.netbuild import import_opendrive

    with user_errors():
        path = import_opendrive(opendrive, out_net)
    out.print(f"wrote {path}")


@rules_app.command("coverage")
def rules_coverage(
    run_dirs: Annotated[list[Path], typer.Argument(help="Run or campaign folders.")],
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Which rules fired how often across runs, and why the rest did not."""
    from asildrive.evaluation.coverage import rule_coverage

    with user_errors():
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


@bench_app.command("sim")
def bench_sim(
    ticks: Annotated[int, typer.Option(min=50, help="Ticks to time.")] = 2000,
    seed: Annotated[int, typer.Option(help="Seed.")] = 0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Closed-loop ticks/s (world + perception + stack + PID + trace) vs bare SUMO steps/s."""
    from asildrive.bench.sim import bench_sim as run_bench

    with user_errors():
        figures = run_bench(ticks, seed)
    if as_json:
        out.print_json(json.dumps(figures))
        return
    table = Table("figure", "value", title="closed loop on one core")
    for key, value in figures.items():
        table.add_row(key, f"{value:.1f}" if isinstance(value, float) else str(value))
    out.print(table)


def main() -> None:
    """Console entry point."""
    try:
        app()
    except KeyboardInterrupt:
        err.print("interrupted")
        sys.exit(130)


if __name__ == "__main__":
    main()
