"""The static map as every consumer outside the backend reads it, whatever the simulator.

A :class:`MapView` is built once per road network by the backend (``world.map_view``; for a
recorded run, :func:`asildrive.world.factory.load_map_view`) and never changes: lanes with their
centre lines, widths and speed limits, the roads (one driving lane each, the road running the
other way, whether a stop line ends it), junction outlines, pedestrian crossings, signal heads,
kerbside parking and the buildings. The sensor scene, the camera, the LiDAR, the oracles, the
dataset labels and the replay's map image read it; nothing outside the backend parses an id:
ids are opaque keys (a lane id here is the ``lane_id`` of an :class:`ActorState`, a signal key
the ``id`` of a :class:`asildrive.world.base.SignalState`).

Sequences keep the backend's order (the rasterised textures depend on drawing order). A
MapView compares and hashes by identity: one object per network, cheap as a cache key.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping

from asildrive.frozen import Label, frozen
from asildrive.world.geometry import Obstacles, Point


@enum.unique
class LaneKind(Label):
    DRIVING = "driving"  # road surface on a road: cars, or bicycles only
    JUNCTION = "junction"  # road surface inside a junction (a connection between roads)
    SIDEWALK = "sidewalk"  # a walking lane (a strip along its centre line)
    WALKING_AREA = "walking_area"  # a paved pedestrian area (its shape is the outline)


ROAD_KINDS = frozenset({LaneKind.DRIVING, LaneKind.JUNCTION})


@frozen
class MapLane:
    id: str
    kind: LaneKind
    shape: tuple[Point, ...]  # centre line (outline for a walking area), map frame
    width_m: float
    speed_mps: float  # the speed limit


@frozen
class MapRoad:
    """One carriageway in one direction, the unit a route is made of."""

    id: str
    lane_id: str  # its driving lane
    length_m: float
    opposite: str | None  # the road running the other way between the same junctions
    stop_line: bool  # a traffic light or a stop sign governs its end
    real_junction: bool  # its end is a junction with a choice or crossing traffic


@frozen
class Junction:
    id: str
    outline: tuple[Point, ...]  # the paved area (at least three points)


@frozen
class Crossing:
    id: str  # a pedestrian on it has this lane id
    junction: str
    shape: tuple[Point, ...]  # centre line, first point to last
    width_m: float
    crossed_roads: tuple[str, ...]


@frozen
class SignalHead:
    """A traffic-light head at the end of a signalled incoming lane."""

    key: str  # the SignalState id whose state it shows
    lane_id: str


@frozen
class ParkingSpot:
    id: str
    lane_id: str  # the lane it lies beside
    start_m: float
    end_m: float
    capacity: int


@frozen
class MapView:
    boundary: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax of the network
    lanes: tuple[MapLane, ...]  # every surface lane (crossings apart), in the backend's order
    roads: tuple[MapRoad, ...]
    junctions: tuple[Junction, ...]
    crossings: tuple[Crossing, ...]
    signal_heads: tuple[SignalHead, ...]
    parking: tuple[ParkingSpot, ...]
    buildings: Obstacles  # footprints, rasterised for line-of-sight tests
    lanes_by_id: Mapping[str, MapLane]
    crossing_ids: frozenset[str]

    __hash__ = object.__hash__

    def __eq__(self, other: object) -> bool:
        return self is other

    @classmethod
    def of(
        cls,
        boundary: tuple[float, float, float, float],
        lanes: tuple[MapLane, ...],
        roads: tuple[MapRoad, ...] = (),
        junctions: tuple[Junction, ...] = (),
        crossings: tuple[Crossing, ...] = (),
        signal_heads: tuple[SignalHead, ...] = (),
        parking: tuple[ParkingSpot, ...] = (),
        buildings: Obstacles | None = None,
    ) -> MapView:
        return cls(
            boundary,
            lanes,
            roads,
            junctions,
            crossings,
            signal_heads,
            parking,
            buildings if buildings is not None else Obstacles.of([]),
            {lane.id: lane for lane in lanes},
            frozenset(c.id for c in crossings),
        )

    def lane(self, lane_id: str) -> MapLane:
        return self.lanes_by_id[lane_id]

    def road_lanes(self) -> tuple[MapLane, ...]:
        """Road surface (driving and junction lanes), in order."""
        return tuple(lane for lane in self.lanes if lane.kind in ROAD_KINDS)

    def walk_lanes(self) -> tuple[MapLane, ...]:
        """Sidewalks and walking areas, in order."""
        return tuple(lane for lane in self.lanes if lane.kind not in ROAD_KINDS)
