"""The backend-neutral map view: built once per network, read the same with or without a
running simulator, consistent with itself."""

from __future__ import annotations

import pytest

from asildrive.world.base import WorldError
from asildrive.world.factory import load_map_view, make_world
from asildrive.world.mapview import LaneKind, MapView


def test_a_network_has_one_map_view(world) -> None:
    assert make_world().map_view is world.map_view
    assert load_map_view({}) is world.map_view  # a run that names no network: our town
    assert load_map_view(world.map_files()) is world.map_view


def test_the_map_view_hashes_by_identity(world) -> None:
    view = world.map_view
    assert hash(view) == object.__hash__(view)
    assert view == view and view != MapView.of(view.boundary, view.lanes)


def test_the_town_map_holds_what_its_consumers_draw(world) -> None:
    view = world.map_view
    kinds = {lane.kind for lane in view.lanes}
    assert kinds == set(LaneKind)
    assert view.roads and view.junctions and view.crossings and view.signal_heads
    assert view.parking and view.buildings.polygons
    for road in view.roads:
        lane = view.lane(road.lane_id)
        assert lane.kind is LaneKind.DRIVING and len(lane.shape) >= 2 and lane.width_m > 0
        assert road.opposite is None or any(r.id == road.opposite for r in view.roads)
    assert all(view.lane(h.lane_id).kind is LaneKind.DRIVING for h in view.signal_heads)
    assert all(view.lane(p.lane_id) for p in view.parking)
    assert view.crossing_ids == {c.id for c in view.crossings}
    assert not view.crossing_ids & set(view.lanes_by_id)  # crossings are not surface lanes
    xmin, ymin, xmax, ymax = view.boundary
    assert xmin < xmax and ymin < ymax


def test_a_run_whose_network_is_gone_is_a_world_error(tmp_path) -> None:
    with pytest.raises(WorldError, match="missing"):
        load_map_view({"net_file": str(tmp_path / "gone.net.xml")})


def test_the_sumo_world_implements_the_simulator_protocol(world) -> None:
    from asildrive.world.base import Simulator

    members = {n for n in vars(Simulator) if not n.startswith("_")}
    assert members == {
        "map_view",
        "reset",
        "respawn",
        "step",
        "map_files",
        "hazard_record",
        "plan_route",
        "close",
    }
    assert all(hasattr(world, n) for n in members)
    assert world.hazard_record() == {"kind": "none"} or world.hazard is not None
    assert set(world.map_files()) == {"net_file", "poly_file", "add_file"}
