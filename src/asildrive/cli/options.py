"""Options shared by several commands, and the two helpers behind the LLM and reviewer options."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from asildrive.defaults import EPISODE_TICKS
from asildrive.rl.config import PPOConfig

JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON.")]
StepsOpt = Annotated[int, typer.Option(min=10, max=EPISODE_TICKS, help="Ticks per episode.")]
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
PerceptionOpt = Annotated[
    str, typer.Option(help="privileged (ground truth + noise) or sensor (camera + LiDAR).")
]
DetectorOpt = Annotated[str, typer.Option(help="Sensor mode's object detector: simulated or yolo.")]
YoloWeightsOpt = Annotated[
    Path | None, typer.Option(help="YOLO11 weights (.pt) for --detector yolo.")
]


def chosen_provider(
    name: str | None,
    model: str | None,
    base_url: str | None,
    recording: Path | None,
    timeout: float,
) -> Any:
    """The LLM provider the options name (imported only when a command asks for one)."""
    from asildrive.refinement.providers import make_provider

    return make_provider(name, model=model, base_url=base_url, recording=recording, timeout=timeout)


def reviewer_name(name: str | None) -> str:
    """``--reviewer``, else the user's login name, else ``human``."""
    import getpass

    try:
        return name or getpass.getuser()
    except (KeyError, OSError):
        return "human"


JobsOpt = Annotated[
    int | None, typer.Option(min=1, help="Worker processes or actors (default: all cores).")
]
ExecutorOpt = Annotated[str, typer.Option(help="Where a batch runs: local (processes) or ray.")]
AddressOpt = Annotated[str | None, typer.Option(help="A Ray cluster to join (--executor ray).")]


def where(executor: str, jobs: int | None, address: str | None) -> Any:
    """The batch's executor, checked before anything starts."""
    from asildrive.evaluation.batch import Where, check_executor
    from asildrive.evaluation.executor import default_jobs

    check_executor(executor)
    return Where(executor, jobs or default_jobs(), address)


# the curve policy's exploration (train, experiment curve-rewards): defaults are PPOConfig's
PPO_DEFAULTS = PPOConfig()
LogStdOpt = Annotated[
    float, typer.Option(help="The policy's initial log std (0: std 1, SB3's default).")
]
EntCoefOpt = Annotated[float, typer.Option(min=0.0, help="PPO's entropy coefficient.")]
SquashOpt = Annotated[
    str, typer.Option(help="The curve policy's sample to steer: clip (to [-1, 1]) or tanh.")
]
# the simulator and its server (run, train, routes generate, benchmark)
WorldOpt = Annotated[
    str, typer.Option(help="The simulator: sumo (embedded) or carla (a CARLA 0.9.16 server).")
]
HostOpt = Annotated[
    str | None, typer.Option(help="A CARLA server's host (--world carla, carla:<Map> routes).")
]
PortOpt = Annotated[int | None, typer.Option(min=1, max=65535, help="The CARLA server's port.")]
