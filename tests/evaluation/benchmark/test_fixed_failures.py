"""Route failures the stack had and must not have again (issue 16), each a route, a seed and
what must not happen, driven in-process for the first stretch of the route where it failed.

- ``town_02`` seed 1: half-way through its right turn at the junction exit the ego pointed at
  the queue of the oncoming lane; the straight free-space sector read that queue as 2 m ahead
  and held the car for the rest of the episode (blocked at 40 m).
- ``town_06`` seed 0: at the stop line of the T junction three cars waited at their own line
  for the ego, rule 72 waited for them (a crossing vehicle within 30 m) until the route was
  blocked at 21 m.
- ``town_01`` seed 2: the ego stopped inside the junction for a cyclist in its turn, its rear on
  the crossing it had passed; a walker walked into it (tick 676): SUMO's walkers do not see a
  car, ours now wait for a standing ego (``world/sumo/giveway.py``).
- ``town_09`` seed 2: waiting in the junction for walkers on the exit crossing, the ego was hit
  by a car turning into its exit lane (tick 1080): SUMO's drivers did not see the ``moveToXY``
  ego there; ours brake for its true box.
- ``town_15`` seed 1: the ego left its left turn 0.5 m outside the path, angled across the kerb,
  and stopped there for a walker on the sidewalk, who walked into its front corner (tick 1399):
  the lateral feed-forward steered out of the turn early; it now aims at the pursuit point.
- ``town_21`` seed 1: standing in the junction before a crowded exit crossing, the ego was hit
  by a walker (tick 1642).
- ``town_13`` seed 2: creeping off the exit crossing it had stopped on for a walker, the ego
  was touched at its rear corner by that walker (tick 7055): walking along the car's flank
  0.28 m off, it was moved 0.36 m sideways by SUMO onto the crossing; walkers that close to a
  moving car's side now wait.
- ``town_13`` seed 0 (tick 2405) and ``town_01`` seed 1 (tick 971): creeping past a walker who
  stood on the crossing, under rule 25's walking pace (3.4 km/h), the speed PI overshot to
  1.05 m/s, over the crosswalk oracle's 1 m/s; the cap is 3.0 km/h now.
- ``town02_15`` seed 2 (Town02): stopped in its right turn on a crossing, a walker waiting on
  the kerb beside its front corner (0.95 m off the flank) for it to clear, the ego held for
  the walker within its 2 m clearance for 150 s (blocked at 624 m); a road user standing
  beside the body that its sweep passes holds it no more (``orchestrator/arbiter.py``).
- ``town02_11`` seed 2 (Town02): standing in its turn, the ego was touched at tick 1711 by a car
  that SUMO inched towards it at 0.04-0.1 m/s, which the give-way ignored (slower than
  0.3 m/s it counted as standing); a creeping mover's path is followed at its pace now.
- ``town_05`` seed 1: a cyclist whose lane the ego's nose blocked in its left turn stood 1.6 m
  before the standing ego's bumper, each waiting for the other, 68 s until the jam clearing
  took it (94 m from tick 644 to 2040): a vehicle held 10 s before a standing ego's bumper
  leaves now (``world/sumo/giveway.py``).
- ``town_01`` seed 1, further on: at the junction entry, 779 m, a cyclist 2 m before the
  standing ego's bumper, on the turn lane SUMO had mapped the ego's twin onto, followed the
  twin (its leader) while the ego waited for it, 184 s until the route was blocked: a vehicle
  standing there behind the twin for 10 s leaves.
- ``town_11`` seed 2: standing in a queue just after its left turn, 0.5 m off its lane's
  centre and angled 5 deg, the ego was touched at its rear corner (tick 6411) by a car in the
  oncoming lane whose turn rate (its lane's last polyline vertex) took its predicted path
  away while its lane bent back: the give-way follows a car's path straight on too.
- ``town02_21`` seed 1 (Town02): in its left turn the ego stood 60 s (264.6 m from tick 3090
  to 4290), then 60 s more, behind a cyclist, then a car, 4 m before its bumper that SUMO had
  wait for the ego's twin on the merging internal lane; vehicles ahead of a standing ego
  inside a junction go before it now.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.defaults import TICK_S
from asildrive.drivers.stack import StackDriver
from asildrive.episode import run_episode
from asildrive.evaluation.benchmark.monitor import RouteMonitor
from asildrive.evaluation.benchmark.run import MIN_TIMEOUT_S, RouteJob
from asildrive.world.factory import network_file
from asildrive.world.route import route_scenario, select_routes

XODR = Path(__file__).resolve().parents[3] / ".." / "shared" / "maps" / "Town02.xodr"

# (route, seed, ticks driven, the distance [m] it must get beyond by then)
FIXED = (
    ("town_02", 1, 1200, 80.0),
    ("town_06", 0, 1500, 60.0),
    ("town_01", 2, 800, 35.0),  # 48 m on fd1a8f5
    ("town_09", 2, 1200, 110.0),  # 150 m
    ("town_15", 1, 1500, 130.0),  # 173 m
    ("town_21", 1, 1800, 30.0),  # 40 m
    ("town_13", 2, 7100, 600.0),  # 624 m at the contact
    ("town_13", 0, 2500, 250.0),  # 292 m on the fix
    ("town_01", 1, 8300, 785.0),  # 136 m at tick 1100; 790 m at 8190 on the twin fix
    ("town_05", 1, 1300, 120.0),  # 138 m on the fix
    ("town_11", 2, 7500, 660.0),  # 653 m at the contact, 668 m on the fix
)
FIXED_TOWN02 = (
    ("town02_15", 2, 7500, 640.0),  # 650 m at tick 7430 on the fix
    ("town02_11", 2, 2500, 80.0),  # 92 m
    ("town02_21", 1, 3800, 330.0),  # 374 m on the fix
)


@pytest.fixture(scope="module")
def town02(tmp_path_factory):
    from asildrive.world.factory import make_world

    if not XODR.exists():
        pytest.skip(f"{XODR} is absent (never committed)")
    return make_world(net=network_file("town02", XODR, tmp_path_factory.mktemp("net")))


@pytest.mark.slow
@pytest.mark.parametrize(
    ("routes", "name", "seed", "ticks", "beyond_m"),
    [("town", *f) for f in FIXED] + [("town02", *f) for f in FIXED_TOWN02],
)
def test_a_fixed_route_failure_stays_fixed(
    request, routes: str, name: str, seed: int, ticks: int, beyond_m: float
) -> None:
    world = request.getfixturevalue("world" if routes == "town" else "town02")
    _drive(world, routes, name, seed, ticks, beyond_m)


def _drive(world, routes: str, name: str, seed: int, ticks: int, beyond_m: float) -> None:
    route = next(r for r in select_routes([routes]) if r.name == name)
    job = RouteJob(route, seed, "stack", None, None)  # type: ignore[arg-type]
    plan = world.plan_route(route)
    longest = int((MIN_TIMEOUT_S + plan.length_m / (0.1 * plan.speed_limit_mps)) / TICK_S)
    scenario = route_scenario(route, plan, longest)
    result = run_episode(
        world,
        StackDriver(),
        None,
        scenario,
        job.world_seed,
        steps=ticks,
        monitor=RouteMonitor(plan),
    )
    s = result.summary
    assert s["distance_m"] > beyond_m, (name, seed, s["outcome"], s["distance_m"])
    assert s["collisions"]["total"] == 0 and s["stop_sign_violations"] == 0
    assert s["red_light_violations"] == 0 and s["crosswalk_yield_failures"] == 0
