"""Background movers brake for the ego's true box: a car turning into a standing ego brakes,
one passing in the next lane or driving away does not; a walker walking into it waits and goes
on when the ego has left; a walker held while the ego stands leaves after WALKER_JAM_S."""

from __future__ import annotations

import math

from asildrive.defaults import TICK_S
from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState
from asildrive.world.ego import EgoVehicle
from asildrive.world.sumo.giveway import MAX_DECEL_MPS2, VEHICLE_JAM_S, WALKER_JAM_S, GiveWay


class _Calls:
    """Records the libsumo calls the give-way makes (the domain objects' setters)."""

    def __init__(self) -> None:
        self.log: list[tuple[str, str, float | None]] = []
        self.params: list[tuple[str, str, str]] = []  # setParameter calls, apart
        self.leaders: dict[str, tuple[str, float]] = {}  # what getLeader answers
        self.TraCIException = RuntimeError
        self.vehicle = _Domain(self.log, "vehicle", self.params)
        self.vehicle.leaders = self.leaders
        self.person = _Domain(self.log, "person", self.params)


class _Domain:
    def __init__(self, log: list, name: str, params: list) -> None:
        self.log, self.name, self.params = log, name, params

    def setSpeed(self, oid: str, speed: float) -> None:  # noqa: N802 (libsumo's name)
        self.log.append((f"{self.name}.setSpeed", oid, speed))

    def getLeader(self, oid: str, dist: float = 100.0):  # noqa: N802 (libsumo's name)
        return self.leaders.get(oid)

    def remove(self, oid: str) -> None:
        self.log.append((f"{self.name}.remove", oid, None))

    def setParameter(self, oid: str, key: str, value: str) -> None:  # noqa: N802
        self.params.append((oid, key, value))


def _ego(speed: float = 0.0) -> EgoVehicle:
    """An ego whose centre is at the origin, heading east."""
    ego = EgoVehicle(0.0, 0.0, 0.0, speed)
    cx, _ = ego.center
    ego.x -= cx
    return ego


def _car(aid: str, x: float, y: float, yaw: float, speed: float) -> ActorState:
    return ActorState(aid, ObjectClass.VEHICLE, x, y, yaw, speed, 4.6, 1.9)


def _walker(aid: str, x: float, y: float, yaw: float, speed: float) -> ActorState:
    return ActorState(aid, ObjectClass.PEDESTRIAN, x, y, yaw, speed, 0.5, 0.5)


def test_a_car_heading_into_a_standing_ego_brakes_one_beside_or_away_does_not() -> None:
    ls, gw = _Calls(), GiveWay()
    into = _car("v_into", 0.0, -10.0, math.pi / 2, 6.0)  # from the south, 10 m off: 1.3 s
    beside = _car("v_beside", -12.0, 3.5, 0.0, 6.0)  # the next lane, passing
    away = _car("v_away", 8.0, 0.0, 0.0, 6.0)  # ahead, driving away
    parked = ActorState(
        "p", ObjectClass.VEHICLE, 0.0, -5.0, math.pi / 2, 6.0, 4.6, 1.9, parked=True
    )
    gw.apply(ls, _ego(), [into, beside, away, parked])
    assert [c[1] for c in ls.log] == ["v_into"]
    ((_, _, speed),) = ls.log
    assert 6.0 - MAX_DECEL_MPS2 * TICK_S - 1e-9 <= speed < 6.0


def test_a_held_car_goes_on_when_the_ego_has_left() -> None:
    ls, gw = _Calls(), GiveWay()
    gw.apply(ls, _ego(), [_car("v", 0.0, -10.0, math.pi / 2, 6.0)])
    standing = _car("v", 0.0, -4.5, math.pi / 2, 0.0)  # stopped short of the ego
    gw.apply(ls, _ego(), [standing])
    assert ls.log[-1] == ("vehicle.setSpeed", "v", 0.0)  # held: it would start into the ego
    gone = _ego()
    gone.x += 30.0
    gw.apply(ls, gone, [standing])
    assert ls.log[-1] == ("vehicle.setSpeed", "v", -1.0)  # SUMO's own driving again


def test_a_walker_walking_into_the_ego_waits_and_then_goes_on_at_its_own_pace() -> None:
    ls, gw = _Calls(), GiveWay()
    gw.apply(ls, _ego(), [_walker("w", 0.0, 2.5, -math.pi / 2, 1.3)])  # towards its side
    assert ls.log == [("person.setSpeed", "w", 0.0)]
    side = _walker("w_side", -3.0, 1.5, 0.0, 1.3)  # along its side, 0.2 m clear of it
    gw.apply(ls, _ego(), [_walker("w", 0.0, 2.5, -math.pi / 2, 0.0), side])
    assert [c[1] for c in ls.log] == ["w", "w"]
    gone = _ego()
    gone.x -= 30.0
    gw.apply(ls, gone, [_walker("w", 0.0, 2.5, -math.pi / 2, 0.0)])
    # its type's speed again (-1), not the speed observed when it was held: that is below the
    # pace the striping model was told, and would ratchet a walker held again and again down
    assert ls.log[-1] == ("person.setSpeed", "w", -1.0)
    gw.apply(ls, _ego(), [_walker("w", 0.0, 2.5, -math.pi / 2, 1.2)])  # held again
    assert ls.log[-1] == ("person.setSpeed", "w", 0.0)
    gw.release_all(ls)
    assert ls.log[-1] == ("person.setSpeed", "w", -1.0)
    assert not (gw.held_walkers or gw.held_vehicles or gw.held_ticks)


def test_a_walker_held_while_the_ego_stands_leaves_after_the_jam_time() -> None:
    ls, gw = _Calls(), GiveWay()
    waiting = _walker("w", 0.0, 2.5, -math.pi / 2, 1.3)
    ticks = round(WALKER_JAM_S / TICK_S)
    gone = [gw.apply(ls, _ego(), [waiting]).walkers for _ in range(ticks)]
    assert gone[-1] == 1 and sum(gone) == 1
    assert ls.log[-1] == ("person.remove", "w", None)
    assert ("person.remove", "w", None) not in ls.log[:-1]


def test_the_same_poses_give_the_same_holds() -> None:
    actors = [_car("a", 0.0, -10.0, math.pi / 2, 6.0), _walker("w", 0.0, 2.5, -math.pi / 2, 1.3)]
    runs = []
    for _ in range(2):
        ls, gw = _Calls(), GiveWay()
        for _ in range(3):
            gw.apply(ls, _ego(), actors)
        runs.append(ls.log)
    assert runs[0] == runs[1]


def test_a_moving_ego_yields_to_a_walker_ahead_and_one_at_its_flank_waits() -> None:
    """Walkers wait for a moving car only where they would walk into its flank or rear (town_02
    seed 1: a walker on the corner walked into the side of the ego creeping at 0.8 m/s). One
    crossing in front of it is the driver's to yield to: the crosswalk oracle judges that."""
    ls, gw = _Calls(), GiveWay()
    ahead = _walker("w_ahead", 6.0, 2.0, -math.pi / 2, 1.3)  # crossing 3.6 m before the bumper
    flank = _walker("w_flank", -0.5, 2.0, -math.pi / 2, 1.3)  # towards its side
    gw.apply(ls, _ego(speed=3.0), [ahead, flank])
    assert ls.log == [("person.setSpeed", "w_flank", 0.0)]


def test_a_walker_right_beside_a_moving_ego_waits_one_walking_away_or_further_off_does_not() -> (
    None
):
    """town_13 seed 2: a walker walked along the ego's flank 0.28 m from its side, and SUMO
    moved it 0.36 m sideways onto the crossing the car's rear stood on, into its corner. A
    walker that close to a moving car's side waits whatever its own path; one walking away, one
    further off, and one beside a standing car (SUMO's walkers do not meet a standing one) go
    on."""
    half = EgoVehicle(0.0, 0.0, 0.0, 0.0).params.width_m / 2.0
    along = _walker("w_along", -1.0, -(half + 0.25 + 0.28), 0.0, 1.3)  # parallel, 0.28 m off
    away = _walker("w_away", -0.5, half + 0.25 + 0.2, math.pi / 2, 1.3)  # stepping away
    off = _walker("w_off", -1.0, half + 0.25 + 0.6, math.pi, 1.3)  # parallel, 0.6 m off
    ls, gw = _Calls(), GiveWay()
    gw.apply(ls, _ego(speed=1.0), [along, away, off])
    assert ls.log == [("person.setSpeed", "w_along", 0.0)]
    ls = _Calls()
    GiveWay().apply(ls, _ego(speed=0.0), [along])
    assert ls.log == []


def test_walkers_near_a_standing_ego_cross_in_front_of_it_and_yield_to_it_moving() -> None:
    """town_21 seed 2: at the all-way stop a walker waited 30 s at the crossing (SUMO's walkers
    yield to any car where they have no priority) for the ego that stood for it. Walkers near a
    standing ego do not yield to it (SUMO's junctionModel.ignoreIDs); once it moves they do."""
    ls, gw = _Calls(), GiveWay()
    near = _walker("w_near", 8.0, 4.0, -math.pi / 2, 1.3)
    far = _walker("w_far", 40.0, 4.0, -math.pi / 2, 1.3)
    gw.apply(ls, _ego(), [near, far])
    gw.apply(ls, _ego(), [near, far])  # told once
    assert ls.params == [("w_near", "junctionModel.ignoreIDs", "ego")]
    gw.apply(ls, _ego(speed=2.0), [near, far])
    assert ls.params[-1] == ("w_near", "junctionModel.ignoreIDs", "")
    gw.apply(ls, _ego(), [near])
    gw.release_all(ls)  # a respawn: every walker yields as SUMO has it again
    assert ls.params[-1] == ("w_near", "junctionModel.ignoreIDs", "") and not gw.crossing


def test_a_walker_beside_the_flank_angled_in_waits_and_one_held_facing_away_goes() -> None:
    """Beside the car's middle 0.25 m off, angled 6 deg towards it: its path meets the car's
    front part, and it waits all the same (the flank rule holds whatever its path). A held
    walker that stands facing away from the car is not held on for standing."""
    half = EgoVehicle(0.0, 0.0, 0.0, 0.0).params.width_m / 2.0
    angled = _walker("w_in", 1.0, -(half + 0.25 + 0.25), math.radians(6.0), 1.3)
    ls, gw = _Calls(), GiveWay()
    gw.apply(ls, _ego(speed=0.5), [angled])  # its path meets the car 1.9 m ahead of its centre
    assert ls.log == [("person.setSpeed", "w_in", 0.0)]
    turned = _walker("w_in", 1.0, -(half + 0.25 + 0.25), -math.pi / 2, 0.0)  # now faces away
    gw.apply(ls, _ego(speed=0.5), [turned])
    assert ls.log[-1] == ("person.setSpeed", "w_in", -1.0)


def test_only_walkers_ahead_of_a_standing_ego_cross_before_it_and_creeping_keeps_it() -> None:
    ls, gw = _Calls(), GiveWay()
    ahead = _walker("w_ahead", 6.0, 3.0, -math.pi / 2, 1.3)
    beside = _walker("w_beside", 0.0, 3.0, -math.pi / 2, 1.3)
    behind = _walker("w_behind", -6.0, 3.0, -math.pi / 2, 1.3)
    gw.apply(ls, _ego(), [ahead, beside, behind])
    assert ls.params == [("w_ahead", "junctionModel.ignoreIDs", "ego")]
    gw.apply(ls, _ego(speed=0.6), [ahead, beside, behind])  # creeping off: no flicker
    assert len(ls.params) == 1 and gw.crossing == {"w_ahead"}
    gw.apply(ls, _ego(speed=1.2), [ahead, beside, behind])  # driving off: yielded to again
    assert ls.params[-1] == ("w_ahead", "junctionModel.ignoreIDs", "") and not gw.crossing


def test_vehicles_ahead_of_a_standing_ego_inside_a_junction_go_before_it() -> None:
    """Town02 route 21 seed 1: a cyclist stood 4 m before the standing ego's bumper inside the
    junction for 60 s, SUMO having it follow the ego's twin on the merging internal lane (gap
    0.1 m) while the ego waited for it. Vehicles ahead of a standing ego inside a junction do
    not yield to it (junctionModel.ignoreIDs); on a normal lane, beside it or once it drives
    off they do."""
    ls, gw = _Calls(), GiveWay()

    def vehicle(aid: str, x: float, lane: str, kind: ObjectClass = ObjectClass.VEHICLE):
        return ActorState(aid, kind, x, 2.0, math.pi / 2, 0.0, 1.6, 0.65, lane_id=lane)

    cyclist = vehicle("b_ahead", 7.0, ":188_4_0", ObjectClass.CYCLIST)
    on_lane = vehicle("v_lane", 7.0, "8_1")
    beside = vehicle("v_beside", 0.0, ":188_3_0")
    gw.apply(ls, _ego(), [cyclist, on_lane, beside])
    gw.apply(ls, _ego(), [cyclist, on_lane, beside])  # told once
    assert ls.params == [("b_ahead", "junctionModel.ignoreIDs", "ego")] and gw.passing == {
        "b_ahead"
    }
    left = vehicle(
        "b_ahead", 9.0, "8_1", ObjectClass.CYCLIST
    )  # out of the junction: as SUMO has it
    gw.apply(ls, _ego(), [left, on_lane, beside])
    assert ls.params[-1] == ("b_ahead", "junctionModel.ignoreIDs", "") and not gw.passing
    gw.apply(ls, _ego(), [cyclist])
    assert ls.params[-1] == ("b_ahead", "junctionModel.ignoreIDs", "ego") and gw.passing
    gw.apply(ls, _ego(speed=1.2), [cyclist])  # driving off: yielded to again
    assert ls.params[-1] == ("b_ahead", "junctionModel.ignoreIDs", "") and not gw.passing


def test_a_vehicle_held_standing_before_a_standing_egos_bumper_leaves_after_the_jam_time() -> None:
    """town_05 seed 1: a cyclist whose lane the standing ego's nose blocked stood before its
    bumper for 68 s, each waiting for the other (SUMO's vehicles do not steer around a
    car). Held standing in front of the standing ego for VEHICLE_JAM_S, it leaves; one held
    beside the ego, or in front of a moving one, stays held."""
    ls, gw = _Calls(), GiveWay()
    blocking = _car("v_front", 5.2, 0.5, math.pi, 0.0)  # facing the nose, 0.4 m off it
    beside = _car("v_side", 0.0, 3.0, -math.pi / 2, 0.0)  # into the flank, beside the car
    gw.held_vehicles = {"v_front": 0.0, "v_side": 0.0}  # held last tick
    ticks = round(VEHICLE_JAM_S / TICK_S)
    gone = [gw.apply(ls, _ego(), [blocking, beside]).vehicles for _ in range(ticks)]
    assert gone[-1] == 1 and sum(gone) == 1
    assert ("vehicle.remove", "v_front", None) in ls.log
    assert ("vehicle.remove", "v_side", None) not in ls.log
    assert gw.held_vehicles == {"v_side": 0.0} and "v_front" not in gw.blocking_ticks
    ls, gw = _Calls(), GiveWay()
    gw.held_vehicles = {"v_front": 0.0}
    moving = [gw.apply(ls, _ego(speed=0.5), [blocking]).vehicles for _ in range(ticks)]
    assert sum(moving) == 0 and gw.held_vehicles == {"v_front": 0.0}
    ls, gw = _Calls(), GiveWay()  # a break in the hold starts the count again
    gw.held_vehicles = {"v_front": 0.0}
    gone = [gw.apply(ls, _ego(), [blocking]).vehicles for _ in range(ticks - 1)]
    gw.apply(ls, _ego(speed=0.5), [blocking])
    gone += [gw.apply(ls, _ego(), [blocking]).vehicles for _ in range(ticks - 1)]
    assert sum(gone) == 0 and gw.blocking_ticks == {"v_front": ticks - 1}


def test_a_car_whose_turn_takes_it_away_but_whose_heading_runs_into_the_ego_brakes() -> None:
    """Its turn rate is the last vertex of its lane, not where the lane bends next: the path
    straight on counts too (town_11 seed 2, a car in the oncoming lane touching the rear corner
    of a standing ego)."""
    ls, gw = _Calls(), GiveWay()
    yaw = math.pi + math.radians(8.0)  # coming west along the ego's left, angled in by 8 deg
    turning = math.radians(0.7)  # ... and turning right, away from it, by 0.7 deg a tick
    gw.apply(ls, _ego(), [_car("v", 60.0, 2.9, yaw + turning, 6.5)])  # far off: its heading
    assert ls.log == []
    gw.apply(ls, _ego(), [_car("v", 10.0, 2.9, yaw, 6.5)])
    assert [c[1] for c in ls.log] == ["v"] and ls.log[0][2] < 6.5
    ls, gw = _Calls(), GiveWay()  # one passing parallel, turning the same, is left alone
    gw.apply(ls, _ego(), [_car("w", 60.0, 3.5, math.pi + turning, 6.5)])
    gw.apply(ls, _ego(), [_car("w", 10.0, 3.5, math.pi, 6.5)])
    assert ls.log == []


def test_a_vehicle_standing_behind_the_twin_before_a_standing_egos_bumper_leaves() -> None:
    """town_01 seed 1: SUMO put the ego's twin on the turn lane of a cyclist 2 m before the
    standing ego's bumper; the cyclist followed the twin (its leader, -2.3 m) while the ego
    waited for it. Standing there behind the twin for VEHICLE_JAM_S it leaves; one whose
    leader is another car, or behind the ego, stays."""
    ls, gw = _Calls(), GiveWay()
    cyclist = ActorState("b", ObjectClass.CYCLIST, 4.4, 2.7, math.pi / 2, 0.0, 1.8, 0.65)
    queued = _car("v_queue", 9.0, 0.0, 0.0, 0.0)  # a queue ahead: its leader is a car
    behind = _car("v_behind", -7.0, 0.0, 0.0, 0.0)
    ls.leaders.update({"b": ("ego", -2.3), "v_queue": ("v9", 3.0), "v_behind": ("ego", 2.0)})
    ticks = round(VEHICLE_JAM_S / TICK_S)
    gone = [gw.apply(ls, _ego(), [cyclist, queued, behind]).vehicles for _ in range(ticks)]
    assert gone[-1] == 1 and sum(gone) == 1
    assert [c for c in ls.log if c[0] == "vehicle.remove"] == [("vehicle.remove", "b", None)]
    ls, gw = _Calls(), GiveWay()  # while the ego moves, nothing is counted
    ls.leaders["b"] = ("ego", -2.3)
    moving = [gw.apply(ls, _ego(speed=0.5), [cyclist]).vehicles for _ in range(ticks)]
    assert sum(moving) == 0 and not gw.blocking_ticks
