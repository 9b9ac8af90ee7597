"""``asildrive bench env``: RL environment reset time (reload vs respawn) and steps per second."""

from __future__ import annotations

import statistics
import time

import numpy as np


def bench_env(steps: int = 1000, resets: int = 10) -> dict[str, float]:
    from asildrive.rl.envs import CurveSteeringEnv, SpeedControlEnv
    from asildrive.world.factory import make_world

    world = make_world()
    figures: dict[str, float] = {}
    for name, env in (
        ("curve", CurveSteeringEnv(reward="v3", world=world)),
        ("speed", SpeedControlEnv(world=world)),
    ):
        reload_s, respawn_s = [], []
        for k in range(resets):
            t0 = time.perf_counter()
            env.reset(seed=k)
            reload_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            env.reset()
            respawn_s.append(time.perf_counter() - t0)
        zero = np.zeros(1, np.float32)
        t0, n = time.perf_counter(), 0
        while n < steps:
            _, _, term, trunc, _ = env.step(zero)
            n += 1
            if term or trunc:
                env.reset()
        figures[f"{name}_steps_per_s"] = n / (time.perf_counter() - t0)
        figures[f"{name}_reload_reset_ms"] = statistics.median(reload_s) * 1e3
        figures[f"{name}_respawn_reset_ms"] = statistics.median(respawn_s) * 1e3
    return figures
