"""A fixed route's RouteView (issue 14): the turns of its next junctions with distances that
shrink as the ego drives, and the ego's pose."""

from __future__ import annotations

import dataclasses
import itertools

from asildrive.messages import ControlCommand, Turn
from asildrive.world.scenario import load_scenario


def test_route_view_lists_the_fixed_routes_turns(world) -> None:
    net = world.network
    route = ["e_c1_c2", "e_c2_e1", "e_e1_n2", "e_n2_n1", "e_n1_nw"]
    sc = dataclasses.replace(load_scenario("random", 3), start_edge=route[0], route=tuple(route))
    first = world.reset(sc, 3).route
    turns = [t.turn for t in first.turns]
    expected = [
        next(e.turn for e in net.exits(a) if e.to_edge == b) for a, b in itertools.pairwise(route)
    ]
    assert turns == expected and Turn.LEFT in turns
    assert all(a.distance_m < b.distance_m for a, b in itertools.pairwise(first.turns))
    obs = world.reset(sc, 3)
    for _ in range(60):
        obs = world.step(ControlCommand(throttle=0.6), None)
    later = obs.route
    moved = first.turns[0].distance_m - later.turns[0].distance_m
    assert moved > 1.0 and abs(moved - obs.ego.distance_m) < 1.5
    assert later.pose == (obs.ego.x, obs.ego.y, obs.ego.yaw)
