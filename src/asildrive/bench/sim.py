"""``asildrive bench sim``: closed-loop ticks/s against bare SUMO steps/s of the same scenario."""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Any

from asildrive.drivers.stack import StackDriver
from asildrive.episode import run_episode
from asildrive.world.scenario import Scenario, Traffic

BENCH_TRAFFIC = Traffic(vehicles=30, pedestrians=30, cyclists=0, parked=4)


def bench_scenario(ticks: int) -> Scenario:
    return Scenario(
        name="bench",
        weather="ClearNoon",
        traffic=BENCH_TRAFFIC,
        ego_speed_kmh=20.0,
        steps=ticks,
        target_distance_m=1e5,
    )


def bench_sim(ticks: int = 2000, seed: int = 0) -> dict[str, float]:
    """One core: world + privileged perception + stack + PID + trace, then SUMO alone."""
    from asildrive.world.factory import make_world

    cores = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    if cores:
        os.sched_setaffinity(0, {min(cores)})  # one core, as the goal is stated
    try:
        return _measure(make_world(), ticks, seed)
    finally:
        if cores:
            os.sched_setaffinity(0, cores)


def _measure(world: Any, ticks: int, seed: int) -> dict[str, float]:
    scenario = bench_scenario(ticks)
    driver = StackDriver()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        run_episode(world, driver, None, scenario, seed, out_dir=out, steps=50)  # warm caches
        t0 = time.perf_counter()
        result = run_episode(world, driver, None, scenario, seed, out_dir=out, steps=ticks)
        closed = result.ticks / (time.perf_counter() - t0)
    actors = len(world.reset(scenario, seed).actors)
    bare = world.bare_steps_per_s(ticks)  # the backend alone, from the state reset left
    return {
        "ticks_per_s": closed,
        "sumo_steps_per_s": bare,
        "ratio": closed / bare,
        "ticks": float(result.ticks),
        "actors_in_range": float(actors),
    }
