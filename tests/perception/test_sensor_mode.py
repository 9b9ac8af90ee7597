"""Sensor mode end to end: the closed-loop behaviours, light colour from the image, faults,
determinism, the detector interface and the YOLO dataset export."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from asildrive.drivers import StackDriver
from asildrive.episode import Episode
from asildrive.messages import TIMING_FIELDS, ObjectClass, TrafficLightState
from asildrive.perception.factory import PerceptionModeError, PerceptionOptions, check_options
from asildrive.perception.sensor.detector import (
    YOLO_INSTALL_HINT,
    DetectorError,
    SimulatedDetector,
    make_detector,
)
from asildrive.perception.sensor.lights import classify_light
from asildrive.world.scenario import load_scenario
from asildrive.world.sensors.spec import CameraSpec
from support import assert_stops_for_walker_on_crosswalk, episode, read_trace

SENSOR = PerceptionOptions("sensor")
_run = functools.partial(episode, perception=SENSOR)


# --- the closed loop -------------------------------------------------------------------------


def test_sensor_mode_stops_before_the_line_at_a_red_light_in_heavy_rain(world, tmp_path) -> None:
    summary, trace = _run(world, "red_light_heavy_rain", tmp_path)
    assert summary["perception"] == "sensor"
    assert summary["red_light_violations"] == 0 and summary["collisions"]["total"] == 0
    stopped = [
        t
        for t in trace
        if t["perception"]["traffic_light"]["state"] == "red"
        and t["perception"]["ego_speed_kmh"] < 0.5
    ]
    assert stopped, "the ego never stood at the red light"
    assert 0.0 <= stopped[0]["perception"]["traffic_light"]["distance_m"] <= 6.0
    read = [t for t in trace if t["sensor"]["light"]["read"] == "red"]
    assert len(read) > 50, "the colour must come from the image"


def test_sensor_mode_stops_for_a_pedestrian_on_the_crosswalk(world, tmp_path) -> None:
    summary, trace = _run(world, "pedestrian_crosswalk", tmp_path)
    assert_stops_for_walker_on_crosswalk(summary, trace)
    assert any(t["sensor"]["markings"]["crosswalk"] for t in trace if t["sensor"]["markings"])


def test_sensor_mode_no_collision_when_the_lead_brakes_hard(world, tmp_path) -> None:
    for seed in (1, 2, 3):
        summary, trace = _run(world, "lead_vehicle_emergency_brake", tmp_path / str(seed), seed)
        assert summary["hazard"]["present"], summary["hazard"]
        assert summary["collisions"]["total"] == 0, (seed, summary["collisions"])
        ranged = [o for t in trace for o in t["sensor"]["objects"] if o["range_source"] == "lidar"]
        assert ranged, "objects are ranged by the LiDAR"


def test_sensor_mode_trace_says_what_each_module_measured(world, tmp_path) -> None:
    _, trace = _run(world, "random", tmp_path, seed=1, steps=60)
    record = trace[-1]["sensor"]
    assert set(record) >= {"lane", "markings", "lidar", "detections", "objects", "light"}
    assert record["lane"]["source"] in ("camera", "map")
    sources = {t["sensor"]["lane"]["source"] for t in trace}
    assert "camera" in sources, "lanes come from the camera on the open road"
    lane = trace[-1]["perception"]["lane"]
    assert all(np.isfinite(v) for v in (lane["center_offset_m"], lane["curvature_1pm"]))


def test_sensor_mode_same_seed_same_trace(world, tmp_path) -> None:
    def untimed(folder: Path) -> list[dict]:
        trace = read_trace(folder)
        for t in trace:
            for key in TIMING_FIELDS:
                t["decision"].pop(key, None)
        return trace

    _run(world, "random", tmp_path / "a", seed=4, steps=40)
    _run(world, "random", tmp_path / "b", seed=4, steps=40)
    assert untimed(tmp_path / "a") == untimed(tmp_path / "b")


def test_camera_dropout_falls_back_to_the_map_lane_and_counts_the_fault(world, tmp_path) -> None:
    _, trace = _run(world, "sensor_dropout", tmp_path)
    blind = [t for t in trace if "camera_dropout" in t["perception"]["sensors"]["faults"]]
    assert blind
    assert all(t["sensor"]["lane"]["source"] == "map" for t in blind)
    assert all(t["perception"]["lane"]["confidence"] <= 0.5 for t in blind)
    assert all(t["perception"]["traffic_light"]["state"] != "green" for t in blind)
    assert all(t["perception"]["sensors"]["perception_limitation"] >= 0.35 for t in blind)


# --- the light's colour from the image ---------------------------------------------------------


def test_light_colour_is_right_in_95_percent_of_frames_10_to_50_m_ahead_in_clear_weather(
    world,
) -> None:
    """The colour classifier on rendered frames, the governing head's projected box."""
    right = total = 0
    seen_states = set()
    for seed in (1, 2, 3):
        scenario = load_scenario("red_light_heavy_rain", seed).with_overrides(
            weather="ClearNoon", steps=260
        )
        episode = Episode(world, StackDriver(), SENSOR, scenario, seed)
        episode.reset()
        perception = episode.perception
        heads = {h.key: h for h in perception.rig.camera.scene.lights}
        done = False
        while not done:
            obs = episode.obs
            reading = _read_governing_light(perception, obs, heads, seed)
            if reading is not None:
                total += 1
                right += reading is obs.traffic_light.state
                seen_states.add(obs.traffic_light.state)
            decision, command = episode.decide()
            done = episode.act(command, decision)
        episode.finish()
    assert total >= 100, total
    assert right / total >= 0.95, (right, total)
    assert TrafficLightState.RED in seen_states


def _read_governing_light(perception, obs, heads, seed: int):
    """The classifier's colour for the governing head when it is 10-50 m ahead and wholly in
    the image (None otherwise)."""
    from asildrive.perception.sensor.detector import project_head

    truth = obs.traffic_light
    lit = (TrafficLightState.RED, TrafficLightState.YELLOW, TrafficLightState.GREEN)
    head = _governing_head(obs, heads)
    if truth.state not in lit or not 10.0 <= truth.distance_m <= 50.0 or head is None:
        return None
    projected = project_head(perception.rig.camera_spec, obs, head)
    if projected is None or projected[1] <= 0.9:
        return None
    image = perception.rig.camera.render(obs, seed)
    return classify_light(image, projected[0]).state


def _governing_head(obs, heads):
    """The head whose stop line is the governing light's (ground truth, for the test)."""
    from asildrive.perception.sensor.fusion import _path_point

    tx, ty = _path_point(obs, obs.traffic_light.distance_m + obs.ego.length_m / 2.0)
    lit = [li for li in obs.lights if li.id in heads]
    if not lit:
        return None
    best = min(lit, key=lambda li: (li.x - tx) ** 2 + (li.y - ty) ** 2)
    return heads[best.id]


def test_light_classifier_on_synthetic_heads() -> None:
    img = np.zeros((30, 12, 3), dtype=np.uint8)
    img[:] = (40, 40, 40)
    for row, colour, state in (
        (4, (255, 30, 20), TrafficLightState.RED),
        (14, (255, 200, 20), TrafficLightState.YELLOW),
        (24, (40, 230, 90), TrafficLightState.GREEN),
    ):
        lit = img.copy()
        lit[row - 2 : row + 3, 4:9] = colour
        assert classify_light(lit, (0, 0, 12, 30)).state is state
    assert classify_light(img, (0, 0, 12, 30)).state is TrafficLightState.UNKNOWN
    assert classify_light(img, (50, 50, 60, 60)).state is TrafficLightState.UNKNOWN


# --- the detector interface --------------------------------------------------------------------


def test_simulated_detector_finds_the_visible_road_users_and_never_the_hidden(world) -> None:
    scenario = load_scenario("lead_vehicle_emergency_brake", 1)
    episode = Episode(world, StackDriver(), None, scenario, 1)
    episode.reset()
    for _ in range(20):
        decision, command = episode.decide()
        episode.act(command, decision)
    obs = episode.obs
    detector = SimulatedDetector(CameraSpec(), 0)
    found = [d for k in range(10) for d in detector.detect(np.zeros((1, 1, 3)), obs)]
    ids = {d.actor_id for d in found if d.actor_id}
    assert ids, "the lead ahead is detected"
    assert not ids & set(obs.occluded_ids)
    for d in found:
        u0, v0, u1, v1 = d.box
        assert 0 <= u0 <= u1 <= 320 and 0 <= v0 <= v1 <= 180 and 0 < d.confidence <= 1


def test_unknown_detector_and_mode_list_the_choices() -> None:
    with pytest.raises(DetectorError, match="simulated, yolo"):
        make_detector("nope", CameraSpec(), 0)
    with pytest.raises(PerceptionModeError, match="privileged, sensor"):
        check_options(PerceptionOptions("lidar-only"))


def test_yolo_without_the_extra_says_how_to_install_it() -> None:
    pytest.importorskip("numpy")
    try:
        import ultralytics  # noqa: F401
    except ImportError:
        with pytest.raises(DetectorError) as info:
            check_options(PerceptionOptions("sensor", "yolo"))
        assert str(info.value) == YOLO_INSTALL_HINT
        assert "pip install 'asildrive[yolo]'" in str(info.value)
    else:  # pragma: no cover - only where the extra is installed
        pytest.skip("ultralytics is installed here")


def test_cli_detector_yolo_is_one_line_and_exit_2(tmp_path) -> None:
    from typer.testing import CliRunner

    from asildrive.cli import app

    result = CliRunner().invoke(
        app,
        ["run", "--perception", "sensor", "--detector", "yolo", "--out", str(tmp_path / "o")],
    )
    assert result.exit_code == 2
    assert "asildrive[yolo]" in result.output and "Traceback" not in result.output


# --- the dataset -------------------------------------------------------------------------------


def test_dataset_export_writes_yolo_labels_that_match_the_images(tmp_path) -> None:
    from asildrive.evaluation.dataset import CLASSES, export_dataset

    result = export_dataset(tmp_path, "red_light_heavy_rain", 1, 1, 200, 20)
    assert result.frames == 10
    assert result.labels["traffic_light"] > 0 and result.labels["vehicle"] > 0
    data = (tmp_path / "data.yaml").read_text()
    assert "train: images/train" in data and all(n in data for n in CLASSES)
    images = sorted((tmp_path / "images").rglob("*.png"))
    labels = sorted((tmp_path / "labels").rglob("*.txt"))
    assert len(images) == len(labels) == 10
    for path in labels:
        for line in path.read_text().splitlines():
            cls, cx, cy, w, h = line.split()
            assert int(cls) in range(len(CLASSES))
            assert all(0.0 <= float(v) <= 1.0 for v in (cx, cy, w, h))


def test_yolo_detector_maps_ultralytics_results_to_detections(tmp_path, monkeypatch) -> None:
    """The YOLO path against a stand-in module with ultralytics' result API (the real package
    is an optional extra, never installed by make test)."""
    import sys
    import types

    from asildrive.perception.sensor.detector import YoloDetector

    class _Column(list):
        def tolist(self) -> list:
            return list(self)

    class _Boxes:
        xyxy = _Column([[10.0, 20.0, 50.0, 60.0], [100.0, 30.0, 104.0, 40.0], [0, 0, 5, 5]])
        conf = _Column([0.9, 0.6, 0.8])
        cls = _Column([2.0, 9.0, 63.0])

    class _Result:
        def __init__(self) -> None:
            self.names = {2: "car", 9: "traffic light", 63: "laptop"}
            self.boxes = _Boxes()

    seen = {}

    class _YOLO:
        def __init__(self, path: str) -> None:
            seen["weights"] = path

        def predict(self, image, verbose: bool, conf: float):
            seen["shape"], seen["conf"] = image.shape, conf
            return [_Result()]

    monkeypatch.setitem(sys.modules, "ultralytics", types.SimpleNamespace(YOLO=_YOLO))
    weights = tmp_path / "best.pt"
    weights.write_bytes(b"weights")
    detector = YoloDetector(weights)
    found = detector.detect(np.zeros((180, 320, 3), dtype=np.uint8), None)
    assert seen["weights"] == str(weights) and seen["shape"] == (180, 320, 3)
    assert [d.kind for d in found] == [ObjectClass.VEHICLE, ObjectClass.TRAFFIC_LIGHT]
    assert found[0].box == (10.0, 20.0, 50.0, 60.0) and found[0].confidence == 0.9
    with pytest.raises(DetectorError, match="no such YOLO weights"):
        YoloDetector(tmp_path / "missing.pt")


def test_a_frame_the_backend_delivered_is_perceived_not_rendered(world) -> None:
    import dataclasses

    episode = Episode(world, StackDriver(), SENSOR, load_scenario("random", 1), 1)
    episode.reset()
    perception = episode.perception
    frame = perception.rig.capture(episode.obs)
    expected = perception.process(frame, episode.obs)

    def no_rendering(obs):  # a CARLA-like backend brings its own camera and LiDAR
        raise AssertionError("rendered although the observation carries a frame")

    perception.rig.capture = no_rendering
    got = perception.perceive(dataclasses.replace(episode.obs, sensors=frame))
    assert got.front_distance_m == expected.front_distance_m
    assert len(got.objects) == len(expected.objects)
