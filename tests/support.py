"""Helpers that several test modules share (on pytest's ``pythonpath``): synthetic observations,
an ego placed on a lane of the embedded world, episodes read back, and the crosswalk check that
both perception modes must pass."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.messages import (
    ControlCommand,
    IntersectionInfo,
    LaneGeometry,
    RoadInfo,
    SensorFault,
    TrafficLightInfo,
    TrafficLightState,
)
from asildrive.perception.factory import PerceptionOptions
from asildrive.world.base import ActorState, EgoState, Observation
from asildrive.world.ego import EgoVehicle
from asildrive.world.geometry import point_along
from asildrive.world.scenario import Scenario, Traffic, load_scenario
from asildrive.world.weather import Weather

EGO_LENGTH = 4.7  # the synthetic ego: centre at the origin, front bumper at x = 2.35
EMPTY = Traffic(vehicles=0, pedestrians=0, cyclists=0, parked=0)
BRAKE = ControlCommand(brake=1.0)
NO_LIGHT = TrafficLightInfo(TrafficLightState.NONE, 100.0)


def ego_state(x: float = 0.0, y: float = 0.0, yaw: float = 0.0, speed: float = 0.0) -> EgoState:
    return EgoState(x, y, yaw, speed, 0.0, 0.0, EGO_LENGTH, 2.1, "E0", 0.0)


def observation(
    actors: tuple[ActorState, ...] = (),
    *,
    tick: int = 0,
    weather: Weather | None = None,
    ego: EgoState | None = None,
    lane: LaneGeometry | None = None,
    light: TrafficLightInfo = NO_LIGHT,
    occluded: frozenset[str] = frozenset(),
    faults: tuple[SensorFault, ...] = (),
) -> Observation:
    """A world observation built by hand: the ego at the origin facing +x unless given."""
    return Observation(
        tick=tick,
        time_s=tick * 0.05,
        ego=ego or ego_state(),
        actors=actors,
        lane=lane or LaneGeometry(),
        intersection=IntersectionInfo(),
        traffic_light=light,
        road=RoadInfo(),
        weather=weather or Weather(),
        weather_trend="stable",
        cross_traffic_observable=True,
        occluded_ids=occluded,
        faults=faults,
    )


def place(
    world, edge: str, along: float, weather: str, left: float = 0.0, dyaw: float = 0.0
) -> Observation:
    """The observation with the ego's centre ``along`` m down ``edge``'s lane, ``left`` m
    beside its centre line, turned ``dyaw``; moved in hops of at most 40 m so the world's
    path projection follows."""
    world.reset(Scenario("t", traffic=EMPTY, start_edge=edge, weather=weather), seed=1)
    shape = world.network.lane_shape(world.network.driving_lane(edge))
    start = min(8.0, 0.3 * world.network.edge_length(edge))
    obs = None
    for s in [*np.arange(start + 40.0, along, 40.0), along]:
        x, y, h = point_along(shape, float(s))
        x, y = x - math.sin(h) * left, y + math.cos(h) * left
        yaw = h + dyaw
        ego = EgoVehicle(0.0, 0.0, yaw)
        back = ego.params.length_m / 2.0 - ego.params.rear_overhang_m  # centre -> rear axle
        world.ego = EgoVehicle(x - back * math.cos(yaw), y - back * math.sin(yaw), yaw)
        obs = world.step(BRAKE, None)
    return obs


def read_trace(folder: Path) -> list[dict]:
    return [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]


def untimed(trace: list[dict]) -> list[dict]:
    """A trace without its timing fields (two runs of one scenario and seed compare equal)."""
    from asildrive.messages import TIMING_FIELDS

    for tick in trace:
        for key in TIMING_FIELDS:
            tick["decision"].pop(key, None)
    return trace


def episode(
    world,
    name: str,
    folder: Path,
    seed: int = 1,
    steps: int | None = None,
    perception: PerceptionOptions | None = None,
) -> tuple[dict, list[dict]]:
    """Run a shipped scenario into ``folder``: its summary and its trace lines."""
    scenario = load_scenario(name, seed)
    driver = StackDriver()
    result = run_episode(world, driver, perception, scenario, seed, out_dir=folder, steps=steps)
    return result.summary, read_trace(folder)


def assert_stops_for_walker_on_crosswalk(summary: dict, trace: list[dict]) -> None:
    """No yield failure or collision, and the ego all but stopped while a pedestrian stood on
    the crosswalk within 12 m."""
    assert summary["crosswalk_yield_failures"] == 0 and summary["collisions"]["total"] == 0
    on_crosswalk = [
        t
        for t in trace
        if any(
            o["kind"] == "pedestrian" and o["on_crosswalk"] and o["distance_m"] < 12
            for o in t["perception"]["objects"]
        )
    ]
    assert on_crosswalk
    assert min(t["perception"]["ego_speed_kmh"] for t in on_crosswalk) < 1.0


# --- jobs for the process-pool tests (module level: pickled into spawned workers) -------------


@dataclasses.dataclass(frozen=True)
class PoolJob:
    name: str
    marker: Path

    @property
    def key(self) -> str:
        return self.name


def pool_job_work(job: PoolJob) -> str:
    """``die``: the worker process dies; ``raise``: the job raises (``raise_unpicklable``: with
    an error that does not pickle); ``die_once``: dies the first
    time (a marker file tells), then succeeds; anything else: returns its key in capitals."""
    import os

    if job.name == "die":
        os._exit(3)
    if job.name == "raise":
        raise ValueError("a bad episode")
    if job.name == "raise_unpicklable":  # as libsumo's errors: they hold a SWIG object
        error = RuntimeError("no valid route")
        error.handle = lambda: None  # type: ignore[attr-defined]
        raise error
    if job.name == "die_once" and not job.marker.exists():
        job.marker.write_text("died")
        os._exit(3)
    return job.name.upper()


def pool_second_worker_late(flag: Path) -> None:
    """A pool initializer: the first worker to start goes on, every other one starts 1 s late
    (so a job the pool accepts can wait unstarted while the first worker dies)."""
    import os
    import time

    try:
        os.close(os.open(flag, os.O_CREAT | os.O_EXCL))
    except FileExistsError:
        time.sleep(1.0)


# A 313 m route of our town with a red light: fast drivers finish it in seconds (benchmark tests)
SHORT_ROUTE = """schema: asildrive.routes/1
network: town
routes:
  - name: short
    split: test
    start: e_c1_c2
    turns: [straight, left, straight]
    weather: ClearNoon
    hazards: [{kind: red_light, road: e_c2_e1}]
"""
