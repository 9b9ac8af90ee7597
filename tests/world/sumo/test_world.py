"""The SUMO world itself: the ego is synced into SUMO so NPCs react to it; turns reach the route."""

from __future__ import annotations

import math

from asildrive.messages import ControlCommand, TrafficLightState, Turn
from asildrive.world.scenario import Scenario, Traffic

EMPTY = Traffic(vehicles=0, pedestrians=0, cyclists=0, parked=0)
DRIVE = ControlCommand(throttle=0.4)
BRAKE = ControlCommand(brake=1.0)


def _longest_straight_edge(world) -> str:
    net = world.network
    edges = [e for e in net.road_edges if net.exits(e) and net.edge_length(e) >= 60.0]
    return max(sorted(edges), key=net.edge_length)


def _drive(world, command: ControlCommand, ticks: int):
    obs = None
    for _ in range(ticks):
        obs = world.step(command, None)
    return obs


def test_reset_puts_the_ego_on_its_lane(world) -> None:
    obs = world.reset(Scenario("t", traffic=EMPTY), seed=3)
    assert abs(obs.lane.center_offset_m) < 0.3
    assert obs.ego.speed_mps == 0.0 and obs.actors == ()
    obs = _drive(world, DRIVE, 60)
    assert obs.ego.speed_mps > 3.0 and obs.ego.distance_m > 5.0
    sumo_x, sumo_y = world.ls.vehicle.getPosition("ego")
    fx, fy = world.ego.front
    assert math.hypot(sumo_x - fx, sumo_y - fy) < 1.0  # SUMO's copy follows our model


def test_npc_behind_the_ego_brakes_for_it(world) -> None:
    edge = _longest_straight_edge(world)
    world.reset(Scenario("t", traffic=EMPTY, start_edge=edge), seed=1)
    _drive(world, DRIVE, 150)  # far enough ahead for the follower's insertion at 8 m/s
    ls = world.ls
    ls.route.add("follow", world.route.sumo_route())
    ls.vehicle.add("follower", "follow", departPos="0", departSpeed="8")
    obs = _drive(world, BRAKE, 200)
    assert obs.ego.speed_mps < 0.1
    assert ls.vehicle.getSpeed("follower") < 0.1
    leader = ls.vehicle.getLeader("follower", 50.0)
    assert leader is not None and leader[0] == "ego" and leader[1] >= 0.0  # beyond minGap
    assert not any(e.kind.value.startswith("collision") for e in obs.events)


def test_npc_at_a_junction_passes_in_front_of_the_ego_standing_inside_it(world) -> None:
    """A car crossing the junction into the edge a standing ego is entering goes before it,
    clear of its box (SUMO alone had it wait inside the junction for the ego's twin while the
    ego waited for it: the give-way's junction rule), and never touches it."""
    net = world.network
    edge = next(
        e
        for e in sorted(net.road_edges)
        if net.is_real_junction(e)
        and not any(x.tls_id for x in net.exits(e))
        and net.edge_length(e) >= 40.0
    )
    world.reset(Scenario("t", traffic=EMPTY, start_edge=edge), seed=1)
    obs = None
    for _ in range(600):
        obs = world.step(ControlCommand(throttle=0.3), None)
        if obs.intersection.at_intersection:
            break
    assert obs.intersection.at_intersection
    obs = _drive(world, BRAKE, 40)
    node = net.junction_of(edge)
    target = world.route.exit.to_edge  # the crosser merges into the edge the ego is entering
    cross = next(
        e
        for e in net.incoming_edges(node)
        if e != edge and any(x.to_edge == target for x in net.exits(e))
    )
    ls = world.ls
    ls.route.add("cross", [cross, target])
    start = max(net.edge_length(cross) - 30.0, 0.0)
    ls.vehicle.add("crosser", "cross", departPos=f"{start:.1f}", departSpeed="6")
    events, closest, edges = [], math.inf, set()
    for _ in range(200):
        events += world.step(BRAKE, None).events
        if "crosser" in ls.vehicle.getIDList():
            cx, cy = ls.vehicle.getPosition("crosser")
            ex, ey = world.ego.center
            closest = min(closest, math.hypot(cx - ex, cy - ey))
            edges.add(ls.vehicle.getRoadID("crosser"))
    assert target in edges  # it went on into the edge
    assert closest > 2.5
    assert not [e for e in events if e.kind.value.startswith("collision")]


def test_the_planning_turn_reaches_the_sumo_route(world) -> None:
    net = world.network
    edge = next(
        e for e in sorted(net.road_edges) if len(net.exits(e)) >= 2 and net.edge_length(e) >= 40.0
    )
    world.reset(Scenario("t", traffic=EMPTY, start_edge=edge), seed=1)
    turns = [x.turn for x in net.exits(edge)]
    wanted = next(t for t in turns if t is not world.route.exit.turn)

    world.step(ControlCommand(), wanted)
    world.step(ControlCommand(), None)
    assert world.route.exit.turn is wanted
    assert list(world.ls.vehicle.getRoute("ego"))[-1] == world.route.exit.to_edge
    assert wanted in (Turn.LEFT, Turn.RIGHT, Turn.STRAIGHT)


def test_observation_carries_what_replay_needs(world) -> None:
    world.reset(
        Scenario("t", traffic=Traffic(vehicles=15, pedestrians=15, cyclists=2, parked=4)), seed=2
    )
    obs = _drive(world, DRIVE, 40)
    assert obs.path and len(obs.path[0]) == 2
    assert all(a.length_m > 0 and a.width_m > 0 for a in obs.actors)
    assert set(obs.relations) == {a.id for a in obs.actors}
    assert all(isinstance(li.state, TrafficLightState) for li in obs.lights)
