"""The world interface's conformance suite: the same tests for every backend.

Runs on the embedded SUMO world always, and on a CARLA server when ``CARLA_HOST`` is set
(``CARLA_PORT``, default 2000)::

    CARLA_HOST=127.0.0.1 .venv/bin/pytest tests/world/test_conformance.py -v
"""

from __future__ import annotations

import math
import os

import pytest

from asildrive.messages import ControlCommand, Turn
from asildrive.world.base import Observation
from asildrive.world.factory import load_map_view, make_world
from asildrive.world.scenario import Scenario, Traffic, random_scenario

TICK_S = 0.05
CARLA = os.environ.get("CARLA_HOST")
BACKENDS = [
    "sumo",
    pytest.param(
        "carla",
        marks=pytest.mark.skipif(
            not CARLA, reason="no CARLA server: set CARLA_HOST (and CARLA_PORT) to run on one"
        ),
    ),
]
GO = ControlCommand(throttle=0.5, brake=0.0, steer=0.0)
STOP = ControlCommand(throttle=0.0, brake=1.0, steer=0.0)


@pytest.fixture(scope="module", params=BACKENDS)
def backend(request):
    if request.param == "carla":
        world = make_world("carla", host=CARLA, port=int(os.environ.get("CARLA_PORT", "2000")))
    else:
        world = make_world()
    yield world
    world.close()


def _scenario(seed: int) -> Scenario:
    """A plain drive (no hazard) with a little traffic."""
    import dataclasses

    base = random_scenario(seed)
    return dataclasses.replace(base, traffic=Traffic(8, 8, 1, 0), faults=(), storm=None)


def _finite(obs: Observation) -> bool:
    e = obs.ego
    values = [e.x, e.y, e.yaw, e.speed_mps, e.steer, obs.lane.center_offset_m]
    values += [a.x for a in obs.actors] + [a.y for a in obs.actors]
    return all(math.isfinite(v) for v in values)


def test_a_reset_puts_the_ego_on_a_road_of_its_map(backend) -> None:
    obs = backend.reset(_scenario(3), 3)
    assert obs.tick == 0 and obs.time_s == 0.0
    roads = {r.id for r in backend.map_view.roads}
    lanes = set(backend.map_view.lanes_by_id)
    assert obs.ego.road_id in roads | lanes
    assert _finite(obs)
    assert abs(obs.lane.center_offset_m) < 1.5  # on its lane


def test_each_step_is_one_tick_of_50_ms_and_the_command_moves_the_ego(backend) -> None:
    obs = backend.reset(_scenario(4), 4)
    for k in range(1, 41):
        obs = backend.step(GO, Turn.STRAIGHT)
        assert obs.tick == k and obs.time_s == pytest.approx(k * TICK_S)
        assert _finite(obs)
    assert obs.ego.speed_mps > 1.0 and obs.ego.distance_m > 2.0
    for _ in range(60):
        obs = backend.step(STOP, Turn.STRAIGHT)
    assert obs.ego.speed_mps < 0.5


def test_the_same_seed_gives_the_same_start(backend) -> None:
    first = backend.reset(_scenario(5), 5)
    again = backend.reset(_scenario(5), 5)
    assert (first.ego.road_id, round(first.ego.x, 1), round(first.ego.y, 1)) == (
        again.ego.road_id,
        round(again.ego.x, 1),
        round(again.ego.y, 1),
    )


def test_the_map_files_give_the_map_back_without_the_simulator(backend) -> None:
    view = load_map_view(backend.map_files() | {"backend": getattr(backend, "backend", "sumo")})
    assert len(view.roads) == len(backend.map_view.roads) > 0


def test_the_observation_names_only_roads_and_lanes_of_the_map(backend) -> None:
    obs = backend.reset(_scenario(6), 6)
    for _ in range(20):
        obs = backend.step(GO, Turn.STRAIGHT)
    view = backend.map_view
    known = set(view.lanes_by_id) | set(view.crossing_ids) | {r.id for r in view.roads}
    named = {a.lane_id for a in obs.actors if a.lane_id}
    assert named and named <= known  # a walker may name the road whose sidewalk it is on
    assert obs.weather.name and obs.route.pose is not None


def test_close_then_reset_runs_again(backend) -> None:
    backend.close()
    obs = backend.reset(_scenario(7), 7)
    assert obs.tick == 0
