"""Sensor fusion's direction of travel: only for established tracks at a plausible speed."""

from __future__ import annotations

import math

import pytest

from asildrive.messages import ObjectClass
from asildrive.perception.sensor.objects import ObjectFusion, _Track
from asildrive.world.sensors.spec import CameraSpec

FUSION = ObjectFusion(CameraSpec())


def _track(kind: ObjectClass, vx: float, vy: float, age: int = 20) -> _Track:
    return _Track(kind, 0.0, 0.0, vx, vy, 10.0, 0.0, age)


def test_a_crossing_walker_has_its_heading_relative_to_the_ego() -> None:
    walker = _track(ObjectClass.PEDESTRIAN, 0.0, -1.4)  # walking south, the ego faces east
    assert FUSION._heading(walker, ego_yaw=0.0) == pytest.approx(-90.0)
    assert FUSION._heading(walker, ego_yaw=math.pi / 2) == pytest.approx(-180.0)


@pytest.mark.parametrize(
    "track",
    [
        _track(ObjectClass.VEHICLE, 0.6, 0.3),  # centroid jitter of a parked car
        _track(ObjectClass.PEDESTRIAN, 20.0, 15.0),  # an association jump
        _track(ObjectClass.CYCLIST, 3.0, 0.0, age=3),  # too young
        _track(ObjectClass.STATIC, 3.0, 0.0),  # no band: never
    ],
)
def test_no_heading_for_jitter_jumps_young_tracks_or_static_objects(track: _Track) -> None:
    assert FUSION._heading(track, ego_yaw=0.0) is None
