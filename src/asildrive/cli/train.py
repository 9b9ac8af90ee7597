"""``asildrive train``: a PPO controller (stable-baselines3, imported only when training)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out
from asildrive.cli.options import (
    PPO_DEFAULTS,
    EntCoefOpt,
    HostOpt,
    LogStdOpt,
    PortOpt,
    SquashOpt,
    StepsOpt,
    WorldOpt,
)
from asildrive.defaults import EPISODE_TICKS


def register(app: typer.Typer) -> None:
    app.command("train")(train)


def train(
    controller: Annotated[str, typer.Option(help="curve or speed.")],
    out_dir: Annotated[Path, typer.Option("--out", help="The train folder (resumable).")],
    reward: Annotated[
        str, typer.Option(help="Reward version v0..v3, an approved one (v0.r1) or a YAML file.")
    ] = "v0",
    episodes: Annotated[int, typer.Option(min=1, help="Training episodes.")] = 1000,
    seed: Annotated[int, typer.Option(help="Seed of the first episode.")] = 0,
    steps: StepsOpt = EPISODE_TICKS,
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
    observation: Annotated[
        str,
        typer.Option(
            help="The curve controller's observation: paper (Table 3: offset, curvature, speed, "
            "front distance) or ours (those and heading error, two waypoint angles, last steer)."
        ),
    ] = "paper",
    acts: Annotated[
        str,
        typer.Option(
            help="Where the curve policy steers in training: curves (PID on straights; the "
            "ticks it has no share in do not train it) or everywhere."
        ),
    ] = "curves",
    log_std_init: LogStdOpt = PPO_DEFAULTS.log_std_init,
    ent_coef: EntCoefOpt = PPO_DEFAULTS.ent_coef,
    squash: SquashOpt = PPO_DEFAULTS.squash,
    world: WorldOpt = "sumo",
    host: HostOpt = None,
    port: PortOpt = None,
) -> None:
    """Train a PPO controller (stable-baselines3) in randomised worlds; resumes a folder."""
    from asildrive.rl.rewards.version import load_version
    from asildrive.rl.train import PPOConfig, check_choices
    from asildrive.rl.train import train as run_training

    check_choices(controller, observation, acts, squash)
    load_version(reward, (versions_dir,))  # validate before any import of torch
    from asildrive.world.factory import check_world

    check_world(world)
    options = {"backend": world, "host": host, "port": port} if world != "sumo" else None
    figures = run_training(
        controller,
        reward,
        episodes,
        out_dir,
        seed=seed,
        steps_per_episode=steps,
        envs=envs,
        versions=(versions_dir,),
        observation=observation,
        acts=acts,
        config=PPOConfig(log_std_init=log_std_init, ent_coef=ent_coef, squash=squash),
        world=options,
    )
    out.print_json(json.dumps(figures))
