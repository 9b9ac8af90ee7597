"""The road network as the world needs it: driving lanes, junction exits, crossings, buildings.

Read once per network file with sumolib (cached), then queried every tick without XML. Turn
directions come from SUMO's link directions ('s' straight, 'l'/'L' left, 'r'/'R' right,
't' turnaround, kept only where it is the only way on).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import xml.etree.ElementTree as ET
from pathlib import Path as FilePath

import sumolib
from sumolib import geomhelper

from asildrive.messages import JunctionControl, Turn
from asildrive.world.base import WorldError
from asildrive.world.geometry import Obstacles, Path, Point, point_along, wrap_angle

_TURNS = {
    "s": Turn.STRAIGHT,
    "l": Turn.LEFT,
    "L": Turn.LEFT,
    "r": Turn.RIGHT,
    "R": Turn.RIGHT,
    "t": Turn.LANE_FOLLOW,
}
_CONTROL = {
    "M": JunctionControl.PRIORITY,
    "m": JunctionControl.YIELD,
    "=": JunctionControl.YIELD,
    "s": JunctionControl.STOP,
    "w": JunctionControl.STOP,
}


@dataclasses.dataclass(frozen=True)
class Exit:
    """One way through the junction at the end of an edge."""

    turn: Turn
    to_edge: str
    via_lanes: tuple[str, ...]  # internal lanes crossed
    tls_id: str
    link_index: int
    control: JunctionControl
    to_length_m: float  # length of the exit edge (the free length behind the junction)


@dataclasses.dataclass(frozen=True)
class Crossing:
    id: str  # the crossing edge (pedestrians on it have this road id)
    junction: str
    shape: tuple[Point, ...]  # centre line
    width_m: float
    crossed_edges: tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class ParkingSpot:
    id: str
    lane_id: str
    start_m: float
    end_m: float
    capacity: int


class RoadNetwork:
    """Everything static about a SUMO network that the world and perception query."""

    def __init__(
        self,
        net_file: FilePath,
        poly_file: FilePath | None = None,
        add_file: FilePath | None = None,
    ) -> None:
        self.net_file = net_file
        # lxml=False: sumolib's lxml reader (taken whenever lxml is installed) never links a
        # crossing to the edges it crosses (1.28: no endDocument); its SAX reader does
        self.net = sumolib.net.readNet(
            str(net_file), withInternal=True, withPedestrianConnections=True, lxml=False
        )
        self.road_edges = tuple(
            e.getID()
            for e in self.net.getEdges(withInternal=False)
            if e.getFunction() == "" and self._driving_lane(e) is not None
        )
        self.crossings = self._crossings()
        self.buildings = Obstacles.of(read_buildings(poly_file) if poly_file else [])
        self.parking = read_parking(add_file) if add_file else ()

    # --- lanes and edges -------------------------------------------------------------------

    @staticmethod
    def _driving_lane(edge: sumolib.net.edge.Edge) -> str | None:
        lanes = [lane for lane in edge.getLanes() if lane.allows("passenger")]
        return lanes[0].getID() if lanes else None

    @functools.cache  # noqa: B019 - one network object per file for the process
    def driving_lane(self, edge_id: str) -> str:
        lane = self._driving_lane(self.net.getEdge(edge_id))
        if lane is None:
            raise KeyError(f"edge {edge_id} has no driving lane")
        return lane

    @functools.cache  # noqa: B019
    def lane_shape(self, lane_id: str) -> list[Point]:
        return [(float(x), float(y)) for x, y in self.net.getLane(lane_id).getShape()]

    @functools.cache  # noqa: B019
    def lane_width(self, lane_id: str) -> float:
        return float(self.net.getLane(lane_id).getWidth())

    @functools.cache  # noqa: B019
    def lane_speed(self, lane_id: str) -> float:
        return float(self.net.getLane(lane_id).getSpeed())

    def locate(
        self, x: float, y: float, heading: float, radius_m: float = 5.0
    ) -> tuple[str, float]:
        """The road edge whose driving lane passes nearest (x, y) heading within 60 deg of
        ``heading`` (rad), and the arc length there; a WorldError when none is within
        ``radius_m``."""
        best: tuple[float, str, float] | None = None
        for edge in self.road_edges:
            shape = self.lane_shape(self.driving_lane(edge))
            distance = geomhelper.distancePointToPolygon((x, y), shape)
            if distance > radius_m or (best is not None and distance >= best[0]):
                continue
            s = max(geomhelper.polygonOffsetWithMinimumDistanceToPoint((x, y), shape), 0.0)
            if abs(wrap_angle(point_along(shape, s)[2] - heading)) <= math.radians(60.0):
                best = (distance, edge, s)
        if best is None:
            raise WorldError(
                f"no driving lane within {radius_m:.0f} m of ({x:.2f}, {y:.2f}) heading "
                f"{math.degrees(heading):.0f} deg"
            )
        return best[1], best[2]

    @functools.cache  # noqa: B019
    def edge_length(self, edge_id: str) -> float:
        return float(self.net.getEdge(edge_id).getLength())

    def exit_length(self, exit_: Exit) -> float:
        """The length of the internal lanes through the junction of ``exit_``."""
        return sum(float(self.net.getLane(v).getLength()) for v in exit_.via_lanes)

    @functools.cache  # noqa: B019
    def opposite_edge(self, edge_id: str) -> str | None:
        """The edge running the other way between the same two junctions."""
        edge = self.net.getEdge(edge_id)
        for other in edge.getToNode().getOutgoing():
            if other.getToNode() == edge.getFromNode() and other.getFunction() == "":
                return other.getID()
        return None

    @functools.cache  # noqa: B019
    def surface_lanes(self) -> tuple[tuple, tuple]:
        """(road, walk): every lane but the crossings', road where cars or bicycles only may
        use it, walk for sidewalks and walking areas (what the map images paint)."""
        walk, drive = [], []
        for edge in self.net.getEdges(withInternal=True):
            if edge.getFunction() == "crossing":
                continue
            for lane in edge.getLanes():
                road = lane.allows("passenger") or (
                    lane.allows("bicycle") and not lane.allows("pedestrian")
                )
                (drive if road else walk).append(lane)
        return tuple(drive), tuple(walk)

    # --- junctions -------------------------------------------------------------------------

    @functools.cache  # noqa: B019
    def exits(self, edge_id: str) -> tuple[Exit, ...]:
        """Ways on from the end of ``edge_id`` for a car, turnarounds only if nothing else."""
        edge = self.net.getEdge(edge_id)
        found = []
        for to_edge, conns in edge.getOutgoing().items():
            if to_edge.getFunction() != "" or self._driving_lane(to_edge) is None:
                continue
            conn = next(
                (
                    c
                    for c in conns
                    if c.getFromLane().allows("passenger") and c.getToLane().allows("passenger")
                ),
                None,
            )
            if conn is not None:
                found.append(self._exit(conn, to_edge))
        real = [e for e in found if e.turn is not Turn.LANE_FOLLOW]
        return tuple(sorted(real or found, key=lambda e: list(Turn).index(e.turn)))

    def _exit(self, conn: sumolib.net.connection.Connection, to_edge: object) -> Exit:
        via = self._via_chain(conn.getViaLaneID())
        tls = conn.getTLSID() or ""
        control = (
            JunctionControl.TRAFFIC_LIGHT
            if tls
            else _CONTROL.get(conn.getState(), JunctionControl.PRIORITY)
        )
        return Exit(
            _TURNS.get(conn.getDirection(), Turn.STRAIGHT),
            to_edge.getID(),
            via,
            tls,
            conn.getTLLinkIndex(),
            control,
            float(to_edge.getLength()),
        )

    def _via_chain(self, lane_id: str) -> tuple[str, ...]:
        chain = []
        while lane_id and lane_id.startswith(":"):
            chain.append(lane_id)
            nxt = [c.getToLane().getID() for c in self.net.getLane(lane_id).getOutgoing()]
            lane_id = nxt[0] if nxt else ""
        return tuple(chain)

    @functools.cache  # noqa: B019
    def junction_of(self, edge_id: str) -> str:
        return self.net.getEdge(edge_id).getToNode().getID()

    def junction_type(self, junction_id: str) -> str:
        return self.net.getNode(junction_id).getType()

    @functools.cache  # noqa: B019
    def is_real_junction(self, edge_id: str) -> bool:
        """Whether the end of ``edge_id`` is a junction with a choice or crossing traffic."""
        node = self.net.getEdge(edge_id).getToNode()
        legs = {e.getFromNode().getID() for e in node.getIncoming() if e.getFunction() == ""}
        legs |= {e.getToNode().getID() for e in node.getOutgoing() if e.getFunction() == ""}
        return len(legs) >= 3

    @functools.cache  # noqa: B019
    def incoming_edges(self, junction_id: str) -> tuple[str, ...]:
        node = self.net.getNode(junction_id)
        return tuple(
            e.getID()
            for e in node.getIncoming()
            if e.getFunction() == "" and self._driving_lane(e) is not None
        )

    # --- paths -----------------------------------------------------------------------------

    def route_lanes(self, edges: list[str]) -> list[str]:
        """Driving lanes of ``edges`` with the internal lanes that join them."""
        lanes: list[str] = []
        for i, edge in enumerate(edges):
            lanes.append(self.driving_lane(edge))
            if i + 1 < len(edges):
                ex = next((e for e in self.exits(edge) if e.to_edge == edges[i + 1]), None)
                if ex is not None:
                    lanes += ex.via_lanes
        return lanes

    def route_path(self, edges: list[str], spacing_m: float = 1.0) -> Path:
        points: list[Point] = []
        for lane in self.route_lanes(edges):
            points += self.lane_shape(lane)
        return Path.from_points(points, spacing_m)

    # --- crossings -------------------------------------------------------------------------

    def _crossings(self) -> tuple[Crossing, ...]:
        found = []
        for edge in self.net.getEdges(withInternal=True):
            if edge.getFunction() != "crossing":
                continue
            lane = edge.getLanes()[0]
            crossed = tuple(e.getID() for e in edge.getCrossingEdges())
            found.append(
                Crossing(
                    edge.getID(),
                    edge.getToNode().getID() if edge.getToNode() else "",
                    tuple(map(tuple, lane.getShape())),
                    float(lane.getWidth()),
                    crossed,
                )
            )
        return tuple(found)

    @functools.cache  # noqa: B019
    def crossings_at(self, junction_id: str) -> tuple[Crossing, ...]:
        prefix = f":{junction_id}_c"
        return tuple(c for c in self.crossings if c.id.startswith(prefix))


def read_buildings(poly_file: FilePath) -> list[list[Point]]:
    """Polygons of type 'building' from a SUMO polygon file."""
    root = ET.parse(poly_file).getroot()
    polygons = []
    for poly in root.iter("poly"):
        if poly.get("type", "") != "building":
            continue
        pts = [tuple(map(float, p.split(","))) for p in poly.get("shape", "").split()]
        if len(pts) >= 3:
            polygons.append([(x, y) for x, y, *_ in pts])
    return polygons


def read_parking(add_file: FilePath) -> tuple[ParkingSpot, ...]:
    root = ET.parse(add_file).getroot()
    return tuple(
        ParkingSpot(
            p.get("id", ""),
            p.get("lane", ""),
            float(p.get("startPos", 0)),
            float(p.get("endPos", 0)),
            int(p.get("roadsideCapacity", 0)),
        )
        for p in root.iter("parkingArea")
    )


@functools.cache
def load_network(
    net_file: str, poly_file: str | None = None, add_file: str | None = None
) -> RoadNetwork:
    """One :class:`RoadNetwork` per file set for the process."""
    return RoadNetwork(
        FilePath(net_file),
        FilePath(poly_file) if poly_file else None,
        FilePath(add_file) if add_file else None,
    )
