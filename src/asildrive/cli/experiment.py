"""``asildrive experiment``: the paper's experiments (curve rewards, strategies)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import err, out
from asildrive.cli.options import (
    PPO_DEFAULTS,
    AddressOpt,
    EntCoefOpt,
    ExecutorOpt,
    JobsOpt,
    SquashOpt,
    StepsOpt,
    where,
)
from asildrive.defaults import EPISODE_TICKS
from asildrive.errors import UserError

experiment_app = typer.Typer(no_args_is_help=True, help="The paper's experiments.")


def register(app: typer.Typer) -> None:
    app.add_typer(experiment_app, name="experiment")


@experiment_app.command("curve-rewards")
def experiment_curve_rewards(
    out_dir: Annotated[Path, typer.Option("--out", help="Results folder.")] = Path(
        "results/curve_rewards"
    ),
    episodes: Annotated[int, typer.Option(min=1, help="Episodes per version.")] = 1000,
    versions: Annotated[str, typer.Option(help="Comma-separated versions.")] = "v0,v1,v2,v3",
    seed: Annotated[int, typer.Option(help="The first training seed.")] = 0,
    seeds: Annotated[
        int, typer.Option(min=1, help="Training seeds per version (PPO and worlds seeded).")
    ] = 1,
    held_out: Annotated[
        int, typer.Option(min=0, help="Held-out worlds each final policy drives (0: none).")
    ] = 100,
    jobs: JobsOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
    steps: StepsOpt = EPISODE_TICKS,
    plot_only: Annotated[bool, typer.Option("--plot-only", help="Figures from the CSVs.")] = (
        False
    ),
    observation: Annotated[
        str,
        typer.Option(help="The curve controller's observation: paper (Table 3) or ours."),
    ] = "paper",
    acts: Annotated[
        str, typer.Option(help="Where the curve policy steers: curves or everywhere.")
    ] = "curves",
    log_std_init: Annotated[
        float,
        typer.Option(help="The policy's initial log std (-1: std 0.37, chosen from the pilots)."),
    ] = -1.0,
    ent_coef: EntCoefOpt = PPO_DEFAULTS.ent_coef,
    squash: SquashOpt = PPO_DEFAULTS.squash,
) -> None:
    """Train the curve controller with V0-V3, then the paper's two figures and a table."""
    from asildrive.rl.experiment import plot_curve_rewards, run_curve_rewards
    from asildrive.rl.rewards.version import load_version
    from asildrive.rl.train import check_choices

    check_choices("curve", observation, acts, squash)

    names = tuple(v.strip() for v in versions.split(",") if v.strip())
    for name in names:
        load_version(name)
    if plot_only:
        if not out_dir.is_dir():
            raise UserError(f"no such results folder: {out_dir}")
        result = plot_curve_rewards(out_dir, names)
    else:
        batch = where(executor, jobs, address)
        run_curve_rewards(
            out_dir,
            episodes,
            versions=names,
            seed=seed,
            seeds=seeds,
            held_out=held_out,
            where=batch,
            steps=steps,
            progress=True,
            observation=observation,
            acts=acts,
            log_std_init=log_std_init,
            ent_coef=ent_coef,
            squash=squash,
        )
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
    steps: StepsOpt = EPISODE_TICKS,
    jobs: JobsOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
) -> None:
    """Base, Curve, Speed, Hybrid and the stack without rules, on the same seeds by weather."""
    from asildrive.evaluation.strategies import run_strategies

    if policies is not None and not policies.is_dir():
        raise UserError(f"no such policies folder: {policies}")
    batch = where(executor, jobs, address)
    result = run_strategies(out_dir, policies, episodes, seed, steps, batch, progress=True)
    out.print(result["table"], markup=False)
    out.print(f"table in {out_dir}")
    if result["errors"]:
        err.print(f"{result['errors']} episode(s) failed: see {out_dir / 'episodes.json'}")
        raise typer.Exit(1)
