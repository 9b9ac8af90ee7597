"""The ego's way through a CARLA map: the lane it follows, the turn it takes at each junction.

A :class:`LaneRoute` samples the map's waypoints ahead every :data:`STEP_M` along the lane,
taking at each junction the branch whose heading change is the chosen :class:`Turn` (straight
when none is chosen or the chosen one is not there), and gives what the observation needs: the
path ahead, the distance to the next junction and its exits. Turns are classified by the
heading change across the junction: within 30 deg straight, left when the heading turns
counter-clockwise in our frame, right otherwise. Works on a ``carla.Map`` with or without a
server.
"""

from __future__ import annotations

import math
from typing import Any

from asildrive.messages import JunctionExit, Turn
from asildrive.world.carla.convert import transform_from_carla
from asildrive.world.geometry import wrap_angle

STEP_M = 1.0
STRAIGHT_DEG = 30.0
LOOKAHEAD_M = 80.0


def turn_of(entry: Any, exit_: Any) -> Turn:
    """The turn from an entry waypoint to an exit waypoint (their headings, our frame)."""
    change = wrap_angle(
        transform_from_carla(exit_.transform)[2] - transform_from_carla(entry.transform)[2]
    )
    if abs(math.degrees(change)) <= STRAIGHT_DEG:
        return Turn.STRAIGHT
    return Turn.LEFT if change > 0 else Turn.RIGHT


def _out_of_junction(waypoint: Any, limit_m: float = 60.0) -> Any:
    """The first waypoint past the junction that ``waypoint`` is in."""
    travelled = 0.0
    while waypoint.is_junction and travelled < limit_m:
        ahead = waypoint.next(STEP_M)
        if not ahead:
            break
        waypoint, travelled = ahead[0], travelled + STEP_M
    return waypoint


class LaneRoute:
    """Where the ego drives on the map: the waypoints ahead, with a turn chosen per junction."""

    step_m = STEP_M

    def __init__(self, start: Any, roads: tuple[str, ...] = ()) -> None:
        self.start = start
        self.choice: Turn | None = None
        self.roads = roads  # a fixed route's roads (its start first): their branches are taken

    def choose(self, turn: Turn | None) -> None:
        """The turn to take at the next junction (None: the route's own, straight on)."""
        self.choice = turn

    def branches(self, waypoint: Any) -> dict[Turn, Any]:
        """The branches at the junction ``waypoint`` leads into, by turn."""
        out: dict[Turn, Any] = {}
        for branch in waypoint.next(STEP_M):
            if branch.is_junction:
                out.setdefault(turn_of(waypoint, _out_of_junction(branch)), branch)
        return out

    def ahead(self, waypoint: Any, length_m: float = LOOKAHEAD_M) -> list[Any]:
        """The waypoints from ``waypoint`` on, ``STEP_M`` apart, over ``length_m``."""
        path, turn = [waypoint], self.choice
        while len(path) * STEP_M < length_m:
            nxt = path[-1].next(STEP_M)
            if not nxt:
                break
            if len(nxt) > 1 and not path[-1].is_junction:
                nxt = [self._branch(path[-1], nxt, turn)]
                turn = None  # the choice holds for the next junction only
            path.append(nxt[0])
        return path

    def _branch(self, entry: Any, options: list[Any], turn: Turn | None) -> Any:
        """The branch taken: the one to the fixed route's next road ahead, else the chosen
        turn's, else straight on, else the first."""
        from asildrive.world.carla.mapview import lane_key

        here = lane_key(entry)
        if here in self.roads[:-1]:  # a fixed route: the branch to the road after this one
            target = self.roads[self.roads.index(here) + 1]
            for branch in options:
                if lane_key(_out_of_junction(branch)) == target:
                    return branch
        branches = self.branches(entry)
        pick = branches.get(turn or Turn.STRAIGHT) or branches.get(Turn.STRAIGHT)
        return pick if pick is not None else options[0]

    def turn_ahead(self, waypoint: Any, path: list[Any] | None = None) -> Turn | None:
        """The turn the path (``ahead(waypoint)`` unless given) takes at the next junction
        (None: no junction ahead)."""
        path = path if path is not None else self.ahead(waypoint)
        for k, wp in enumerate(path):
            if wp.is_junction and k:
                return turn_of(path[k - 1], _out_of_junction(wp))
        return None

    def entry_ahead(self, waypoint: Any) -> Any:
        """The last waypoint before the next junction on the path (None: none ahead)."""
        path = self.ahead(waypoint)
        return next((path[k - 1] for k, wp in enumerate(path) if wp.is_junction and k), None)

    def junction_ahead(
        self, waypoint: Any, path: list[Any] | None = None
    ) -> tuple[float, tuple[JunctionExit, ...]]:
        """The distance to the next junction's entry along the path (``ahead(waypoint)``
        unless given) and its exits."""
        path = path if path is not None else self.ahead(waypoint)
        for k, wp in enumerate(path):
            if wp.is_junction:
                entry = path[k - 1] if k else wp
                exits = tuple(
                    JunctionExit(t, LOOKAHEAD_M) for t in sorted(self.branches(entry), key=str)
                )
                return k * STEP_M, exits
        return math.inf, ()
