"""The committed Town02-like SUMO town meets its layout requirements (read from the built net)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections import Counter, deque
from pathlib import Path

import numpy as np
import pytest

sumolib = pytest.importorskip("sumolib")

from asildrive.world.sumo import netbuild  # noqa: E402

STOP_TYPES = {"allway_stop", "priority_stop"}
OTHER_TYPES = {"priority", "right_before_left", "traffic_light"} | STOP_TYPES


def read(path: Path):
    return sumolib.net.readNet(
        str(path), withInternal=True, withPedestrianConnections=True, withPrograms=True
    )


@pytest.fixture(scope="module")
def net():
    return read(netbuild.town_net())


def road_edges(net) -> list:
    return [e for e in net.getEdges(withInternal=False) if e.getFunction() == ""]


def drives(lane) -> bool:
    return lane.allows("passenger")


def is_sidewalk(lane) -> bool:
    return lane.getPermissions() == {"pedestrian"}


def arms(node) -> set[str]:
    """Neighbouring nodes over road edges."""
    out = {e.getToNode().getID() for e in node.getOutgoing() if e.getFunction() == ""}
    inc = {e.getFromNode().getID() for e in node.getIncoming() if e.getFunction() == ""}
    return out | inc


def road_junctions(net) -> dict[str, int]:
    """Junction id -> number of roads meeting there (3 or more)."""
    counts = {n.getID(): len(arms(n)) for n in net.getNodes() if not n.getID().startswith(":")}
    return {nid: k for nid, k in counts.items() if k >= 3}


def crossings_at(net) -> Counter:
    edges = net.getEdges(withInternal=True)
    return Counter(e.getFromNode().getID() for e in edges if e.getFunction() == "crossing")


def test_town_is_town02_sized(net) -> None:
    xmin, ymin, xmax, ymax = net.getBoundary()
    assert 150 <= xmax - xmin <= 300
    assert 150 <= ymax - ymin <= 300


def test_junction_count_and_mix(net) -> None:
    junctions = road_junctions(net)
    assert len(junctions) >= 8
    assert set(junctions.values()) >= {3, 4}  # T and 4-way
    types = {nid: net.getNode(nid).getType() for nid in junctions}
    assert set(types.values()) <= OTHER_TYPES
    assert sum(t == "traffic_light" for t in types.values()) >= 4
    assert any(t in STOP_TYPES for t in types.values())


def test_traffic_lights_are_static_programs(net) -> None:
    tls = net.getTrafficLights()
    assert len(tls) >= 4
    for tl in tls:
        programs = list(tl.getPrograms().values())
        assert programs and all(p.getType() == "static" for p in programs), tl.getID()
        assert net.getNode(tl.getID()).getType() == "traffic_light"


def test_one_lane_each_way_with_sidewalk(net) -> None:
    edges = road_edges(net)
    ids = {e.getID() for e in edges}
    for edge in edges:
        lanes = edge.getLanes()
        driving = [lane for lane in lanes if drives(lane)]
        sidewalks = [lane for lane in lanes if is_sidewalk(lane)]
        assert len(driving) == 1 and len(sidewalks) == 1 and len(lanes) == 2, edge.getID()
        assert driving[0].getWidth() == pytest.approx(3.5)
        assert driving[0].getSpeed() == pytest.approx(8.33)
        assert sidewalks[0].getWidth() == pytest.approx(2.0, abs=0.3)
        a, b = edge.getFromNode().getID(), edge.getToNode().getID()
        assert f"e_{b[2:]}_{a[2:]}" in ids, f"no opposite edge for {edge.getID()}"
        assert edge.getID() == f"e_{a[2:]}_{b[2:]}"


def test_crossings_and_walkingareas(net) -> None:
    crossings = crossings_at(net)
    junctions = road_junctions(net)
    controlled = [
        n for n in junctions if net.getNode(n).getType() in STOP_TYPES | {"traffic_light"}
    ]
    assert len(controlled) >= 5
    for nid in controlled:
        assert crossings[nid] >= junctions[nid], nid  # a crosswalk over every arm
    walkingareas = [e for e in net.getEdges(withInternal=True) if e.getFunction() == "walkingarea"]
    assert len(walkingareas) >= len(junctions)


def test_rounded_corners() -> None:
    root = ET.parse(netbuild.TOWN_DIR / "town.nod.xml").getroot()
    radii = [float(n.get("radius", "nan")) for n in root.iter("node")]
    assert radii and all(6.0 <= r <= 9.0 for r in radii)
    for _, elem in ET.iterparse(netbuild.town_net(), events=("start",)):
        assert int(elem.get("junctionCornerDetail", "0")) >= 5
        break


def circumradius(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    ab, bc, ca = np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)
    cross = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    return math.inf if cross < 1e-9 else float(ab * bc * ca / (2.0 * cross))


def arcs(shape: list[tuple[float, float]], min_turn_deg: float = 0.5) -> list[tuple[float, float]]:
    """(radius, length) of every run of the polyline that keeps turning the same way."""
    pts = np.asarray(shape, dtype=float)
    seg = np.diff(pts, axis=0)
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    turn = np.degrees(np.angle(np.exp(1j * np.diff(heading))))
    sign = np.where(np.abs(turn) < min_turn_deg, 0, np.sign(turn))
    runs, start = [], None
    for i, s in enumerate([*sign, 0]):
        if start is not None and s != sign[start]:
            runs.append((start + 1, i))  # the vertices start+1..i turn one way
            start = None
        if start is None and s != 0:
            start = i
    out = []
    for i, j in runs:
        run = pts[i : j + 1]
        if len(run) < 3:
            continue
        length = float(np.sum(np.linalg.norm(np.diff(run, axis=0), axis=1)))
        out.append((circumradius(run[0], run[len(run) // 2], run[-1]), length))
    return out


def test_curved_roads(net) -> None:
    curved = set()
    for edge in road_edges(net):
        lane = next(lane for lane in edge.getLanes() if drives(lane))
        if lane.getLength() < 20.0:
            continue
        if any(15.0 <= r <= 60.0 and length >= 15.0 for r, length in arcs(lane.getShape())):
            curved.add(frozenset((edge.getFromNode().getID(), edge.getToNode().getID())))
    assert len(curved) >= 2, curved


def reach(start, step) -> set[str]:
    seen, todo = {start.getID()}, deque([start])
    while todo:
        for nxt in step(todo.popleft()):
            if nxt.getID() not in seen:
                seen.add(nxt.getID())
                todo.append(nxt)
    return seen


def car_links(edge) -> list:
    return [
        to
        for to, conns in edge.getOutgoing().items()
        if any(drives(c.getFromLane()) and drives(c.getToLane()) for c in conns)
    ]


def test_strongly_connected_for_cars(net) -> None:
    edges = [e for e in road_edges(net) if e.allows("passenger")]
    ids = {e.getID() for e in edges}
    back: dict[str, list] = {e.getID(): [] for e in edges}
    for e in edges:
        assert car_links(e), f"dead end {e.getID()}"
        for to in car_links(e):
            back[to.getID()].append(e)
    assert reach(edges[0], car_links) == ids
    assert reach(edges[0], lambda e: back[e.getID()]) == ids


def point_segment_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances of points p (n,2) to segments a-b (m,2): (n, m)."""
    ab = b - a
    t = np.einsum("nmk,mk->nm", p[:, None, :] - a[None], ab) / np.maximum((ab**2).sum(1), 1e-12)
    closest = a[None] + np.clip(t, 0.0, 1.0)[..., None] * ab[None]
    return np.linalg.norm(p[:, None, :] - closest, axis=2)


def segments_cross(p: np.ndarray, q: np.ndarray) -> bool:
    """Do any segments of polyline p cross any of polyline q?"""
    a, b, c, d = p[:-1, None], p[1:, None], q[None, :-1], q[None, 1:]

    def orient(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (
            w[..., 0] - u[..., 0]
        )

    return bool(
        np.any((orient(a, b, c) * orient(a, b, d) < 0) & (orient(c, d, a) * orient(c, d, b) < 0))
    )


def polyline_gap(p: np.ndarray, q: np.ndarray) -> float:
    if segments_cross(p, q):
        return 0.0
    return float(
        min(point_segment_dist(p, q[:-1], q[1:]).min(), point_segment_dist(q, p[:-1], p[1:]).min())
    )


def inside(points: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon for points (n,2) in a closed ring (m,2)."""
    x, y = points[:, :1], points[:, 1:]
    x1, y1, x2, y2 = ring[:-1, 0], ring[:-1, 1], ring[1:, 0], ring[1:, 1]
    straddle = (y1 > y) != (y2 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
    return (np.sum(straddle & (x < xs), axis=1) % 2) == 1


@pytest.fixture(scope="module")
def polygons() -> list:
    return sumolib.shapes.polygon.read(str(netbuild.town_polygons()))


def test_buildings_are_closed_and_clear_of_lanes(net, polygons) -> None:
    buildings = [p for p in polygons if p.type == "building"]
    assert len(buildings) >= 4
    assert {p.type for p in polygons} <= {"building", "park"}
    lanes = [lane for e in net.getEdges(withInternal=True) for lane in e.getLanes()]
    for poly in buildings:
        ring = np.asarray(poly.shape, dtype=float)
        assert len(ring) >= 4 and np.allclose(ring[0], ring[-1]), poly.id
        for lane in lanes:
            shape = np.asarray(lane.getShape(), dtype=float)
            assert not inside(shape, ring).any(), (poly.id, lane.getID())
            gap = polyline_gap(ring, shape)
            if lane.getEdge().getFunction() == "":
                clearance = lane.getWidth() / 2 + (1.0 if is_sidewalk(lane) else 0.0)
                assert gap >= clearance, (poly.id, lane.getID(), gap)
            else:
                assert gap > 0.0, (poly.id, lane.getID())


def test_parking_areas_on_straight_kerbs(net) -> None:
    areas = list(ET.parse(netbuild.town_additionals()).getroot().iter("parkingArea"))
    assert len(areas) >= 2
    for area in areas:
        lane = net.getLane(area.get("lane"))
        assert drives(lane), area.get("id")
        start, end = float(area.get("startPos")), float(area.get("endPos"))
        assert 0.0 <= start < end <= lane.getLength(), area.get("id")
        assert 3 <= int(area.get("roadsideCapacity")) <= 6
        assert area.get("onRoad") == "false"
        assert all(abs(r) > 1e3 for r, _ in arcs(lane.getShape())), "parking on a curve"


def structure(net) -> dict:
    edges = {
        e.getID(): (e.getFromNode().getID(), e.getToNode().getID(), e.getFunction(),
                    tuple((lane.getID(), round(lane.getWidth(), 2), round(lane.getLength(), 2))
                          for lane in e.getLanes()))
        for e in net.getEdges(withInternal=True)
    }  # fmt: skip
    nodes = {n.getID(): (n.getType(), n.getCoord()) for n in net.getNodes()}
    conns = {
        (c.getFromLane().getID(), c.getToLane().getID(), c.getDirection(), c.getTLSID())
        for e in net.getEdges(withInternal=False)
        for lane in e.getLanes()
        for c in lane.getOutgoing()
    }
    return {"edges": edges, "nodes": nodes, "connections": conns}


def test_rebuild_matches_committed_net(net, tmp_path: Path) -> None:
    rebuilt = netbuild.build_town(tmp_path)
    assert rebuilt == tmp_path / "town.net.xml"
    assert structure(read(rebuilt)) == structure(net)


SIM_SCRIPT = """
import json, sys
import libsumo
sumo, net, add = sys.argv[1:4]
libsumo.start([sumo, "-n", net, "-a", add, "--no-step-log", "true", "--step-length", "0.5"])
try:
    libsumo.route.add("r_car", ["e_w1_c1", "e_c1_c2", "e_c2_e1"])
    libsumo.vehicle.add("car", "r_car")
    libsumo.route.add("r_parked", ["e_sw_s1"])
    libsumo.vehicle.add("parked", "r_parked", departPos="5")
    libsumo.vehicle.setParkingAreaStop("parked", "pa_sw_s1", duration=1000)
    start = libsumo.lane.getLength("e_w1_c1_0") - 3.0
    libsumo.person.add("ped", "e_w1_c1", start)
    libsumo.person.appendWalkingStage("ped", ["e_w1_c1", "e_c1_c2"], 5.0)
    car, ped, parked = set(), set(), False
    for _ in range(240):
        libsumo.simulationStep()
        if "car" in libsumo.vehicle.getIDList():
            car.add(libsumo.vehicle.getRoadID("car"))
        if "ped" in libsumo.person.getIDList():
            ped.add(libsumo.person.getRoadID("ped"))
        if "parked" in libsumo.vehicle.getIDList():
            parked = parked or libsumo.vehicle.isStoppedParking("parked")
    print(json.dumps({"car": sorted(car), "ped": sorted(ped), "parked": parked}))
finally:
    libsumo.close()
"""


def test_sumo_runs_the_town() -> None:
    """One car through two lights, one pedestrian over a crosswalk, one car parked at a kerb."""
    pytest.importorskip("libsumo")
    # A subprocess keeps libsumo's one-simulation-per-process state away from other tests.
    args = [sys.executable, "-c", SIM_SCRIPT, str(netbuild.sumo_binary("sumo")),
            str(netbuild.town_net()), str(netbuild.town_additionals())]  # fmt: skip
    proc = subprocess.run(args, capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert {"e_w1_c1", "e_c1_c2", "e_c2_e1"} <= set(result["car"])
    assert any(r.startswith(":n_c1_c") for r in result["ped"]), result["ped"]
    assert "e_c1_c2" in result["ped"]
    assert result["parked"]


def test_every_crossing_knows_the_roads_it_crosses() -> None:
    """sumolib's lxml reader (taken once lxml is installed: the xosc extra) drops a crossing's
    crossed edges; our network reads with the SAX reader, which keeps them."""
    from asildrive.world.sumo.network import RoadNetwork

    net = RoadNetwork(netbuild.town_net())
    assert net.crossings and all(c.crossed_edges for c in net.crossings)
