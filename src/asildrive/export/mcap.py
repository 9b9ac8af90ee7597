"""A run folder as an MCAP file that Foxglove opens with no configuration (issue 18).

Topics, every message logged at the simulation time of its tick (``t`` x 1e9 ns, so 50 ms
apart), never the wall clock:

- ``/scene`` ``foxglove.SceneUpdate`` (protobuf), in the ``map`` frame: at the first tick the
  static map (lane centre lines by kind, crossings, junction outlines; kept for good), then
  every tick the ego, every actor as a box by kind, the lights as spheres in their colour and
  the planned path as a line, each living one tick (what is gone vanishes);
- ``/tf`` ``foxglove.FrameTransform``: ``map`` -> ``ego``, the ego's pose;
- ``/decision`` (JSON): the tick's decision as the trace has it: target speed, stop,
  ``decided_by``, the governing rule, each agent's recommendation with its confidence and
  reasoning;
- ``/command`` (JSON): the command applied;
- in sensor mode, from what ``run --record-sensors`` kept (``world.sensors.record``):
  ``/camera`` ``foxglove.CompressedImage`` (the JPEG frame, ``camera`` frame) and ``/lidar``
  ``foxglove.PointCloud`` (x, y, z, intensity float32 in the ``ego`` frame), at the ticks a
  sensor delivered.

The container is written with the ``mcap`` library and the Foxglove schemas come from
``foxglove-schemas-protobuf`` (the optional extra ``asildrive[mcap]``); nothing here writes the
binary format by hand.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from asildrive.errors import UserError
from asildrive.replay.run import Run, load_run

MAP_FRAME, EGO_FRAME, CAMERA_FRAME = "map", "ego", "camera"
TICK_LIFETIME_NS = 50_000_000  # a dynamic entity lives one tick unless the next one replaces it
# RGBA per actor kind, light state and lane kind
KIND_COLOURS = {
    "vehicle": (0.25, 0.55, 0.95, 0.9),
    "pedestrian": (0.95, 0.75, 0.1, 0.95),
    "cyclist": (0.2, 0.8, 0.4, 0.95),
    "static": (0.6, 0.6, 0.6, 0.9),
}
EGO_COLOUR = (0.1, 0.35, 0.85, 1.0)
LIGHT_COLOURS = {
    "red": (0.9, 0.1, 0.1, 1.0),
    "yellow": (0.95, 0.8, 0.1, 1.0),
    "green": (0.1, 0.8, 0.2, 1.0),
}
PATH_COLOUR = (0.2, 0.85, 0.9, 1.0)
LANE_COLOURS = {"driving": (0.8, 0.8, 0.8, 1.0), "sidewalk": (0.55, 0.55, 0.5, 1.0)}
HEIGHTS_M = {"vehicle": 1.5, "pedestrian": 1.8, "cyclist": 1.7, "static": 1.0}


class McapMissingError(UserError):
    """``export --format mcap`` without the extra installed."""


def _modules() -> Any:
    try:
        from foxglove_schemas_protobuf import (
            Color_pb2,
            CompressedImage_pb2,
            CubePrimitive_pb2,
            FrameTransform_pb2,
            LinePrimitive_pb2,
            PackedElementField_pb2,
            Point3_pb2,
            PointCloud_pb2,
            Pose_pb2,
            Quaternion_pb2,
            SceneEntity_pb2,
            SceneUpdate_pb2,
            SpherePrimitive_pb2,
            Vector3_pb2,
        )
        from mcap.writer import Writer
        from mcap_protobuf.schema import register_schema
    except ImportError:
        raise McapMissingError(
            "--format mcap needs the MCAP libraries: pip install 'asildrive[mcap]' "
            "(or -c constraints.txt mcap mcap-protobuf-support foxglove-schemas-protobuf)"
        ) from None
    return {
        "Color": Color_pb2.Color,
        "CompressedImage": CompressedImage_pb2.CompressedImage,
        "Field": PackedElementField_pb2.PackedElementField,
        "PointCloud": PointCloud_pb2.PointCloud,
        "Cube": CubePrimitive_pb2.CubePrimitive,
        "FrameTransform": FrameTransform_pb2.FrameTransform,
        "Line": LinePrimitive_pb2.LinePrimitive,
        "Point3": Point3_pb2.Point3,
        "Pose": Pose_pb2.Pose,
        "Quaternion": Quaternion_pb2.Quaternion,
        "Entity": SceneEntity_pb2.SceneEntity,
        "SceneUpdate": SceneUpdate_pb2.SceneUpdate,
        "Sphere": SpherePrimitive_pb2.SpherePrimitive,
        "Vector3": Vector3_pb2.Vector3,
        "Writer": Writer,
        "register_schema": register_schema,
    }


def export_mcap(run_dir: Path, out: Path) -> dict[str, Any]:
    """Write ``run_dir``'s episode to ``out``; what was written (ticks, messages, bytes)."""
    from asildrive.world.sensors.record import recorded

    fox = _modules()
    run = load_run(run_dir)
    camera, lidar = recorded(run.folder)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("wb") as handle:
        writer = fox["Writer"](handle)
        writer.start(profile="", library="asildrive")
        channels = _channels(writer, fox, bool(camera), bool(lidar))
        count = 0
        for index, tick in enumerate(run.ticks):
            ns = round(float(tick["t"]) * 1e9)
            scene = _scene(fox, tick, ns, _map_entities(fox, run, ns) if index == 0 else [])
            messages = [
                ("/scene", scene.SerializeToString()),
                ("/tf", _transform(fox, tick, ns).SerializeToString()),
                ("/decision", json.dumps(tick["decision"]).encode()),
                ("/command", json.dumps(tick["command"]).encode()),
            ]
            if tick["tick"] in camera:
                messages.append(("/camera", _image(fox, camera[tick["tick"]], ns)))
            if tick["tick"] in lidar:
                messages.append(("/lidar", _cloud(fox, lidar[tick["tick"]], ns)))
            for topic, data in messages:
                writer.add_message(channels[topic], ns, data, ns, sequence=index)
                count += 1
        writer.finish()
    return {"ticks": len(run.ticks), "messages": count, "bytes": out.stat().st_size}


def _image(fox: dict[str, Any], path: Path, ns: int) -> bytes:
    message = fox["CompressedImage"](frame_id=CAMERA_FRAME, data=path.read_bytes(), format="jpeg")
    message.timestamp.FromNanoseconds(ns)
    return message.SerializeToString()


def _cloud(fox: dict[str, Any], path: Path, ns: int) -> bytes:
    import numpy as np

    with np.load(path) as data:
        points = np.ascontiguousarray(data["points"], dtype=np.float32).reshape(-1, 4)
    float32 = fox["Field"].FLOAT32
    fields = [fox["Field"](name=n, offset=4 * k, type=float32) for k, n in enumerate("xyz")]
    fields.append(fox["Field"](name="intensity", offset=12, type=float32))
    message = fox["PointCloud"](
        frame_id=EGO_FRAME,
        pose=_pose(fox, 0.0, 0.0, 0.0, 0.0),
        point_stride=16,
        fields=fields,
        data=points.tobytes(),
    )
    message.timestamp.FromNanoseconds(ns)
    return message.SerializeToString()


def _channels(writer: Any, fox: dict[str, Any], camera: bool, lidar: bool) -> dict[str, int]:
    protobuf = [("/scene", "SceneUpdate"), ("/tf", "FrameTransform")]
    protobuf += [("/camera", "CompressedImage")] if camera else []
    protobuf += [("/lidar", "PointCloud")] if lidar else []
    channels = {
        topic: writer.register_channel(topic, "protobuf", fox["register_schema"](writer, fox[name]))
        for topic, name in protobuf
    }
    for topic, title in (("/decision", "asildrive.Decision"), ("/command", "asildrive.Command")):
        schema = json.dumps({"title": title, "type": "object"}).encode()
        schema_id = writer.register_schema(title, "jsonschema", schema)
        channels[topic] = writer.register_channel(topic, "json", schema_id)
    return channels


def _quaternion(fox: dict[str, Any], yaw: float) -> Any:
    return fox["Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def _pose(fox: dict[str, Any], x: float, y: float, z: float, yaw: float) -> Any:
    return fox["Pose"](position=fox["Vector3"](x=x, y=y, z=z), orientation=_quaternion(fox, yaw))


def _colour(fox: dict[str, Any], rgba: Sequence[float]) -> Any:
    r, g, b, a = rgba
    return fox["Color"](r=r, g=g, b=b, a=a)


def _stamp(entity: Any, ns: int, lifetime_ns: int) -> None:
    entity.timestamp.FromNanoseconds(ns)
    entity.lifetime.FromNanoseconds(lifetime_ns)


def _box(fox: dict[str, Any], id_: str, x: float, y: float, yaw: float, size: Any, rgba, ns) -> Any:
    length, width, height = size
    entity = fox["Entity"](id=id_, frame_id=MAP_FRAME)
    _stamp(entity, ns, TICK_LIFETIME_NS)
    entity.cubes.append(
        fox["Cube"](
            pose=_pose(fox, x, y, height / 2.0, yaw),
            size=fox["Vector3"](x=length, y=width, z=height),
            color=_colour(fox, rgba),
        )
    )
    return entity


def _line(
    fox: dict[str, Any], points: Iterable[Sequence[float]], rgba, thickness: float, loop=False
) -> Any:
    kind = fox["Line"].LINE_LOOP if loop else fox["Line"].LINE_STRIP
    return fox["Line"](
        type=kind,
        thickness=thickness,
        scale_invariant=False,
        points=[fox["Point3"](x=float(p[0]), y=float(p[1]), z=0.02) for p in points],
        color=_colour(fox, rgba),
    )


def _scene(fox: dict[str, Any], tick: dict[str, Any], ns: int, static: list) -> Any:
    ego = tick["ego"]
    entities = list(static)
    size = (ego["length_m"], ego["width_m"], 1.5)
    entities.append(_box(fox, "ego", ego["x"], ego["y"], ego["yaw"], size, EGO_COLOUR, ns))
    for actor in tick["actors"]:
        kind = actor["kind"]
        size = (actor["length_m"], actor["width_m"], HEIGHTS_M.get(kind, 1.0))
        rgba = KIND_COLOURS.get(kind, KIND_COLOURS["static"])
        entities.append(
            _box(fox, f"{kind}/{actor['id']}", actor["x"], actor["y"], actor["yaw"], size, rgba, ns)
        )
    for light in tick.get("lights", []):
        entity = fox["Entity"](id=f"light/{light['id']}", frame_id=MAP_FRAME)
        _stamp(entity, ns, TICK_LIFETIME_NS)
        rgba = LIGHT_COLOURS.get(light["state"], (0.5, 0.5, 0.5, 1.0))
        entity.spheres.append(
            fox["Sphere"](
                pose=_pose(fox, light["x"], light["y"], 3.0, 0.0),
                size=fox["Vector3"](x=0.6, y=0.6, z=0.6),
                color=_colour(fox, rgba),
            )
        )
        entities.append(entity)
    if len(tick.get("path", [])) >= 2:
        entity = fox["Entity"](id="planned_path", frame_id=MAP_FRAME)
        _stamp(entity, ns, TICK_LIFETIME_NS)
        entity.lines.append(_line(fox, tick["path"], PATH_COLOUR, 0.3))
        entities.append(entity)
    return fox["SceneUpdate"](entities=entities)


def _map_entities(fox: dict[str, Any], run: Run, ns: int) -> list:
    """The static map, kept for good (lifetime 0), or nothing when the map cannot be read."""
    from asildrive.world.factory import load_map_view

    try:
        view = load_map_view(run.meta)
    except (UserError, OSError):  # a run whose map files are gone keeps its dynamic scene
        return []
    entity = fox["Entity"](id="map", frame_id=MAP_FRAME)
    _stamp(entity, ns, 0)
    for lane in view.lanes:
        rgba = LANE_COLOURS.get(lane.kind.value, LANE_COLOURS["sidewalk"])
        entity.lines.append(_line(fox, lane.shape, rgba, max(0.1, 0.1 * lane.width_m)))
    for crossing in view.crossings:
        entity.lines.append(_line(fox, crossing.shape, (1.0, 1.0, 1.0, 0.8), crossing.width_m))
    for junction in view.junctions:
        entity.lines.append(_line(fox, junction.outline, (0.4, 0.4, 0.4, 1.0), 0.1, loop=True))
    return [entity]


def _transform(fox: dict[str, Any], tick: dict[str, Any], ns: int) -> Any:
    ego = tick["ego"]
    message = fox["FrameTransform"](
        parent_frame_id=MAP_FRAME,
        child_frame_id=EGO_FRAME,
        translation=fox["Vector3"](x=ego["x"], y=ego["y"], z=0.0),
        rotation=_quaternion(fox, ego["yaw"]),
    )
    message.timestamp.FromNanoseconds(ns)
    return message
