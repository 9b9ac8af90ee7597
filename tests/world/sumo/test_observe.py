"""The observer's lane relations: what the perception's relations and crosswalk flags start from."""

from __future__ import annotations

from asildrive.messages import ControlCommand, LaneRelation, ObjectClass
from asildrive.world.base import ActorState
from asildrive.world.sumo.observe import _relation


def _walker(road: str) -> ActorState:
    return ActorState("p1", ObjectClass.PEDESTRIAN, 0.0, 0.0, 0.0, 1.2, 0.5, 0.5, road)


def _relation_of(road: str, crossings: frozenset[str]) -> LaneRelation:
    return _relation(_walker(road), frozenset(), set(), set(), crossings, ":n_c1_")


def test_a_walker_is_on_a_crosswalk_only_on_a_crossing_of_the_network() -> None:
    crossings = frozenset({":n_c1_c0", ":n_c1_c1", ":12_c0"})
    assert _relation_of(":n_c1_c0", crossings) is LaneRelation.CROSSING
    assert _relation_of(":12_c0", crossings) is LaneRelation.CROSSING
    # the junction's id holds "_c": its walking areas (kerb corners) are not crossings
    assert _relation_of(":n_c1_w0", crossings) is LaneRelation.SIDEWALK
    assert _relation_of(":n_c1_w1", crossings) is LaneRelation.SIDEWALK
    assert _relation_of("e_c2_c1", crossings) is LaneRelation.SIDEWALK  # a sidewalk's edge
    assert _relation_of("", crossings) is LaneRelation.UNKNOWN


def test_walkers_in_a_drive_are_on_a_crosswalk_exactly_on_the_networks_crossings(world) -> None:
    from asildrive.world.scenario import Scenario, Traffic

    # seed 1 starts the ego beside junction n_c1, whose walking areas ":n_c1_w*" hold "_c"
    world.reset(Scenario("t", traffic=Traffic(vehicles=0, pedestrians=40, cyclists=0, parked=0)), 1)
    crossings = frozenset(c.id for c in world.network.crossings)
    seen = set()
    obs = None
    for _ in range(400):
        obs = world.step(ControlCommand(brake=1.0), None)
        for a in obs.actors:
            if a.kind is ObjectClass.PEDESTRIAN:
                relation = obs.relations[a.id]
                assert (relation is LaneRelation.CROSSING) == (a.lane_id in crossings), a.lane_id
                if a.lane_id.startswith(":n_c") and "_w" in a.lane_id:
                    seen.add(relation)  # on a walking area of n_c1 or n_c2: a kerb corner
    assert seen == {LaneRelation.SIDEWALK}
