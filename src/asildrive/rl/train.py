"""PPO training of the curve and speed controllers (stable-baselines3), resumable.

Both controllers are independent actor-critic networks with the same architecture and the same
hyper-parameters (``PPOConfig``), as the paper trains them. A ``train`` folder holds
``model.zip`` (SB3, for resuming; ``checkpoints/epN.zip`` during a run), ``policy.npz`` (the
deterministic actor for the tick),
``episodes.csv`` (one row per training episode: the paper's prompt metrics; ``#`` header lines
record the command, the commit and the seed) and ``train.json``. torch and SB3 are imported
only here, lazily.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from asildrive.defaults import EPISODE_TICKS
from asildrive.errors import UserError
from asildrive.rl.config import PPOConfig
from asildrive.serialization import read_text

CONTROLLERS = ("curve", "speed")
CSV_FIELDS = (
    "episode",
    "seed",
    "outcome",
    "steps",
    "steering_oscillations",
    "steering_oscillation_rate",
    "steering_smoothness",
    "curve_steering_oscillations",
    "curve_steps",
    "curve_oscillation_rate",
    "avg_lane_error",
    "curve_lane_error",
    "curve_steering_smoothness",
    "progress_m",
    "policy_std",  # the policy's exploration std at the episode's end
    "clipped_share",  # share of the episode's actions sampled outside [-1, 1] (clipped)
    "return",
)
# the columns the logger fills itself; the others are the episode's metrics
LOGGED = ("episode", "seed", "policy_std", "clipped_share", "return")


class TrainError(UserError):
    """A training request that cannot run: one line, exit code 2."""


def current_commit() -> str:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _make_env(
    controller: str,
    reward: str,
    seed: int,
    steps: int,
    observation: str = "paper",
    acts: str = "curves",
    squash: str = "clip",
    world: dict[str, Any] | None = None,
) -> Any:
    from asildrive.rl.envs import CurveSteeringEnv, SpeedControlEnv
    from asildrive.world.factory import make_world

    sim = make_world(**world) if world else None  # None: the env's own embedded world
    env = (
        CurveSteeringEnv(
            reward=reward,
            steps=steps,
            observation=observation,
            acts=acts,
            squash=squash,
            world=sim,
        )
        if controller == "curve"
        else (SpeedControlEnv(steps=steps, world=sim))
    )
    env._seed = seed - 1  # the first reset draws world ``seed``
    return env


def _done_rows(path: Path) -> int:
    """The episodes ``episodes.csv`` holds; a cut last row (a killed run) is refused, not
    appended to."""
    if not path.exists():
        return 0
    text = read_text(path, TrainError)
    if text and not text.endswith("\n"):
        line = text.count("\n") + 1
        raise TrainError(
            f"{path}:{line}: the last row is cut (the run was stopped while writing it); nothing "
            "was changed: delete that line to resume, or give another --out"
        )
    return sum(1 for line in text.splitlines() if line and line[0].isdigit())


def _load_model(path: Path, env: Any) -> Any:
    """The PPO model to resume; a damaged ``model.zip`` is one line, the folder unchanged."""
    from stable_baselines3 import PPO

    try:
        return PPO.load(path, env=env, device="cpu")
    except Exception as exc:  # zipfile, torch and pickle errors of a damaged file
        raise TrainError(
            f"{path}: not a PPO model that can be resumed ({type(exc).__name__}); nothing was "
            "changed: move it away to train from scratch, or give another --out"
        ) from None


CHECKPOINT_EVERY = 50  # episodes between checkpoints: a killed run resumes from the last one


def _resume_point(out_dir: Path, rows: int) -> tuple[int, Path | None]:
    """The episodes a resumed run keeps and the model that trained them: the newest of
    ``model.zip`` (the episodes its ``train.json`` records) and ``checkpoints/epN.zip`` that
    ``episodes.csv`` has rows for; (0, None) to start afresh."""
    candidates = []
    final = out_dir / "model.zip"
    if final.is_file():
        recorded = out_dir / "train.json"
        try:
            n = int(json.loads(recorded.read_text())["episodes"]) if recorded.is_file() else rows
        except (ValueError, KeyError, TypeError, OSError):
            n = rows
        candidates.append((n, final))
    for path in (out_dir / "checkpoints").glob("ep*.zip"):
        if path.stem[2:].isdigit():
            candidates.append((int(path.stem[2:]), path))
    valid = [(n, p) for n, p in candidates if n <= rows]
    return max(valid, key=lambda c: (c[0], c[1].name == "model.zip")) if valid else (0, None)


def _keep_rows(path: Path, keep: int) -> None:
    """``episodes.csv`` cut back to its first ``keep`` episodes (the rows after the resumed
    model was saved were trained by a model that is gone)."""
    if not path.exists():
        return
    lines = read_text(path, TrainError).splitlines(keepends=True)
    kept, rows = [], 0
    for line in lines:
        if line[:1].isdigit():
            rows += 1
            if rows > keep:
                continue
        kept.append(line)
    path.write_text("".join(kept))


def _logger(
    path: Path,
    command: str,
    seed: int,
    max_episodes: int,
    start: int,
    squash: str = "clip",
    checkpoint_every: int = CHECKPOINT_EVERY,
) -> Any:
    """An SB3 callback writing one CSV row per finished episode, stopping at ``max_episodes``;
    ``clipped_share``: the samples the squashing saturates (outside [-1, 1] when clipped,
    beyond a tanh of 0.95 when squashed by tanh)."""
    from stable_baselines3.common.callbacks import BaseCallback

    limit = math.atanh(0.95) if squash == "tanh" else 1.0
    fresh = not path.exists()
    handle = path.open("a", newline="")
    if fresh:
        handle.write(f"# command: {command}\n# commit: {current_commit()}\n# seed: {seed}\n")
    writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
    if fresh:
        writer.writeheader()

    from rich.progress import Progress

    class EpisodeLogger(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.episodes, self.returns = start, {}
            self.actions: dict[int, list[int]] = {}  # per env: [actions, clipped ones]
            self.bar = Progress(transient=True, disable=not sys.stderr.isatty())
            self.task = self.bar.add_task("training episodes", total=max_episodes, completed=start)

        def _on_training_start(self) -> None:
            self.bar.start()

        def _on_step(self) -> bool:
            pairs = zip(self.locals["rewards"], self.locals["infos"], strict=True)
            raw = np.asarray(self.locals["actions"])  # as sampled, before the clip to [-1, 1]
            for i, (reward, info) in enumerate(pairs):
                self.returns[i] = self.returns.get(i, 0.0) + float(reward)
                counts = self.actions.setdefault(i, [0, 0])
                counts[0] += 1
                counts[1] += bool(i < len(raw) and np.any(np.abs(raw[i]) > limit))
                if "episode_metrics" in info:
                    self._finish(i, info)
            return self.episodes < max_episodes

        def _finish(self, i: int, info: dict[str, Any]) -> None:
            """Env ``i``'s episode ended: its row, and a checkpoint when one is due."""
            m = info["episode_metrics"]
            row = {k: m.get(k, "") for k in CSV_FIELDS if k not in LOGGED}
            n, clipped = self.actions.pop(i)
            writer.writerow(
                {
                    "episode": self.episodes,
                    "seed": info.get("seed", ""),
                    "return": round(self.returns.pop(i), 4),
                    "policy_std": round(_policy_std(self.model), 4),
                    "clipped_share": round(clipped / max(n, 1), 4),
                    **row,
                }
            )
            handle.flush()
            self.episodes += 1
            self.bar.update(self.task, completed=self.episodes)
            if checkpoint_every and self.episodes % checkpoint_every == 0:
                _checkpoint(self.model, path.parent / "checkpoints", self.episodes)

        def _on_training_end(self) -> None:
            self.bar.stop()
            handle.close()

    return EpisodeLogger()


def _checkpoint(model: Any, folder: Path, episodes: int) -> None:
    """The model after ``episodes`` as ``folder/epN.zip`` (the previous one removed): written
    under another name, then renamed, so that a kill leaves a whole file."""
    folder.mkdir(exist_ok=True)
    target = folder / f"ep{episodes:06d}.zip"
    model.save(folder / "saving.zip")
    os.replace(folder / "saving.zip", target)
    for old in folder.glob("ep*.zip"):
        if old != target:
            old.unlink()


def _policy_std(model: Any) -> float:
    """The mean exploration std of a Gaussian policy (NaN for another)."""
    log_std = getattr(model.policy, "log_std", None)
    return float(np.exp(log_std.detach().cpu().numpy()).mean()) if log_std is not None else math.nan


ENV_SEED_STRIDE = 1_000_000  # env k of a vectorised run draws worlds seed + k * stride + n


def _vector_env(
    controller: str, reward: str, seed: int, steps: int, envs: int, protocol: tuple[str, ...]
) -> Any:
    """``envs`` environments, each in its own process (libsumo: one simulation per process)."""
    from stable_baselines3.common.vec_env import SubprocVecEnv

    factories = [
        _factory(controller, reward, seed, steps, k * ENV_SEED_STRIDE, protocol)
        for k in range(envs)
    ]
    return SubprocVecEnv(factories, start_method="spawn")


def _factory(
    controller: str, reward: str, seed: int, steps: int, offset: int, protocol: tuple[str, ...]
) -> Any:
    def make() -> Any:
        import torch

        torch.set_num_threads(1)
        env = _make_env(controller, reward, seed, steps, *protocol)
        env.seed_offset = offset
        return env

    return make


def train(
    controller: str,
    reward: str,
    episodes: int,
    out_dir: Path,
    *,
    seed: int = 0,
    steps_per_episode: int = EPISODE_TICKS,
    config: PPOConfig | None = None,
    envs: int = 1,
    versions: Sequence[Path] = (),
    observation: str = "paper",
    acts: str = "curves",
    checkpoint_every: int = CHECKPOINT_EVERY,
    world: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Train (or resume) a controller for ``episodes`` episodes; returns the figures. A run
    saves a checkpoint every ``checkpoint_every`` episodes; a killed one resumes from the newest
    model it has, its ``episodes.csv`` cut back to that model's episodes.

    ``reward`` is a version name (shipped, or in one of the ``versions`` folders) or a YAML file;
    ``observation`` the curve controller's (``paper``: Table 3's four features, ``ours``: eight);
    ``acts`` where it steers (``curves``: PID on straights, ``everywhere``).
    """
    cfg = config or PPOConfig()
    check_choices(controller, observation, acts, cfg.squash)
    from asildrive.rl.rewards.version import parse_version, version_file

    reward_file = version_file(reward, versions).resolve() if controller == "curve" else None
    version = parse_version(reward_file) if reward_file else None
    env_reward = str(reward_file) if reward_file else reward  # the workers load the file
    curve = controller == "curve"  # the observation the policy takes and where it steered
    recorded = {"observation": observation if curve else None, "acts": acts if curve else None}
    same = {
        "controller": controller,
        "reward": reward if version else None,
        "seed": seed,
        "ppo": dataclasses.asdict(cfg),
        **recorded,
    }
    finished = _finished(out_dir, episodes, same)
    if finished is not None:
        return finished  # a resumed experiment passes its finished runs: nothing is re-saved
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)
    out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = out_dir / "episodes.csv"
    done, saved = _resume_point(out_dir, _done_rows(csv_path))
    _keep_rows(csv_path, done)
    protocol = (observation, acts, cfg.squash)
    if world and envs > 1:
        raise TrainError("--envs: one environment on a CARLA server (it ticks one client)")
    env = (
        _make_env(controller, env_reward, seed + done, steps_per_episode, *protocol, world)
        if envs == 1
        else _vector_env(controller, env_reward, seed + done, steps_per_episode, envs, protocol)
    )
    command = (
        f"asildrive train --controller {controller} --reward {reward} --episodes {episodes} "
        f"--seed {seed} --log-std-init {cfg.log_std_init:g} --ent-coef {cfg.ent_coef:g}"
        + (
            f" --observation {observation} --acts {acts} --squash {cfg.squash}"
            if controller == "curve"
            else ""
        )
    )
    model = _load_model(saved, env) if saved is not None and done else None
    if model is not None:  # its first reset draws world seed + done (PPO seeds the env's reset)
        model.set_random_seed(seed + done)
    callback = _logger(csv_path, command, seed, episodes, done, cfg.squash, checkpoint_every)
    if model is None:
        model = PPO(
            "MlpPolicy",
            env,
            learning_rate=cfg.learning_rate,
            n_steps=cfg.n_steps,
            batch_size=cfg.batch_size,
            n_epochs=cfg.n_epochs,
            gamma=cfg.gamma,
            gae_lambda=cfg.gae_lambda,
            clip_range=cfg.clip_range,
            ent_coef=cfg.ent_coef,
            policy_kwargs={"net_arch": list(cfg.net_arch), "log_std_init": cfg.log_std_init},
            seed=seed,
            device="cpu",
        )
    start = time.perf_counter()
    if done < episodes:
        budget = (episodes - done) * steps_per_episode + cfg.n_steps
        model.learn(total_timesteps=budget, callback=callback, reset_num_timesteps=done == 0)
    seconds = time.perf_counter() - start
    return _save(
        model, out_dir, controller, reward, version, episodes, seconds, cfg, seed, recorded
    )


def _finished(out_dir: Path, episodes: int, same: dict[str, Any]) -> dict[str, Any] | None:
    """The figures of a run in ``out_dir`` that has trained its ``episodes`` with the
    settings ``same`` records (its ``train.json``, ``model.zip`` and ``policy.npz`` are written
    at the end), else None; so resuming does not rewrite its model and its ``seconds`` with
    those of a no-op."""
    record = out_dir / "train.json"
    if not (record.is_file() and (out_dir / "model.zip").is_file()):
        return None
    if not (out_dir / "policy.npz").is_file():
        return None
    try:
        figures = json.loads(record.read_text())
    except (OSError, ValueError):
        return None  # damaged: the run is resumed (and the record rewritten)
    ok = isinstance(figures, dict) and figures.get("requested") == episodes
    ok = ok and all(figures.get(k) == json.loads(json.dumps(v)) for k, v in same.items())
    if not ok or _done_rows(out_dir / "episodes.csv") < episodes:
        return None
    return figures


def check_choices(
    controller: str, observation: str = "paper", acts: str = "curves", squash: str = "clip"
) -> None:
    """A one-line error for an unknown controller, curve observation, ``acts`` or squash."""
    from asildrive.control.features import CURVE_OBSERVATIONS
    from asildrive.rl.envs import ACTS, SQUASHES

    if controller not in CONTROLLERS:
        raise TrainError(
            f"unknown controller {controller!r} (choose from: {', '.join(CONTROLLERS)})"
        )
    if observation not in CURVE_OBSERVATIONS:
        raise TrainError(
            f"unknown observation {observation!r} (choose from: {', '.join(CURVE_OBSERVATIONS)})"
        )
    if acts not in ACTS:
        raise TrainError(f"unknown --acts {acts!r} (choose from: {', '.join(ACTS)})")
    if squash not in SQUASHES:
        raise TrainError(f"unknown --squash {squash!r} (choose from: {', '.join(SQUASHES)})")


def _save(
    model: Any,
    out_dir: Path,
    controller: str,
    reward: str,
    version: Any,
    episodes: int,
    seconds: float,
    cfg: PPOConfig,
    seed: int,
    protocol: dict[str, Any],
) -> dict[str, Any]:
    from asildrive.control.policy import from_sb3

    model.save(out_dir / "model.zip")
    from_sb3(model, cfg.squash if controller == "curve" else "clip").save(out_dir / "policy.npz")
    steps = int(model.num_timesteps)
    figures = {
        "controller": controller,
        "reward": reward if version else None,
        "reward_file": version.source if version else None,
        "episodes": _done_rows(out_dir / "episodes.csv"),
        "requested": episodes,
        "timesteps": steps,
        "seconds": round(seconds, 2),
        "steps_per_s": round(steps / seconds, 1) if seconds > 0 else None,
        "seed": seed,
        "ppo": dataclasses.asdict(cfg),
        **protocol,
    }
    (out_dir / "train.json").write_text(json.dumps(figures, indent=2))
    return figures
