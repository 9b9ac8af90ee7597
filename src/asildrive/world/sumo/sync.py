"""Syncing: the ego's place on its route, and its pose pushed into SUMO.

Our bicycle model is the truth; SUMO gets the ego's front bumper each tick (``moveToXY`` with
``keepRoute=1`` and ``setPreviousSpeed``) so NPCs react to it.
"""

from __future__ import annotations

import math
from typing import Any

from asildrive.world.ego import EgoVehicle
from asildrive.world.sumo.egoroute import EgoRoute
from asildrive.world.sumo.spawn import EGO_ID


class EgoTrack:
    """The ego of one episode: our model, its route, its index on the route's path."""

    def __init__(self, ls: Any, route: EgoRoute, ego: EgoVehicle) -> None:
        self.ls, self.route, self.ego = ls, route, ego
        self.s_index = 0
        self.lost = False  # SUMO dropped the ego
        self._projection: tuple = (None, None, None)

    @property
    def s(self) -> float:
        """The ego's arc length on its path (as of the last projection)."""
        return self.route.path.s_list[self.s_index]

    def project(self, hint: int, window: int = 60) -> tuple[int, float]:
        """The ego's centre on its path: (index, lateral offset). The world asks twice a tick
        for the same pose (to update the route, then to observe); the second answer is reused."""
        path, centre = self.route.path, self.ego.center
        last_path, last_centre, last = self._projection
        if last_path is path and last_centre == centre:
            return last
        result = path.project(*centre, hint=hint, window=window)
        self._projection = (path, centre, result)
        return result

    def sync(self) -> None:
        """Advance the route with the ego and push its route and pose into SUMO."""
        ls, route = self.ls, self.route
        if self.lost:  # checked after the last SUMO step; nothing has changed since
            return
        s_index, _ = self.project(hint=self.s_index)
        self.s_index = s_index
        if route.update(route.path.s_list[s_index]):
            self.s_index, _ = self.project(hint=0, window=10_000)
            route.changed = True
        if route.changed:
            try:
                ls.vehicle.setRoute(EGO_ID, route.sumo_route())
                route.changed = False
            except ls.TraCIException:
                pass  # SUMO's ego is still inside the junction: retry next tick
        fx, fy = self.ego.front
        angle = 90.0 - math.degrees(self.ego.yaw)
        try:
            ls.vehicle.moveToXY(EGO_ID, "", -1, fx, fy, angle, keepRoute=1)
            ls.vehicle.setPreviousSpeed(EGO_ID, self.ego.speed_mps)
        except ls.TraCIException:
            pass  # far off its route: our model keeps the truth, the oracles end the episode

    def check_in_sumo(self) -> bool:
        """Whether SUMO still has the ego (it drops a vehicle that it cannot place any more,
        e.g. far off the road); our model keeps driving and the oracles judge it."""
        if not self.lost and EGO_ID not in self.ls.vehicle.getIDList():
            self.lost = True
        return not self.lost
