"""Sensor mode's 360 deg near field: LiDAR clusters outside the camera's view become objects
(issue 16: a walker beside the front corner while the ego turns), classed by their track or
their size, ranged from the front bumper, within 30 m; none from a frozen LiDAR. The privileged
model's near field is tested in ``test_privileged.py``."""

from __future__ import annotations

import math

import pytest

from asildrive.messages import LaneGeometry, LaneRelation, ObjectClass, SensorFault
from asildrive.perception.privileged import PrivilegedConfig
from asildrive.perception.sensor.detector import Detection, SimulatedDetector
from asildrive.perception.sensor.fusion import CrosswalkMemory, SensorPerception
from asildrive.perception.sensor.lidar import LidarCluster, LidarProcessor
from asildrive.perception.sensor.objects import (
    FusedObject,
    ObjectFusion,
    ObjectFusionConfig,
    classify_cluster,
)
from asildrive.world.base import ActorState, Observation
from asildrive.world.sensors.lidar import LidarSimulator
from asildrive.world.sensors.rig import SensorRig
from asildrive.world.sensors.spec import CameraSpec
from asildrive.world.weather import preset
from support import EGO_LENGTH, observation

CLEAR = preset("ClearNoon")
BUMPER = EGO_LENGTH / 2.0


def _walker(x: float, y: float, id: str = "p") -> ActorState:
    return ActorState(id, ObjectClass.PEDESTRIAN, x, y, math.pi / 2, 0.0, 0.5, 0.5)


def _car(x: float, y: float, id: str = "car", yaw: float = 0.0) -> ActorState:
    return ActorState(id, ObjectClass.VEHICLE, x, y, yaw, 0.0, 4.5, 1.8)


def _lidar_objects(
    obs: Observation,
    fusion: ObjectFusion | None = None,
    detections: tuple[Detection, ...] = (),
    seed: int = 1,
    crosswalks_m: tuple[float, ...] = (),
) -> list[FusedObject]:
    """The fused objects of one LiDAR scan of ``obs`` (the camera's boxes: ``detections``)."""
    cloud = LidarSimulator().scan(obs, seed)
    clusters = LidarProcessor().process(cloud, 0.0).clusters
    fusion = fusion or ObjectFusion(CameraSpec())
    return list(fusion.fuse(detections, clusters, LaneGeometry(), obs, crosswalks_m))


def _bearing(x: float, y: float) -> float:
    return math.degrees(math.atan2(y, x - BUMPER))


@pytest.mark.parametrize(("x", "y"), [(1.0, 1.9), (1.5, -1.6), (-0.5, 2.2)])
def test_a_walker_beside_the_front_corner_is_a_pedestrian_object(x: float, y: float) -> None:
    """Out of the camera's view (bearing 100-150 deg, 1-3 m from the bumper): the roof LiDAR's
    cluster is the object, a pedestrian, where the walker is."""
    bearing = _bearing(x, y)
    assert 100.0 < abs(bearing) < 150.0
    obs = observation((_walker(x, y),), weather=CLEAR)
    for seed in range(5):
        found = _lidar_objects(obs, seed=seed)
        assert len(found) == 1, found
        (f,) = found
        assert f.range_source == "lidar_only"
        assert f.obj.kind is ObjectClass.PEDESTRIAN
        assert f.kind_source == "size"  # 0.5 m across, 1.6 m of returns: a walker
        assert f.obj.bearing_deg == pytest.approx(bearing, abs=8.0)
        near = math.hypot(x - BUMPER + 0.25, abs(y) - 0.25)  # to its nearest side
        assert f.obj.distance_m == pytest.approx(near, abs=0.4)


def test_a_car_behind_is_reported_at_its_bearing_and_its_distance_from_the_bumper() -> None:
    """Straight behind, the sparse LiDAR (4.1 deg between columns) sees a slice of the car's
    front, too narrow to tell a car: whatever its class, it is there, at +-180 deg and at
    the distance from the ego's front bumper to the car's front."""
    found = _lidar_objects(observation((_car(-12.0, 0.0),), weather=CLEAR))
    assert found
    assert all(abs(f.obj.bearing_deg) >= 175.0 for f in found)
    nearest = min(f.obj.distance_m for f in found)
    assert nearest == pytest.approx(BUMPER + 12.0 - 2.25, abs=0.4)  # 12.1 m


def test_a_car_alongside_behind_is_a_vehicle() -> None:
    found = _lidar_objects(observation((_car(-6.0, 3.5),), weather=CLEAR))  # its side in view
    assert ObjectClass.VEHICLE in {f.obj.kind for f in found}
    assert all(100.0 < f.obj.bearing_deg < 180.0 for f in found)


def test_clusters_beyond_the_near_field_are_not_reported() -> None:
    near = ObjectFusionConfig().lidar_only_range_m
    assert near == PrivilegedConfig().near_field_m  # the same near field in both modes
    far = _car(-(near + 8.0), 0.0, "far")  # its front 36 m behind the bumper
    obs = observation((far, _car(-10.0, 4.0, "near")), weather=CLEAR)
    found = _lidar_objects(obs)
    assert found and all(f.obj.distance_m <= near for f in found)
    assert all(f.x_m > -16.0 for f in found)  # the near car's, none of the far one's
    assert _lidar_objects(observation((far,), weather=CLEAR)) == []


def test_a_frozen_lidar_gives_no_lidar_only_objects() -> None:
    obs = observation((_walker(1.0, 1.9),), weather=CLEAR, faults=(SensorFault.LIDAR_FROZEN,))
    assert _lidar_objects(obs) == []
    assert _lidar_objects(observation((_walker(1.0, 1.9),), weather=CLEAR))


def test_a_walker_the_camera_saw_stays_a_pedestrian_as_it_passes_beside() -> None:
    """The track carries the camera's class: a LiDAR-only cluster that continues it keeps it,
    whatever its footprint would say (here a walker with a pram: 1.4 m, a 'cyclist')."""
    fusion = ObjectFusion(CameraSpec())
    pram = ActorState("p", ObjectClass.PEDESTRIAN, 1.0, 2.4, 0.0, 0.0, 1.4, 0.6)
    alone = _lidar_objects(observation((pram,), weather=CLEAR))
    assert [f.obj.kind for f in alone] == [ObjectClass.CYCLIST]  # by its size
    fusion._tracks = [_track(ObjectClass.PEDESTRIAN, 1.0, 2.4)]  # the camera's, last tick
    (f,) = _lidar_objects(observation((pram,), weather=CLEAR, tick=1), fusion)
    assert f.obj.kind is ObjectClass.PEDESTRIAN and f.kind_source == "track"


def _track(kind: ObjectClass, x: float, y: float):
    from asildrive.perception.sensor.objects import _Track

    return _Track(kind, x, y, age=3)


@pytest.mark.parametrize(
    ("extent", "top", "kind", "told"),
    [
        ((4.4, 1.7, 1.2), 1.5, ObjectClass.VEHICLE, True),  # a car's side
        ((0.3, 1.8, 1.2), 1.5, ObjectClass.CYCLIST, True),  # a car end on: a cyclist (a VRU)
        ((0.1, 0.1, 2.9), 3.3, ObjectClass.STATIC, True),  # thin, too tall for anyone: a pole
        ((1.7, 0.5, 1.4), 1.7, ObjectClass.CYCLIST, True),
        ((0.4, 0.4, 1.5), 1.8, ObjectClass.PEDESTRIAN, True),  # small and tall: a walker
        ((0.4, 0.4, 0.5), 1.8, ObjectClass.PEDESTRIAN, True),  # its legs under the lowest ray
        ((0.3, 0.2, 0.3), 0.7, ObjectClass.PEDESTRIAN, False),  # small and low: unclassified
    ],
)
def test_cluster_classes_by_size_and_height(
    extent: tuple[float, float, float], top: float, kind: ObjectClass, told: bool
) -> None:
    cluster = LidarCluster((0.0, 0.0, top / 2.0), extent, 20, top_m=top)
    assert classify_cluster(cluster) == (kind, told)


def test_sensor_perception_reports_the_walker_beside_the_corner(camera) -> None:
    """End to end, camera image and LiDAR cloud rendered: the walker beside the front corner is
    in the PerceptionState; with the LiDAR out it is not (the camera cannot see it)."""
    walker = _walker(1.0, 1.9)
    rig = SensorRig(camera, LidarSimulator(), seed=3)
    perception = SensorPerception(rig, SimulatedDetector(rig.camera_spec, 3))
    state = perception.perceive(observation((walker,), weather=CLEAR))
    beside = [o for o in state.objects if abs(o.bearing_deg) > 100.0]
    assert [o.kind for o in beside] == [ObjectClass.PEDESTRIAN]
    assert beside[0].distance_m < 3.0
    assert any(o["kind_source"] == "size" for o in perception.last_trace["objects"])
    rig = SensorRig(camera, LidarSimulator(), seed=3)
    blind = SensorPerception(rig, SimulatedDetector(rig.camera_spec, 3))
    faults = (SensorFault.LIDAR_DROPOUT,)
    state = blind.perceive(observation((walker,), weather=CLEAR, faults=faults, tick=1))
    assert not [o for o in state.objects if abs(o.bearing_deg) > 100.0]


def test_a_crosswalk_is_remembered_at_its_place_while_the_car_drives_over_and_past_it() -> None:
    """Sensor town_01 seed 0: a walker on the crossing beside the front corner (2 m ahead of the
    centre, 2.5-3.8 m to its left) was not on a crosswalk for the objects once the camera no
    longer saw the crossing under the car; the ego sped past it at 1.1 m/s (a crosswalk-yield
    failure). The memory keeps each crossing where it was seen until the car is past it."""
    memory = CrosswalkMemory(behind_m=6.0, aside_m=15.0)
    assert memory.update(None, 0.0, 0.0, 0.0) == ()
    assert memory.update(10.0, 0.0, 0.0, 0.0) == (10.0,)  # seen 10 m ahead of the centre
    assert memory.update(None, 8.0, 0.0, 0.0) == pytest.approx((2.0,))  # under the front
    # the far crossing of the junction comes into view: both are kept, nearest first
    assert memory.update(20.0, 9.0, 0.0, 0.0) == pytest.approx((1.0, 20.0))
    assert memory.update(18.5, 10.0, 0.0, 0.0) == pytest.approx((0.0, 18.5))  # the far one again
    assert memory.update(None, 14.0, 0.0, 0.0) == pytest.approx((-4.0, 14.5))  # one behind
    assert memory.update(None, 16.5, 0.0, 0.0) == pytest.approx((12.0,))  # 6.5 m behind: gone
    assert memory.update(None, 35.5, 0.0, 0.0) == ()  # and the other one too
    memory.update(5.0, 0.0, 0.0, 0.0)
    assert memory.update(None, 5.0, 20.0, math.pi / 2) == ()  # 20 m aside: turned away
    memory.update(5.0, 0.0, 0.0, 0.0)
    assert memory.update(None, math.nan, 0.0, 0.0) == ()  # an unknown pose forgets it
    for k in range(6):
        memory.update(5.0, 10.0 * k, 0.0, 0.0)
    assert len(memory.points) <= CrosswalkMemory.KEPT


@pytest.mark.parametrize(("x", "y"), [(1.0, 1.9), (0.0, 2.5), (-2.0, 2.5), (2.0, -3.0)])
def test_a_walker_beside_the_car_on_a_remembered_crosswalk_is_on_it(x: float, y: float) -> None:
    """Beside the front corner, level with the centre, beside the rear door: on the crossing
    under the car (its middle where the walker is) it is a crosswalk walker, without one not."""
    obs = observation((_walker(x, y),), weather=CLEAR)
    (on,) = _lidar_objects(obs, crosswalks_m=(x + 0.5,))
    (off,) = _lidar_objects(obs)
    (far,) = _lidar_objects(obs, crosswalks_m=(x + 8.0,))  # the crossing ahead, not this one
    assert on.obj.on_crosswalk and on.obj.kind is ObjectClass.PEDESTRIAN
    assert not off.obj.on_crosswalk and not far.obj.on_crosswalk


def test_a_row_of_parked_cars_at_the_kerb_stays_out_of_the_ego_lane(camera) -> None:
    """Sensor town_01 seed 0: in a row of parked cars the camera box of each overlaps, in
    bearing, the car before it; matched to the nearest cluster in its span (two cars merged,
    near range 0.1 m), a box was put at that range on its own bearing, inside the ego lane, and
    rule 133 (static obstacle in lane) held the car 180 s. A box takes the cluster its ground
    contact agrees with, else its ground contact."""
    row = tuple(
        ActorState(f"parked_{k}", ObjectClass.VEHICLE, x, -2.9, 0.0, 0.0, 4.5, 1.8, parked=True)
        for k, x in enumerate((1.7, 7.5, 13.4, 19.3))
    )
    for seed in range(3):
        rig = SensorRig(camera, LidarSimulator(), seed=seed)
        perception = SensorPerception(rig, SimulatedDetector(rig.camera_spec, seed))
        for tick in range(3):
            state = perception.perceive(observation(row, weather=CLEAR, tick=tick))
        placed = {t["id"]: t for t in perception.last_trace["objects"] if t["id"]}
        assert "parked_1" in placed and len(placed) >= 2, placed  # the far ones may be hidden
        for t in placed.values():
            assert -3.9 < t["y"] < -1.75, t  # at the kerb, not in the lane
        assert not [o for o in state.objects if o.lane is LaneRelation.EGO_LANE], state.objects
