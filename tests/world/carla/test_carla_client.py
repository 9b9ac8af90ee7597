"""The CARLA backend against the real 0.9.16 client wheel, with no server: every name it uses
exists, the conversions agree with CARLA's own classes, Town02's map view matches the SUMO import
of the same file, and a missing server is one line."""

from __future__ import annotations

import ast
import json
import math
import time
from pathlib import Path

import numpy as np
import pytest

carla = pytest.importorskip(
    "carla", reason="the carla extra (CARLA 0.9.16 client) is not installed"
)

from asildrive.messages import ControlCommand  # noqa: E402
from asildrive.world.base import WorldError  # noqa: E402
from asildrive.world.carla import convert, names  # noqa: E402
from asildrive.world.weather import preset, preset_names  # noqa: E402

BACKEND = Path(convert.__file__).parent
TOWN02 = Path(__file__).parents[4] / "shared" / "maps" / "Town02.xodr"


@pytest.mark.parametrize("cls", sorted(names.USED))
def test_every_name_the_backend_uses_is_in_the_wheel(cls: str) -> None:
    owner = getattr(carla, cls)
    missing = [name for name in names.USED[cls] if not hasattr(owner, name)]
    assert not missing, f"carla.{cls} has no {missing}"


def test_the_check_would_catch_a_misspelt_name() -> None:
    assert not hasattr(carla.Client, "get_server_versions")
    assert not hasattr(carla.World, "apply_setting")


def _module_names(path: Path) -> set[str]:
    """``carla.X`` and ``carla.X.Y`` names in a source file."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            if node.value.id == "carla":
                found.add(node.attr)
        elif (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Attribute)
            and isinstance(node.value.value, ast.Name)
            and node.value.value.id == "carla"
        ):
            found.add(f"{node.value.attr}.{node.attr}")
    return found


def test_every_module_level_name_in_the_backend_source_is_in_the_wheel() -> None:
    used = set().union(*(_module_names(p) for p in BACKEND.glob("*.py")))
    assert {"Transform", "VehicleControl", "WeatherParameters"} <= used
    missing = []
    for name in sorted(used):
        owner: object = carla
        for part in name.split("."):
            owner = getattr(owner, part, None)
        if owner is None:
            missing.append(name)
    assert not missing, missing


def test_blueprint_names_are_carla_s() -> None:
    kinds = {"vehicle", "sensor", "controller", "walker", "static"}
    assert all(b.split(".")[0] in kinds for b in names.BLUEPRINTS)


@pytest.mark.parametrize("name", preset_names())
def test_each_preset_is_the_client_s_preset_of_its_name(name: str) -> None:
    assert convert.preset_matches(name)
    params = convert.weather_to_carla(preset(name))
    assert convert.weather_from_carla(params, name) == preset(name)


def test_the_client_has_exactly_two_presets_more_than_ours() -> None:
    theirs = {n for n in dir(carla.WeatherParameters) if n[0].isupper()}
    assert theirs - set(preset_names()) == {"Default", "DustStorm"}


def test_a_blend_goes_field_by_field() -> None:
    from asildrive.world.weather import interpolate

    storm = interpolate(preset("MidRainyNoon"), preset("HardRainNoon"), 0.5, name="Custom")
    params = convert.weather_to_carla(storm)
    assert params.precipitation == pytest.approx(storm.precipitation)


def test_a_command_becomes_a_vehicle_control_never_nan() -> None:
    control = convert.control_to_carla(ControlCommand(throttle=0.4, brake=0.0, steer=0.3))
    assert isinstance(control, carla.VehicleControl)
    assert (control.throttle, control.brake) == pytest.approx((0.4, 0.0))
    assert control.steer == pytest.approx(0.3)  # both conventions: > 0 turns right
    broken = ControlCommand.__new__(ControlCommand)
    object.__setattr__(broken, "throttle", math.nan)
    object.__setattr__(broken, "brake", math.nan)
    object.__setattr__(broken, "steer", math.nan)
    safe = convert.control_to_carla(broken)
    assert (safe.throttle, safe.brake, safe.steer) == (0.0, 1.0, 0.0)  # unknown: brake


def test_transforms_go_between_carla_s_left_handed_frame_and_ours() -> None:
    t = convert.transform_to_carla(10.0, 20.0, math.radians(30.0), z=0.3)
    assert isinstance(t, carla.Transform)
    assert (t.location.x, t.location.y, t.rotation.yaw) == pytest.approx((10.0, -20.0, -30.0))
    assert convert.transform_from_carla(t) == pytest.approx((10.0, 20.0, math.radians(30.0)))
    # CARLA's yaw 90 deg points along its +y, which is our -y: south, our yaw -90 deg
    _, y, yaw = convert.pose_from_carla(0.0, 5.0, 90.0)
    assert (y, yaw) == pytest.approx((-5.0, -math.pi / 2))
    assert convert.velocity_from_carla(carla.Vector3D(1.0, 2.0, 0.0)) == (1.0, -2.0)


def test_camera_and_lidar_buffers_become_a_sensor_frame_s_arrays() -> None:
    bgra = np.zeros((2, 3, 4), np.uint8)
    bgra[0, 1] = (10, 20, 30, 255)  # B, G, R, A
    rgb = convert.image_from_carla(bgra.tobytes(), 3, 2)
    assert rgb.shape == (2, 3, 3) and tuple(rgb[0, 1]) == (30, 20, 10)
    with pytest.raises(ValueError, match="not 3 x 3 BGRA"):
        convert.image_from_carla(bgra.tobytes(), 3, 3)
    raw = np.array([[1.0, 2.0, -0.5, 0.7], [3.0, -1.0, 0.0, 0.2]], np.float32)
    cloud = convert.lidar_from_carla(raw.tobytes(), (0.0, 0.0, 2.4))
    assert cloud.dtype == np.float32 and cloud.shape == (2, 4)
    assert cloud[0].tolist() == pytest.approx([1.0, -2.0, 1.9, 0.7])  # y left, on the ground


def test_no_server_is_one_line_naming_host_and_port() -> None:
    from asildrive.world.carla.client import connect

    start = time.perf_counter()
    with pytest.raises(WorldError, match=r"no CARLA server answered at 127\.0\.0\.1:1 within 1 s"):
        connect("127.0.0.1", 1, timeout_s=1.0)
    assert time.perf_counter() - start < 10.0


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_town02_s_map_view_lies_on_the_sumo_import_of_the_same_file(tmp_path: Path) -> None:
    from asildrive.world.carla.mapview import map_view_of
    from asildrive.world.factory import make_world, network_file

    view = map_view_of(carla.Map("Town02", TOWN02.read_text()))
    sumo = make_world(net=network_file("town02", TOWN02, tmp_path)).map_view
    assert len(view.roads) == len(sumo.roads) == 40
    assert all(r.opposite for r in view.roads)
    assert len(view.signal_heads) > 0 and all(
        h.lane_id in view.lanes_by_id for h in view.signal_heads
    )
    assert sum(r.stop_line for r in view.roads) >= 20
    points = np.array([p for lane in view.road_lanes() for p in lane.shape])
    gaps = []
    for road in sumo.roads:  # the frame conventions: CARLA's y flipped lands on OpenDRIVE's
        shape = sumo.lane(road.lane_id).shape
        mid = shape[len(shape) // 2]
        gaps.append(float(np.min(np.hypot(*(points - mid).T))))
    assert np.median(gaps) < 0.5 and max(gaps) < 1.0
    assert not view.crossings  # this Town02 file has no crosswalks


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_the_junction_graph_is_the_sumo_import_s(tmp_path: Path) -> None:
    from collections import Counter

    from asildrive.world.carla.mapview import map_view_of
    from asildrive.world.carla.routegen import junction_graph
    from asildrive.world.factory import make_world, network_file

    carla_map = carla.Map("Town02", TOWN02.read_text())
    graph = junction_graph(carla_map, map_view_of(carla_map))
    net = make_world(net=network_file("town02", TOWN02, tmp_path)).network
    assert Counter(len(v) for v in graph.values()) == Counter(
        len(net.exits(e)) for e in net.road_edges
    )
    assert Counter(e.turn for v in graph.values() for e in v) == Counter(
        x.turn for e in net.road_edges for x in net.exits(e)
    )


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_routes_generate_world_carla_makes_a_route_set_from_the_map(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from asildrive.cli import app
    from asildrive.world.route import load_route_set

    out = tmp_path / "carla.yaml"
    args = ["routes", "generate", "--world", "carla", "--xodr", str(TOWN02), "--count", "6"]
    result = CliRunner().invoke(app, [*args, "--seed", "4", "--out", str(out)])
    assert result.exit_code == 0, result.output
    routes = load_route_set(str(out))
    assert routes.network == "carla:Town02" and len(routes.routes) == 6
    assert {r.split for r in routes.routes} == {"dev", "test"}
    assert all(len(r.turns) >= 3 and r.start.count(":") == 2 for r in routes.routes)
    again = tmp_path / "again.yaml"
    CliRunner().invoke(app, [*args, "--seed", "4", "--out", str(again)])
    assert [r.turns for r in load_route_set(str(again)).routes] == [r.turns for r in routes.routes]


def test_the_tick_s_camera_and_lidar_buffers_become_its_sensor_frame() -> None:
    """Buffers shaped as carla.Image (BGRA) and carla.LidarMeasurement (float32 x 4), kept by
    the sensors' callbacks, read for the frame the tick returned; a stale one is a drop."""
    from types import SimpleNamespace

    from asildrive.world.carla.sensors import CarlaSensors
    from asildrive.world.sensors.spec import CameraSpec

    sensors = CarlaSensors(CameraSpec(width=4, height=2))
    bgra = np.full((2, 4, 4), 200, np.uint8).tobytes()
    sensors._keep("camera", SimpleNamespace(raw_data=bgra, width=4, height=2, frame=7))
    cloud = np.array([[1, 2, 0, 0.5]], np.float32).tobytes()
    sensors._keep("lidar", SimpleNamespace(raw_data=cloud, frame=7))
    frame = sensors.frame(3, 7)
    assert frame.tick == 3 and frame.camera.shape == (2, 4, 3) and frame.lidar.shape == (1, 4)
    assert frame.lidar[0, 1] == -2.0  # y to our left
    import asildrive.world.carla.sensors as module

    module.WAIT_S, wait = 0.01, module.WAIT_S
    try:
        stale = sensors.frame(4, 8)
    finally:
        module.WAIT_S = wait
    assert stale.camera is None and stale.lidar is None


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_a_planned_carla_route_is_the_roads_the_lane_route_follows() -> None:
    from asildrive.world.carla.mapview import lane_key, map_view_of
    from asildrive.world.carla.route import LaneRoute
    from asildrive.world.carla.routegen import generate_routes, junction_graph
    from asildrive.world.carla.routeplan import plan_route
    from asildrive.world.route import Route, RouteError

    carla_map = carla.Map("Town02", TOWN02.read_text())
    view = map_view_of(carla_map)
    graph = junction_graph(carla_map, view)
    for route in generate_routes(carla_map, 5, 2, "carla:Town02"):
        plan = plan_route(view, graph, route)
        assert 300.0 <= plan.length_m <= 2000.0 + 100.0
        assert len(plan.junctions) >= len(route.turns)
        x, y = view.lane(route.start).shape[3]
        start = carla_map.get_waypoint(convert.transform_to_carla(x, y, 0.0).location)
        driven: list[str] = []
        for wp in LaneRoute(start, plan.roads).ahead(start, plan.length_m + 20.0):
            key = lane_key(wp)
            if key in {r.id for r in view.roads} and (not driven or driven[-1] != key):
                driven.append(key)
        assert driven[: len(plan.roads)] == list(plan.roads), route.name
    bad = Route("bad", "carla:Town02", "dev", "999:0:1", (), "ClearNoon", source="f.yaml:3")
    with pytest.raises(RouteError, match="no road '999:0:1' here"):
        plan_route(view, graph, bad)


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_the_junction_entry_ahead_is_the_last_lane_waypoint_before_it() -> None:
    from asildrive.world.carla.route import LaneRoute

    carla_map = carla.Map("Town02", TOWN02.read_text())
    start = next(w for w in carla_map.generate_waypoints(2.0) if not w.is_junction)
    route = LaneRoute(start)
    entry = route.entry_ahead(start)
    distance, exits = route.junction_ahead(start)
    if entry is None:
        assert distance == math.inf and not exits
        return
    assert not entry.is_junction and any(n.is_junction for n in entry.next(1.0))
    assert exits and 0 < distance < 80.0


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_the_light_ahead_is_looked_up_from_the_map_not_the_trigger_box() -> None:
    """On a signalled road the ego asks the server for the light its lane's head names, well
    before the stop line (CARLA's own get_traffic_light knows it only in the trigger box)."""
    from asildrive.world.carla.mapview import lane_key, map_view_of
    from asildrive.world.carla.observe import LIGHT_RANGE_M, light_ahead
    from asildrive.world.carla.route import LaneRoute

    carla_map = carla.Map("Town02", TOWN02.read_text())
    view = map_view_of(carla_map)
    heads = {h.lane_id: h.key for h in view.signal_heads}
    road = next(r for r in view.roads if r.id in heads and r.length_m > 40)
    x, y = view.lane(road.id).shape[5]
    start = carla_map.get_waypoint(convert.transform_to_carla(x, y, 0.0).location)
    assert lane_key(start) == road.id
    asked = []

    class Ids:  # records which id is asked for; a server would return the light actor
        def get_traffic_light_from_opendrive_id(self, signal: str) -> None:
            asked.append(signal)

    path = LaneRoute(start).ahead(start, LIGHT_RANGE_M)
    light, info = light_ahead(Ids(), heads, path, 2.35)
    assert asked == [heads[road.id]] and light is None and info.state.value == "none"


@pytest.mark.skipif(not TOWN02.is_file(), reason="../shared/maps/Town02.xodr is not beside")
def test_a_carla_run_s_meta_gives_its_map_back_without_a_server(tmp_path: Path) -> None:
    """What replay and report read: meta.json names the server's OpenDRIVE (CarlaWorld caches
    it); the map view comes back from it with no server."""
    from asildrive.world.factory import load_map_view

    meta = {"backend": "carla", "map": "Town02", "xodr": str(TOWN02)}
    assert len(load_map_view(meta).roads) == 40
    with pytest.raises(WorldError, match="the CARLA run's map file is gone"):
        load_map_view({**meta, "xodr": str(tmp_path / "gone.xodr")})


def test_a_carla_run_folder_keeps_the_server_s_map(tmp_path: Path) -> None:
    """write_meta copies the OpenDRIVE a CARLA world names into the run folder."""
    from types import SimpleNamespace

    from asildrive.episode import write_meta
    from asildrive.world.scenario import random_scenario

    source = tmp_path / "cache.xodr"
    source.write_text("<OpenDRIVE/>")
    world = SimpleNamespace(
        map_files=lambda: {"backend": "carla", "map": "Town02", "xodr": str(source)}
    )
    driver = SimpleNamespace(config={"strategy": "base"}, name="stack")
    run = tmp_path / "run"
    run.mkdir()
    write_meta(run, world, random_scenario(1), 1, driver)
    meta = json.loads((run / "meta.json").read_text())
    assert meta["xodr"] == str((run / "map.xodr").resolve())
    assert (run / "map.xodr").read_text() == "<OpenDRIVE/>"
