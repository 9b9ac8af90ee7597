"""Background road users brake for the ego where it really is, as CARLA's do.

SUMO's drivers see the ego only through the lane it is mapped to and the links it announces:
moved each tick with ``moveToXY``, standing inside a junction or off its lane's centre, it is
invisible to a car turning into its exit lane, and SUMO's walkers walk on along their crossing
or sidewalk into a car that stands on it. CARLA's Traffic Manager has a collision stage that
brakes a vehicle for any actor in its path, the ego included, and the Leaderboard's walkers do
not walk into cars. So here, before each SUMO step, every background mover near the ego whose
own motion over the next ``HORIZON_S`` (constant speed and turn rate) would bring its box onto
the ego's (the ego's motion predicted the same way) is held: a vehicle brakes as hard as it
must to stop short, at most ``MAX_DECEL_MPS2`` (SUMO's car decel: one the ego cuts in
front of too closely still hits it); a walker waits for a standing ego, and for a moving one
whose flank or rear it would walk into or walks right beside (SUMO shifts a walker sideways
where its sidewalk meets a crossing); a moving ego must yield to a walker in front of it
itself: the crosswalk oracle judges that. Both go on when the conflict is gone. A walker
held ``WALKER_JAM_S`` (each waits for the other: SUMO's walkers cannot step
around a car) leaves the simulation, as the gridlocked vehicles of ``jams`` do. At a
crossing, SUMO's walkers yield to cars where they have no priority; a car that stands for them
is not yielded to (they cross in front of it, as people do). Inside a junction the same holds
for vehicles: SUMO's junction logic sees the ego only as the twin mapped onto its route's lane,
and a car or cyclist standing in front of the ego's bumper waits for that twin (a foe link it
has to let pass, or the "leader" on a lane merging with the twin's) while the ego waits for
it; one inside a junction ahead of a standing ego does not yield to it, and one held
``VEHICLE_JAM_S`` before a standing ego's bumper leaves, as does one standing there that long
behind the twin (SUMO's leader of it: the twin mapped onto its lane).

Scenario hazards' scripted actors are left to their scripts, parked cars do not move. The
result depends only on the poses (and on SUMO's leader of a vehicle standing before a standing
ego): the same episode and seed give the same traffic.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from typing import Any, NamedTuple

from asildrive.defaults import EGO_LENGTH_M, TICK_S
from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState
from asildrive.world.ego import EgoVehicle
from asildrive.world.geometry import box_corners, convex_overlap
from asildrive.world.sumo.spawn import EGO_ID

HORIZON_S = 2.0  # [s] how far ahead a mover's path is followed
STEP_S = 0.25  # [s] ... in steps of this
VEHICLE_MARGIN_M = 0.3  # [m] the ego's box grown by this on every side for a driver ...
WALKER_MARGIN_M = 0.1  # [m] ... and for a walker (who passes a car's side close by)
WALKER_JAM_S = 10.0  # [s] a walker held this long without a break is in a deadlock (it waits
# for the ego, the ego for it): it leaves, as jams.py's gridlocked vehicles do
VEHICLE_JAM_S = 10.0  # [s] ... and so does a vehicle held standing before the bumper of the
# standing ego: its path runs through the ego's box, the ego's through it (SUMO's vehicles do
# not steer around a car: town_05 seed 1, a cyclist whose lane the ego's nose blocked, 68 s
# until jams.py took it)
MAX_DECEL_MPS2 = 4.5  # [m/s^2] the hardest a background driver brakes for the ego: SUMO's
# default car decel, which its default speed mode caps ``setSpeed`` at anyway
MIN_DECEL_MPS2 = 1.5  # [m/s^2] the gentlest braking once it has to slow down at all
STOP_SHORT_M = 1.0  # [m] a vehicle aims to stand this far before the conflict
MOVING_MPS = 0.3  # [m/s] slower than this a mover stands ...
CREEP_MPS = 0.02  # [m/s] ... but from this on it creeps, and its path is followed at its own
# pace: SUMO inches a car waiting in a junction forward at 0.04-0.1 m/s, into a standing ego's
# corner (Town02 route 11 seed 2, tick 1711)
FRONT_ZONE_M = EGO_LENGTH_M / 2.0 - 1.0  # [m] a walker meeting a moving ego further ahead than
# this (of its centre: the front metre) is in front of it, where the ego must yield; one
# meeting its flank or rear walks into it, and waits
FLANK_MARGIN_M = 0.4  # [m] a walker this close to the car's flank or rear and not walking
# away from it waits, whatever its path: SUMO moves a walker sideways by up to this where its
# sidewalk meets a crossing (town_13 seed 2: 0.36 m, into the rear corner of the ego that had
# just cleared the crossing)
PROBE_MPS = 3.0  # [m/s] a held vehicle that stands is released only if at this speed it
# would not meet the ego (a held walker: at its own speed)
MIN_RADIUS_M = 5.0  # [m] the tightest turn a mover's path is followed on
NEAR_M = 30.0  # [m] movers further from the ego than this are not checked
CROSS_NEAR_M = 20.0  # [m] walkers this near a standing ego, ahead of it, cross in front of it
CROSS_RELEASE_MPS = 1.0  # [m/s] ... until it drives off at this speed (they yield to it again)
IGNORE_KEY = "junctionModel.ignoreIDs"  # SUMO's per-person or per-vehicle list of the vehicles
# it does not yield to
JUNCTION_PREFIX = ":"  # SUMO's internal (junction) lanes
_TIMES = tuple(STEP_S * k for k in range(0, int(HORIZON_S / STEP_S) + 1))


class Gone(NamedTuple):
    """The deadlocked movers a tick's give-way took out of the simulation."""

    walkers: int
    vehicles: int


@dataclasses.dataclass
class GiveWay:
    """Which movers are held for the ego, and the last headings (turn rates) of those near it."""

    held_vehicles: dict[str, float] = dataclasses.field(default_factory=dict)  # id -> speed
    held_walkers: dict[str, float] = dataclasses.field(default_factory=dict)  # id -> its pace
    # when held (the speed its path is probed at while it stands)
    held_ticks: dict[str, int] = dataclasses.field(default_factory=dict)  # walker id -> ticks
    blocking_ticks: dict[str, int] = dataclasses.field(default_factory=dict)  # vehicle id ->
    # ticks held standing in front of the standing ego
    crossing: set[str] = dataclasses.field(default_factory=set)  # walkers who do not yield to
    # the standing ego at a crossing
    passing: set[str] = dataclasses.field(default_factory=set)  # vehicles who do not yield to it
    # inside a junction
    _yaw: dict[str, float] = dataclasses.field(default_factory=dict)

    def apply(self, ls: Any, ego: EgoVehicle, actors: Iterable[ActorState]) -> Gone:
        """Hold the movers that would run into the ego and release the others (before
        ``simulationStep``); ``actors``: the world's actors of the last observation. How many
        deadlocked walkers and vehicles left the simulation (the traffic replaces them)."""
        movers = [a for a in actors if not (a.parked or a.scripted)]
        vehicles, walkers, blocking = self._holds(ego, movers)
        if ego.speed_mps < MOVING_MPS:
            blocking |= _waiting_for_the_twin(ls, ego, movers)
        vehicles_gone = self._clear_blocking(ls, vehicles, blocking)
        self._release(ls, vehicles, walkers)
        self._cross_before(ls, movers, ego)
        for vid in sorted(vehicles):
            _call(ls, ls.vehicle.setSpeed, vid, vehicles[vid])
        self.held_vehicles = vehicles
        return Gone(self._hold_walkers(ls, walkers), vehicles_gone)

    def _holds(
        self, ego: EgoVehicle, movers: list[ActorState]
    ) -> tuple[dict[str, float], dict[str, float], set[str]]:
        """The vehicles to hold (id -> the speed they get), the walkers (id -> their pace),
        and the held vehicles standing in front of the standing ego's bumper."""
        yaw_rates = {a.id: _yaw_rate(a, self._yaw.get(a.id)) for a in movers}
        self._yaw = {a.id: a.yaw for a in movers}
        paths = {m: _ego_boxes(ego, m) for m in (VEHICLE_MARGIN_M, WALKER_MARGIN_M)}
        flank = _ego_boxes(ego, FLANK_MARGIN_M, (0.0,))[0][0]  # where it is now
        cx, cy = ego.center
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        standing = ego.speed_mps < MOVING_MPS
        front = ego.params.length_m / 2.0
        vehicles, walkers, blocking = {}, {}, set()
        for a in movers:
            speed = self._probe_speed(a)
            if speed < CREEP_MPS or math.hypot(a.x - cx, a.y - cy) > NEAR_M:
                continue
            walker = a.kind is ObjectClass.PEDESTRIAN
            margin = WALKER_MARGIN_M if walker else VEHICLE_MARGIN_M
            hit = _conflict(a, speed, yaw_rates[a.id], paths[margin], ego.yaw)
            if hit is None and not walker and yaw_rates[a.id] != 0.0:
                hit = _conflict(a, speed, 0.0, paths[margin], ego.yaw)  # straight on: a
                # car's turn rate is its lane's last polyline vertex, not where the lane goes
                # next (town_11 seed 2: one turning away, whose lane bent back along a standing
                # ego's rear corner, held 0.3 s before it touched)
            if walker and not standing and _beside(a, speed, flank, (cx, cy), ego.yaw):
                hit = (0.0, -math.inf)  # at the car's side, whatever its path: SUMO may
                # shift it into the car
            if hit is None:
                continue
            t, along = hit
            if walker and not (standing or along < FRONT_ZONE_M):
                continue  # a moving ego yields to a walker ahead (rules 20-25), not he to it
            if walker:
                walkers[a.id] = self.held_walkers.get(a.id, a.speed_mps)
            elif a.speed_mps < MOVING_MPS:
                vehicles[a.id] = 0.0  # held and standing: stays
                if standing and (a.x - cx) * c + (a.y - cy) * s > front:
                    blocking.add(a.id)
            else:
                vehicles[a.id] = _braked_speed(a.speed_mps, t)
        return vehicles, walkers, blocking

    def _clear_blocking(self, ls: Any, vehicles: dict[str, float], blocking: set[str]) -> int:
        """Take out the vehicles held in front of the standing ego for ``VEHICLE_JAM_S``
        (from ``vehicles`` too); how many."""
        self.blocking_ticks = {vid: self.blocking_ticks.get(vid, 0) + 1 for vid in blocking}
        gone = 0
        for vid in sorted(blocking):
            if self.blocking_ticks[vid] * TICK_S >= VEHICLE_JAM_S:
                gone += _call(ls, ls.vehicle.remove, vid)  # not if it had left already
                vehicles.pop(vid, None)  # (one waiting for the twin is not held)
                del self.blocking_ticks[vid]
                self.held_vehicles.pop(vid, None)  # gone: nothing to release
        return gone

    def _hold_walkers(self, ls: Any, walkers: dict[str, float]) -> int:
        """Stop the walkers held this tick, taking out those held ``WALKER_JAM_S``; how many
        left."""
        self.held_ticks = {pid: self.held_ticks.get(pid, 0) + 1 for pid in walkers}
        gone = 0
        for pid in sorted(walkers):
            if self.held_ticks[pid] * TICK_S >= WALKER_JAM_S:
                gone += _call(ls, ls.person.remove, pid)
                self.held_walkers.pop(pid, None)
                del self.held_ticks[pid]
                continue
            self.held_walkers[pid] = walkers[pid]
            _call(ls, ls.person.setSpeed, pid, 0.0)
        return gone

    def _probe_speed(self, a: ActorState) -> float:
        """The speed a mover's path is followed at: its own (a creeping one's too), or for one
        held and standing the speed it would go at when released; 0 for one standing."""
        if a.speed_mps >= MOVING_MPS:
            return a.speed_mps
        if a.id in self.held_walkers:
            return self.held_walkers[a.id]
        if a.id in self.held_vehicles:
            return PROBE_MPS
        return a.speed_mps if a.speed_mps >= CREEP_MPS else 0.0

    def _release(self, ls: Any, vehicles: dict[str, float], walkers: dict[str, float]) -> None:
        for vid in sorted(set(self.held_vehicles) - set(vehicles)):
            _call(ls, ls.vehicle.setSpeed, vid, -1.0)  # back to SUMO's own driving
        for pid in sorted(set(self.held_walkers) - set(walkers)):
            del self.held_walkers[pid]
            _call(ls, ls.person.setSpeed, pid, -1.0)  # its own pace again (its type's speed)

    def _cross_before(self, ls: Any, movers: list[ActorState], ego: EgoVehicle) -> None:
        """Movers ahead of a standing ego's front, within ``CROSS_NEAR_M``, go before it:
        walkers (SUMO's walkers yield to any car at a crossing they have no priority on, and
        would wait for the ego that waits for them: town_21 seed 2, 30 s at the all-way stop)
        and vehicles inside a junction (SUMO has them wait for the ego's twin, on a foe link
        or as the leader on a lane merging with its lane, while the ego waits for them: Town02
        route 21 seed 1, a cyclist 4 m before the bumper held 60 s, until the jam clearing
        took it, then a car). They yield to it again once it drives off
        (``CROSS_RELEASE_MPS``: no flicker while it creeps); walkers beside or behind it cross
        behind it as SUMO has them. The give-way still holds any of them whose path meets
        the ego's box."""
        if ego.speed_mps >= CROSS_RELEASE_MPS:
            self._set_ignoring(ls, set(), set())
            return
        if ego.speed_mps >= MOVING_MPS:
            return  # creeping: as it was
        cx, cy = ego.center
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        front = ego.params.length_m / 2.0
        ahead = [
            a
            for a in movers
            if math.hypot(a.x - cx, a.y - cy) <= CROSS_NEAR_M
            and (a.x - cx) * c + (a.y - cy) * s > front
        ]
        walkers = {a.id for a in ahead if a.kind is ObjectClass.PEDESTRIAN}
        vehicles = {
            a.id
            for a in ahead
            if a.kind is not ObjectClass.PEDESTRIAN and a.lane_id.startswith(JUNCTION_PREFIX)
        }
        self._set_ignoring(ls, walkers, vehicles)

    def _set_ignoring(self, ls: Any, walkers: set[str], vehicles: set[str]) -> None:
        for domain, now, was in (
            (ls.person, walkers, self.crossing),
            (ls.vehicle, vehicles, self.passing),
        ):
            for oid in sorted(now - was):
                _call(ls, domain.setParameter, oid, IGNORE_KEY, EGO_ID)
            for oid in sorted(was - now):
                _call(ls, domain.setParameter, oid, IGNORE_KEY, "")
        self.crossing, self.passing = walkers, vehicles

    def release_all(self, ls: Any) -> None:
        """Let every held mover go (a respawn: the running traffic goes on without the ego)."""
        self._release(ls, {}, {})
        self._set_ignoring(ls, set(), set())
        self.reset()

    def reset(self) -> None:
        """Forget every hold (a new simulation has none)."""
        self.held_vehicles.clear()
        self.held_walkers.clear()
        self.held_ticks.clear()
        self.blocking_ticks.clear()
        self.crossing.clear()
        self.passing.clear()
        self._yaw.clear()


def _waiting_for_the_twin(ls: Any, ego: EgoVehicle, movers: list[ActorState]) -> set[str]:
    """The vehicles standing before a standing ego's bumper (within ``CROSS_NEAR_M``) whose
    leader in SUMO is the ego's twin: ``moveToXY`` can map the twin onto the lane of a vehicle
    in front of the ego, which then follows it, overlapping, while the ego waits for that
    vehicle (town_01 seed 1: a cyclist 2 m before the bumper on the turn lane the twin was put
    on stood 184 s, until the route was blocked). ``junctionModel.ignoreIDs`` does not reach
    car following, and the jam clearing skips a vehicle with the twin further along its
    lane."""
    cx, cy = ego.center
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    front = ego.params.length_m / 2.0
    out = set()
    for a in movers:
        if a.kind is ObjectClass.PEDESTRIAN or a.speed_mps >= MOVING_MPS:
            continue
        along = (a.x - cx) * c + (a.y - cy) * s
        if along <= front or math.hypot(a.x - cx, a.y - cy) > CROSS_NEAR_M:
            continue
        try:
            leader = ls.vehicle.getLeader(a.id, CROSS_NEAR_M)
        except ls.TraCIException:
            continue  # left since the last observation
        if leader and leader[0] == EGO_ID:
            out.add(a.id)
    return out


def _call(ls: Any, fn: Any, *args: Any) -> bool:
    """Call a libsumo setter; False when the mover has left since the last observation."""
    try:
        fn(*args)
    except ls.TraCIException:
        return False
    return True


def _yaw_rate(a: ActorState, last_yaw: float | None) -> float:
    """The turn rate since the last tick, at most that of a ``MIN_RADIUS_M`` circle at its
    speed (SUMO's headings jump at the vertices of a lane's polyline)."""
    if last_yaw is None:
        return 0.0
    d = (a.yaw - last_yaw + math.pi) % (2.0 * math.pi) - math.pi
    limit = max(a.speed_mps, MOVING_MPS) / MIN_RADIUS_M
    return min(max(d / TICK_S, -limit), limit)


def _ego_boxes(
    ego: EgoVehicle, margin_m: float, times: tuple[float, ...] = _TIMES
) -> list[tuple[list, float, float, float]]:
    """The ego's box grown by ``margin_m`` at each of ``times`` (constant speed and heading),
    with its centre and the radius of a circle around it (a cheap first test)."""
    p = ego.params
    length, width = p.length_m + 2.0 * margin_m, p.width_m + 2.0 * margin_m
    radius = 0.5 * math.hypot(length, width)
    cx, cy = ego.center
    v = ego.speed_mps if ego.speed_mps >= MOVING_MPS else 0.0
    out = []
    for t in times:
        x, y = cx + v * t * math.cos(ego.yaw), cy + v * t * math.sin(ego.yaw)
        out.append((box_corners(x, y, ego.yaw, length, width), x, y, radius))
    return out


def _conflict(
    a: ActorState, speed_mps: float, yaw_rate: float, ego_path: list[tuple], ego_yaw: float
) -> tuple[float, float] | None:
    """The first time within the horizon at which the mover's box meets the ego's, and where
    along the ego (the mover's centre then, metres ahead of the ego's centre); None: never.
    The mover's box at time 0 already inside counts only if it is moving towards the ego (one
    that has just touched and drives away is not held)."""
    radius = 0.5 * math.hypot(a.length_m, a.width_m)
    x, y, yaw = a.x, a.y, a.yaw
    for t, (ego_box, ex, ey, er) in zip(_TIMES, ego_path, strict=True):
        if t > 0.0:
            yaw_mid = yaw + 0.5 * yaw_rate * STEP_S
            x += speed_mps * STEP_S * math.cos(yaw_mid)
            y += speed_mps * STEP_S * math.sin(yaw_mid)
            yaw += yaw_rate * STEP_S
        if math.hypot(x - ex, y - ey) > radius + er:
            continue
        if convex_overlap(box_corners(x, y, yaw, a.length_m, a.width_m), ego_box):
            if t == 0.0 and not _towards(a, ex, ey):
                return None
            return t, (x - ex) * math.cos(ego_yaw) + (y - ey) * math.sin(ego_yaw)
    return None


def _beside(
    a: ActorState, speed_mps: float, flank_box: list, center: tuple[float, float], ego_yaw: float
) -> bool:
    """A walker within ``FLANK_MARGIN_M`` of the ego's box, beside or behind its front zone,
    not walking away from its axis (at ``speed_mps``: its pace, for a held one standing)."""
    if not convex_overlap(box_corners(a.x, a.y, a.yaw, a.length_m, a.width_m), flank_box):
        return False
    c, s = math.cos(ego_yaw), math.sin(ego_yaw)
    dx, dy = a.x - center[0], a.y - center[1]
    if dx * c + dy * s >= FRONT_ZONE_M:
        return False
    lateral = -dx * s + dy * c
    away = speed_mps * math.sin(a.yaw - ego_yaw) * lateral > 0.0
    return not away


def _towards(a: ActorState, x: float, y: float) -> bool:
    return (x - a.x) * math.cos(a.yaw) + (y - a.y) * math.sin(a.yaw) > 0.0


def _braked_speed(speed_mps: float, t_conflict_s: float) -> float:
    """The speed after one tick of braking to stand ``STOP_SHORT_M`` before a conflict that
    the mover, at its speed, reaches in ``t_conflict_s`` (within its braking limits)."""
    room = speed_mps * t_conflict_s - STOP_SHORT_M
    need = speed_mps * speed_mps / (2.0 * room) if room > 0.0 else math.inf
    decel = min(max(need, MIN_DECEL_MPS2), MAX_DECEL_MPS2)
    return max(speed_mps - decel * TICK_S, 0.0)
