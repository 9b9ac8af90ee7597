"""Gridlocks of the background traffic cleared around the ego, as the Leaderboard's Background
Activity does ("to remove traffic jams in background traffic").

A background vehicle (a car or a cyclist, not the ego, not a hazard's actor) that has stood for
``JAM_S`` at the head of its lane (no sensed vehicle, the ego included, further along it) is
in a gridlock: waiting for the ego inside a
junction while the ego waits for it, or for another such vehicle. It is taken out of the
simulation and the traffic replaces it elsewhere, as the Background Activity destroys its jammed
actors. The test is SUMO's own for its jam teleport (the vehicle at the head of its lane, waited
too long), applied to the vehicles the ego senses (its context subscription), never to the ego:
SUMO's teleport would take the ego's twin too, out of the network where the traffic no longer
sees it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from asildrive.world.sumo.observe import HAZARD_PREFIX
from asildrive.world.sumo.spawn import EGO_ID

# [s] a light's red is shorter (<= 45 s of a 90 s cycle, a red hazard 20 s), the route
# benchmark's blocked test longer (180 s of the ego standing)
JAM_S = 60.0


def jammed(ls: Any, sensed: Mapping[str, Mapping[int, Any]]) -> list[str]:
    """The sensed background vehicles in a gridlock, in id order."""
    tc = ls.constants
    head: dict[str, float] = {}  # each lane's furthest position of a sensed vehicle
    for values in sensed.values():
        lane, pos = values.get(tc.VAR_LANE_ID, ""), values.get(tc.VAR_LANEPOSITION, 0.0)
        head[lane] = max(head.get(lane, -1.0), pos)
    out = []
    for vid in sorted(sensed):
        values = sensed[vid]
        if vid == EGO_ID or vid.startswith(HAZARD_PREFIX):
            continue
        first = values.get(tc.VAR_LANEPOSITION, 0.0) >= head.get(values.get(tc.VAR_LANE_ID), 0.0)
        if first and values.get(tc.VAR_WAITING_TIME, 0.0) >= JAM_S:
            out.append(vid)
    return out


def clear_jams(ls: Any, sensed: Mapping[str, Mapping[int, Any]]) -> int:
    """Take the jammed vehicles out of the simulation; how many."""
    ids = jammed(ls, sensed)
    for vid in ids:
        ls.vehicle.remove(vid, ls.constants.REMOVE_VAPORIZED)
    return len(ids)
