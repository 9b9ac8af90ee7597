"""An episode as MCAP, read back with the mcap reader: every tick a SceneUpdate, a
FrameTransform, a decision and a command, at the simulation time 50 ms apart, under Foxglove's
schema names."""

from __future__ import annotations

import itertools
import json
from collections import defaultdict
from pathlib import Path

import pytest

from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.world.scenario import load_scenario

pytest.importorskip("mcap_protobuf", reason="the optional extra asildrive[mcap]")

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from asildrive.export.mcap import export_mcap

TICKS = 120


@pytest.fixture(scope="module")
def exported(tmp_path_factory) -> tuple[Path, Path, dict]:
    from asildrive.world.factory import make_world

    folder = tmp_path_factory.mktemp("crosswalk")
    scenario = load_scenario("pedestrian_crosswalk", 1)
    run_episode(make_world(), StackDriver(), None, scenario, 1, out_dir=folder, steps=TICKS)
    out = folder / "episode.mcap"
    return folder, out, export_mcap(folder, out)


def _read(path: Path) -> tuple[dict, dict]:
    by_topic: dict[str, list] = defaultdict(list)
    protobuf = DecoderFactory()
    with path.open("rb") as handle:
        reader = make_reader(handle)
        summary = reader.get_summary()
        schemas = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding == "json":
                decoded = json.loads(message.data)
            else:
                decoded = protobuf.decoder_for(channel.message_encoding, schema)(message.data)
            by_topic[channel.topic].append((message.log_time, decoded))
    return schemas, by_topic


def test_every_tick_on_every_topic_at_the_simulation_time(exported) -> None:
    folder, path, written = exported
    schemas, by_topic = _read(path)
    assert schemas == {
        "/scene": "foxglove.SceneUpdate",
        "/tf": "foxglove.FrameTransform",
        "/decision": "asildrive.Decision",
        "/command": "asildrive.Command",
    }
    trace = [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]
    assert written["ticks"] == len(trace) and written["messages"] == 4 * len(trace)
    for topic in schemas:
        times = [t for t, _ in by_topic[topic]]
        assert len(times) == len(trace)
        assert times == [round(d["t"] * 1e9) for d in trace]  # the simulation's clock
        assert all(b - a == 50_000_000 for a, b in itertools.pairwise(times))


def test_the_scene_the_pose_and_the_decision_of_a_tick(exported) -> None:
    folder, path, _ = exported
    _, by_topic = _read(path)
    trace = [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]
    first = by_topic["/scene"][0][1]
    ids = [e.id for e in first.entities]
    assert ids[0] == "map" and first.entities[0].lines  # the static map, once, kept for good
    assert first.entities[0].lifetime.ToNanoseconds() == 0
    k = len(trace) // 2
    tick, scene = trace[k], by_topic["/scene"][k][1]
    ids = {e.id for e in scene.entities}
    assert "map" not in ids and "ego" in ids
    assert {f"{a['kind']}/{a['id']}" for a in tick["actors"]} <= ids
    ego = next(e for e in scene.entities if e.id == "ego").cubes[0]
    assert ego.pose.position.x == pytest.approx(tick["ego"]["x"])
    assert ego.size.x == pytest.approx(tick["ego"]["length_m"])
    transform = by_topic["/tf"][k][1]
    assert (transform.parent_frame_id, transform.child_frame_id) == ("map", "ego")
    assert transform.translation.y == pytest.approx(tick["ego"]["y"])
    decision = by_topic["/decision"][k][1]
    assert decision["decided_by"] == tick["decision"]["decided_by"]
    assert [r["agent"] for r in decision["recommendations"]] == [
        r["agent"] for r in tick["decision"]["recommendations"]
    ]
    assert by_topic["/command"][k][1]["steer"] == pytest.approx(tick["command"]["steer"])


def test_sensor_mode_frames_and_clouds_from_record_sensors(tmp_path: Path) -> None:
    import cv2
    import numpy as np

    from asildrive.perception.factory import PerceptionOptions
    from asildrive.world.factory import make_world
    from asildrive.world.sensors.spec import CameraSpec

    options = PerceptionOptions("sensor", record_sensors=True)
    scenario = load_scenario("pedestrian_crosswalk", 1)
    run_episode(make_world(), StackDriver(), options, scenario, 1, out_dir=tmp_path, steps=20)
    assert len(list((tmp_path / "sensors" / "camera").glob("*.jpg"))) == 20
    out = tmp_path / "sensors.mcap"
    export_mcap(tmp_path, out)
    schemas, by_topic = _read(out)
    assert schemas["/camera"] == "foxglove.CompressedImage"
    assert schemas["/lidar"] == "foxglove.PointCloud"
    assert len(by_topic["/camera"]) == len(by_topic["/scene"]) == 20
    spec = CameraSpec()
    for _, image in by_topic["/camera"]:
        assert image.format == "jpeg" and image.frame_id == "camera"
        pixels = cv2.imdecode(np.frombuffer(image.data, np.uint8), cv2.IMREAD_COLOR)
        assert pixels.shape == (spec.height, spec.width, 3)
    _, cloud = by_topic["/lidar"][5]
    assert [f.name for f in cloud.fields] == ["x", "y", "z", "intensity"]
    points = np.frombuffer(cloud.data, np.float32).reshape(-1, 4)
    recorded = np.load(tmp_path / "sensors" / "lidar" / "000005.npz")["points"]
    assert cloud.point_stride == 16 and np.array_equal(points, recorded)
