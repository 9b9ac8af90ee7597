"""A trained curve policy driven deterministically on held-out worlds (issue 17).

The held-out worlds are the training generator's (``random`` scenario worlds), from seeds fixed
before any training and disjoint from every training run's (``HELD_OUT_SEED`` + j; a training
run of seed k draws its worlds from ``k * WORLD_STRIDE``). The policy acts with its mean (the
run-time numpy actor), under the same protocol it was trained in (observation, where it acts,
the stack's speed law: PID on the decided target speed). Each world gives the episode's metrics
and the share of the policy's steps at or past ``SATURATED`` (a policy stuck at full lock).
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from asildrive.defaults import EPISODE_TICKS

HELD_OUT_SEED = 9_000_000
WORLD_STRIDE = 100_000  # training seed k draws its worlds from k * WORLD_STRIDE
SATURATED = 0.95  # |steer| at or past this is full lock
FIELDS = (
    "world",
    "outcome",
    "steps",
    "policy_steps",
    "saturated_share",
    "curve_steps",
    "avg_lane_error",
    "curve_lane_error",
    "steering_smoothness",
    "curve_steering_smoothness",
    "steering_oscillation_rate",
    "curve_oscillation_rate",
    "progress_m",
)


def evaluate_curve_policy(
    policy_file: Path,
    worlds: int,
    *,
    observation: str = "paper",
    acts: str = "curves",
    steps: int = EPISODE_TICKS,
    world: Any = None,
) -> list[dict[str, Any]]:
    """One row per held-out world (``FIELDS``)."""
    from asildrive.control.policy import load_policy
    from asildrive.rl.envs import CurveSteeringEnv
    from asildrive.rl.train import TrainError

    policy, why = load_policy(policy_file)
    if policy is None:
        raise TrainError(why)
    env = CurveSteeringEnv(
        reward="v0", steps=steps, world=world, observation=observation, acts=acts
    )
    rows = []
    for j in range(worlds):
        obs, info = env.reset(seed=HELD_OUT_SEED + j)
        world_seed, acted, saturated = info["seed"], 0, 0
        while True:
            action = policy.act(obs)
            acted += 1
            saturated += abs(action) >= SATURATED
            obs, _, terminated, truncated, info = env.step(np.array([action], np.float32))
            if terminated or truncated:
                break
        metrics = info["episode_metrics"]
        rows.append(
            {
                **{k: metrics.get(k, "") for k in FIELDS},
                "world": world_seed,
                "policy_steps": acted,
                "saturated_share": saturated / acted,
            }
        )
    return rows


def write_rows(path: Path, rows: list[dict[str, Any]], header: str) -> None:
    """``rows`` as a CSV whose ``#`` lines say how they were made."""
    with path.open("w", newline="") as handle:
        handle.write(header)
        writer = csv.DictWriter(handle, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
