"""A ``carla.Map`` as our :class:`~asildrive.world.mapview.MapView`, in our frame.

Works with no server: ``carla.Map(name, xodr_text)`` builds the map from OpenDRIVE text, which is
how the tests read CARLA's Town02 (``../shared/maps/Town02.xodr``). Lanes are sampled from the
map's waypoints every :data:`SPACING_M`, one lane per (road, section, lane) in its driving
direction; a driving lane outside a junction is a road; junction outlines are their bounding
boxes; crossings are the map's crosswalks (Town02's file has none); signal heads are its
traffic-light landmarks, keyed by their OpenDRIVE id (a traffic-light actor's
``get_opendrive_id()`` at run time). CARLA's maps carry no speed limits in the lanes: every lane
gets the town limit :data:`TOWN_LIMIT_MPS` (CARLA's towns are signed 30 km/h); buildings come
from the server at run time (none offline).
"""

from __future__ import annotations

import itertools
import math
from collections import defaultdict
from typing import Any

from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.world.carla.convert import pose_from_carla
from asildrive.world.geometry import Point
from asildrive.world.mapview import (
    Crossing,
    Junction,
    LaneKind,
    MapLane,
    MapRoad,
    MapView,
    SignalHead,
)

SPACING_M = 1.0
TOWN_LIMIT_MPS = UNKNOWN_SPEED_LIMIT_KMH / 3.6  # CARLA's towns are signed 30 km/h
TRAFFIC_LIGHT = "1000001"  # the OpenDRIVE signal type of a traffic light
STOP_SIGN = "206"


def lane_key(waypoint: Any) -> str:
    """Our lane id of a waypoint: ``road:section:lane`` (opaque outside the backend)."""
    return f"{waypoint.road_id}:{waypoint.section_id}:{waypoint.lane_id}"


def _point(waypoint: Any) -> Point:
    loc = waypoint.transform.location
    x, y, _ = pose_from_carla(loc.x, loc.y, 0.0)
    return (round(x, 3), round(y, 3))


def _lanes(carla_map: Any) -> tuple[dict[str, list[Any]], dict[str, LaneKind]]:
    """The map's waypoints grouped by lane, each group in its driving direction."""
    import carla

    kinds = {carla.LaneType.Driving: LaneKind.DRIVING, carla.LaneType.Sidewalk: LaneKind.SIDEWALK}
    groups: dict[str, list[Any]] = defaultdict(list)
    kind_of: dict[str, LaneKind] = {}
    for wp in carla_map.generate_waypoints(SPACING_M):
        kind = kinds.get(wp.lane_type)
        if kind is None:
            continue
        key = lane_key(wp)
        groups[key].append(wp)
        kind_of[key] = LaneKind.JUNCTION if kind is LaneKind.DRIVING and wp.is_junction else kind
    for wps in groups.values():
        wps.sort(key=lambda w: w.s, reverse=wps[0].lane_id > 0)  # positive ids run against s
    return groups, kind_of


def _length(shape: tuple[Point, ...]) -> float:
    return sum(math.dist(a, b) for a, b in itertools.pairwise(shape))


def map_view_of(carla_map: Any) -> MapView:
    """The MapView of a ``carla.Map`` (a server's, or one built from OpenDRIVE text)."""
    groups, kinds = _lanes(carla_map)
    lanes = tuple(
        MapLane(
            key, kinds[key], tuple(_point(w) for w in wps), float(wps[0].lane_width), TOWN_LIMIT_MPS
        )
        for key, wps in sorted(groups.items())
        if len(wps) >= 2
    )
    by_id = {lane.id: lane for lane in lanes}
    governed = _governed_lanes(carla_map)
    roads = tuple(
        _road(lane, groups[lane.id], by_id, governed.get(lane.id, False))
        for lane in lanes
        if lane.kind is LaneKind.DRIVING
    )
    xs = [x for lane in lanes for x, _ in lane.shape]
    ys = [y for lane in lanes for _, y in lane.shape]
    boundary = (min(xs), min(ys), max(xs), max(ys)) if xs else (0.0, 0.0, 0.0, 0.0)
    return MapView.of(
        boundary,
        lanes,
        roads,
        _junctions(groups),
        _crossings(carla_map),
        _signal_heads(carla_map),
    )


def _road(lane: MapLane, wps: list[Any], lanes: dict[str, MapLane], stop: bool) -> MapRoad:
    first = wps[0]
    opposite = f"{first.road_id}:{first.section_id}:{-first.lane_id}"
    ahead = wps[-1].next(SPACING_M * 2)
    real = any(w.is_junction and len(w.get_junction().get_waypoints(_driving())) > 2 for w in ahead)
    return MapRoad(
        lane.id,
        lane.id,
        round(_length(lane.shape), 3),
        opposite if opposite in lanes and lanes[opposite].kind is LaneKind.DRIVING else None,
        stop,
        real,
    )


def _driving() -> Any:
    import carla

    return carla.LaneType.Driving


def _landmark_lanes(carla_map: Any, landmark: Any) -> list[str]:
    """The incoming lanes a landmark governs: each lane of its validities on its road at its s
    (in CARLA's towns a connection inside the junction), followed back out of the junction."""
    keys = []
    for low, high in landmark.get_lane_validities():
        for lane in range(low, high + 1):
            wp = carla_map.get_waypoint_xodr(landmark.road_id, lane, landmark.s) if lane else None
            for _ in range(50):  # back along the connection to the road that enters it
                if wp is None or not wp.is_junction:
                    break
                back = wp.previous(SPACING_M)
                wp = back[0] if back else None
            if wp is not None and lane_key(wp) not in keys:
                keys.append(lane_key(wp))
    return keys


def _governed_lanes(carla_map: Any) -> dict[str, bool]:
    """The lanes a traffic light or a stop sign governs (their end is a stop line)."""
    out: dict[str, bool] = {}
    for kind in (TRAFFIC_LIGHT, STOP_SIGN):
        for landmark in carla_map.get_all_landmarks_of_type(kind):
            out.update(dict.fromkeys(_landmark_lanes(carla_map, landmark), True))
    return out


def _junctions(groups: dict[str, list[Any]]) -> tuple[Junction, ...]:
    """Each junction's bounding box as its outline."""
    seen: dict[int, Junction] = {}
    for wps in groups.values():
        for wp in wps:
            if not wp.is_junction or wp.junction_id in seen:
                continue
            box = wp.get_junction().bounding_box
            c, e = box.location, box.extent
            corners = [(c.x - e.x, c.y - e.y), (c.x + e.x, c.y - e.y), (c.x + e.x, c.y + e.y)]
            corners.append((c.x - e.x, c.y + e.y))
            outline = tuple(pose_from_carla(x, y, 0.0)[:2] for x, y in corners)
            seen[wp.junction_id] = Junction(str(wp.junction_id), outline)
    return tuple(seen[k] for k in sorted(seen))


def _crossings(carla_map: Any) -> tuple[Crossing, ...]:
    """The map's crosswalks (closed polygons, five points each): the centre line across."""
    points = [pose_from_carla(p.x, p.y, 0.0)[:2] for p in carla_map.get_crosswalks()]
    out = []
    for k in range(0, len(points) - 4, 5):
        a, b, c, d = points[k : k + 4]
        long_side = math.dist(a, b) >= math.dist(b, c)
        ends = (((a[0] + d[0]) / 2, (a[1] + d[1]) / 2), ((b[0] + c[0]) / 2, (b[1] + c[1]) / 2))
        if not long_side:
            ends = (((a[0] + b[0]) / 2, (a[1] + b[1]) / 2), ((c[0] + d[0]) / 2, (c[1] + d[1]) / 2))
        width = min(math.dist(a, b), math.dist(b, c))
        out.append(Crossing(f"crosswalk:{k // 5}", "", ends, width, ()))
    return tuple(out)


def _signal_heads(carla_map: Any) -> tuple[SignalHead, ...]:
    return tuple(
        SignalHead(str(landmark.id), lane)
        for landmark in carla_map.get_all_landmarks_of_type(TRAFFIC_LIGHT)
        for lane in _landmark_lanes(carla_map, landmark)
    )
