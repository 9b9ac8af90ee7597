"""The obstacle test of CARLA's BasicAgent (``_vehicle_obstacle_detected``, used by BehaviorAgent
for walkers and vehicles) on our detections; see :mod:`asildrive.drivers.baselines.behavior`
for the mapping and the source."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

from asildrive.defaults import EGO_LENGTH_M
from asildrive.messages import DetectedObject, LaneRelation, ObjectClass, PerceptionState
from asildrive.numeric import clamp, finite_or

EGO_HALF_M = EGO_LENGTH_M / 2.0  # max(extent.x, extent.y) of the ego
HALF_EXTENT_M = {  # class-typical max(extent.x, extent.y): our assumption
    ObjectClass.PEDESTRIAN: 0.3,
    ObjectClass.CYCLIST: 0.9,
    ObjectClass.VEHICLE: 2.4,
    ObjectClass.STATIC: 2.4,
}
_VEHICLES = frozenset({ObjectClass.VEHICLE, ObjectClass.CYCLIST, ObjectClass.STATIC})


@dataclasses.dataclass(frozen=True)
class Hazard:
    """An object the source's ``_vehicle_obstacle_detected`` would return."""

    obj: DetectedObject
    gap_m: float  # centre range minus both largest half-extents


def is_walker(obj: DetectedObject) -> bool:
    return obj.kind is ObjectClass.PEDESTRIAN


def is_vehicle(obj: DetectedObject) -> bool:
    return obj.kind in _VEHICLES


def find_hazard(
    state: PerceptionState,
    kind: Callable[[DetectedObject], bool],
    prefilter_m: float,
    max_m: float,
    up_angle_deg: float,
) -> Hazard | None:
    """The first object of ``kind`` in the ego's lane, centre range below ``prefilter_m`` and
    within ``max_m``, less than ``up_angle_deg`` off the heading; None when there is none."""
    for obj in state.objects:
        if not kind(obj):
            continue
        centre, lateral = centre_range(obj)
        bearing = abs(finite_or(obj.bearing_deg, 0.0))
        if centre >= prefilter_m or centre > max_m or bearing >= up_angle_deg:
            continue
        if not _same_lane(obj, lateral, state):
            continue
        return Hazard(obj, centre - HALF_EXTENT_M.get(obj.kind, 0.0) - EGO_HALF_M)
    return None


def centre_range(obj: DetectedObject) -> tuple[float, float]:
    """(ego centre to object centre [m], the object centre's lateral offset [m], > 0 left)."""
    d = clamp(finite_or(obj.distance_m, 0.0), 0.0, 1e6)
    b = math.radians(finite_or(obj.bearing_deg, 0.0))
    reach = d + HALF_EXTENT_M.get(obj.kind, 0.0)
    forward, lateral = reach * math.cos(b) + EGO_HALF_M, reach * math.sin(b)
    return math.hypot(forward, lateral), lateral


def _same_lane(obj: DetectedObject, lateral: float, state: PerceptionState) -> bool:
    if obj.lane is LaneRelation.EGO_LANE:
        return True
    if obj.lane not in (LaneRelation.CROSSING, LaneRelation.UNKNOWN):
        return False
    offset = lateral + finite_or(state.lane.center_offset_m, 0.0)
    half = finite_or(state.lane.lane_width_m, 3.5) / 2.0
    return not abs(offset) > half  # NaN width: in the lane
