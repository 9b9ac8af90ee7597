"""The backend-neutral :class:`MapView` of a SUMO :class:`RoadNetwork`, built once per network.

What is SUMO here stays here: lane functions (internal, walking area, crossing), link states
of stop approaches, dead-end nodes, internal lane ids (``:`` prefixed) and the straight link a
signal head shows.
"""

from __future__ import annotations

import functools
from pathlib import Path

from asildrive.world.base import WorldError
from asildrive.world.mapview import (
    Crossing,
    Junction,
    LaneKind,
    MapLane,
    MapRoad,
    MapView,
    ParkingSpot,
    SignalHead,
)
from asildrive.world.sumo.network import RoadNetwork, load_network

STOP_STATES = frozenset("sw")  # SUMO link states of stop-sign approaches


@functools.cache
def map_view(net: RoadNetwork) -> MapView:
    """The map of ``net`` (cached: one per network object)."""
    xmin, ymin, xmax, ymax = net.net.getBoundary()
    return MapView.of(
        (float(xmin), float(ymin), float(xmax), float(ymax)),
        _lanes(net),
        tuple(_road(net, e) for e in net.road_edges),
        _junctions(net),
        tuple(
            Crossing(c.id, c.junction, c.shape, c.width_m, c.crossed_edges) for c in net.crossings
        ),
        _signal_heads(net),
        tuple(ParkingSpot(p.id, p.lane_id, p.start_m, p.end_m, p.capacity) for p in net.parking),
        net.buildings,
    )


def map_view_for_files(
    net_file: str | None, poly_file: str | None = None, add_file: str | None = None
) -> MapView:
    """The map of a run's network files (our town, with its buildings and parking, when no
    network is named)."""
    from asildrive.world.sumo.netbuild import town_additionals, town_net, town_polygons

    net = net_file or str(town_net())
    own = Path(net) == town_net()
    poly = poly_file or (str(town_polygons()) if own else None)
    add = add_file or (str(town_additionals()) if own else None)
    if not Path(net).exists():
        raise WorldError(f"the run's network {net} is missing (meta.json net_file)")
    return map_view(load_network(net, poly, add))


def _lanes(net: RoadNetwork) -> tuple[MapLane, ...]:
    lanes = []
    for edge in net.net.getEdges(withInternal=True):
        function = edge.getFunction()
        if function == "crossing":
            continue
        for lane in edge.getLanes():
            road = lane.allows("passenger") or (
                lane.allows("bicycle") and not lane.allows("pedestrian")
            )
            if road:
                kind = LaneKind.JUNCTION if function == "internal" else LaneKind.DRIVING
            else:
                kind = LaneKind.WALKING_AREA if function == "walkingarea" else LaneKind.SIDEWALK
            shape = tuple((float(p[0]), float(p[1])) for p in lane.getShape())
            lanes.append(
                MapLane(lane.getID(), kind, shape, float(lane.getWidth()), float(lane.getSpeed()))
            )
    return tuple(lanes)


def _road(net: RoadNetwork, edge_id: str) -> MapRoad:
    lane_id = net.driving_lane(edge_id)
    edge = net.net.getEdge(edge_id)
    conns = [c for conns in edge.getOutgoing().values() for c in conns]
    conns = [c for c in conns if c.getFromLane().getID() == lane_id]
    stop = any(c.getTLSID() or c.getState() in STOP_STATES for c in conns)
    return MapRoad(
        edge_id,
        lane_id,
        net.edge_length(edge_id),
        net.opposite_edge(edge_id),
        stop,
        net.is_real_junction(edge_id),
    )


def _junctions(net: RoadNetwork) -> tuple[Junction, ...]:
    out = []
    for node in net.net.getNodes():
        shape = node.getShape()
        if node.getType() != "dead_end" and len(shape) >= 3:
            out.append(Junction(node.getID(), tuple((float(p[0]), float(p[1])) for p in shape)))
    return tuple(out)


def _signal_heads(net: RoadNetwork) -> tuple[SignalHead, ...]:
    """One head per signalled incoming driving lane, showing its straight link (else its first)."""
    heads = []
    for tls in net.net.getTrafficLights():
        by_lane: dict[str, list[tuple[str, int]]] = {}
        for in_lane, out_lane, index in tls.getConnections():
            if in_lane.allows("passenger") and not in_lane.getID().startswith(":"):
                by_lane.setdefault(in_lane.getID(), []).append(
                    (_direction(in_lane, out_lane), index)
                )
        for lane_id, links in sorted(by_lane.items()):
            index = next((i for d, i in links if d == "s"), min(i for _, i in links))
            heads.append(SignalHead(f"{tls.getID()}:{index}", lane_id))
    return tuple(heads)


def _direction(in_lane: object, out_lane: object) -> str:
    for conn in in_lane.getOutgoing():  # type: ignore[attr-defined]
        if conn.getToLane() is out_lane:
            return conn.getDirection()
    return ""
