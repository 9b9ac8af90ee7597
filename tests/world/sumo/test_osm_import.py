"""An OpenStreetMap extract as a world (issue 18): the two shipped extracts (hand-made by
``osm/make_extracts.py``, not downloaded) import with SUMO's netconvert and polyconvert; a
random episode and a generated route drive on the tagged one."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.world.base import WorldError
from asildrive.world.factory import import_osm_map, make_world
from asildrive.world.route import route_scenario
from asildrive.world.scenario import random_scenario
from asildrive.world.sumo.netbuild import polygons_beside
from asildrive.world.sumo.routegen import generate_routes
from asildrive.world.sumo.routeplan import plan_route

OSM = Path(__file__).parent / "osm"


@pytest.fixture(scope="module")
def nets(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("osm")
    return {
        name: import_osm_map(OSM / f"grid_{name}.osm", folder / f"grid_{name}.net.xml")[0]
        for name in ("tagged", "untagged")
    }


@pytest.mark.parametrize("name", ["tagged", "untagged"])
def test_both_extracts_give_signals_crossings_sidewalks_and_buildings(nets, name) -> None:
    world = make_world(net=nets[name])
    view = world.map_view
    assert polygons_beside(nets[name]).is_file() and len(world.network.buildings.polygons) == 4
    assert len(view.signal_heads) > 0  # the centre junction's signal (tagged on its node)
    assert len(view.crossings) >= 4  # guessed at the junctions
    assert any(lane.kind.value == "sidewalk" for lane in view.lanes)


def test_a_random_episode_and_a_generated_route_drive_on_it(nets, tmp_path: Path) -> None:
    world = make_world(net=nets["tagged"])
    summary = run_episode(
        world, StackDriver(), None, random_scenario(3), 3, steps=300, out_dir=tmp_path / "random"
    ).summary
    assert summary["steps"] == 300 and summary["distance_m"] > 20.0
    routes = generate_routes(world.network, 2, 1, "grid_tagged")
    assert routes and all(len(plan_route(world.network, r).junctions) >= 3 for r in routes)
    plan = plan_route(world.network, routes[0])
    scenario = route_scenario(routes[0], plan, 300)
    route_run = run_episode(world, StackDriver(), None, scenario, 1, out_dir=tmp_path / "route")
    assert route_run.summary["distance_m"] > 20.0


def test_a_file_that_is_not_osm_is_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "town.osm"
    bad.write_text("<OpenDRIVE/>")
    with pytest.raises(WorldError, match=r"not an OpenStreetMap file \(root element <OpenDRIVE>\)"):
        import_osm_map(bad, tmp_path / "x.net.xml")
