"""``IntersectionInfo.crosswalk_distance_m`` is from the front bumper to the crosswalk's near
edge in both perception modes (it was the ego's centre to the crossing's middle, read by the
rules as from the bumper: rule 20 stopped the car with its nose on the crossing)."""

from __future__ import annotations

import types

import pytest

from asildrive.perception.sensor.fusion import _crosswalk_near
from asildrive.world.sumo.observe import Observer


@pytest.mark.parametrize(
    ("bumper_s", "expected"),
    [(5.0, 5.0), (11.0, 0.0), (14.5, 25.5), (45.0, None), (-60.0, None)],
)
def test_the_privileged_distance_runs_from_the_bumper_to_the_near_edge(
    bumper_s: float, expected: float | None
) -> None:
    observer = Observer.__new__(Observer)
    observer._crossing_s = lambda route: ((10.0, 14.0), (40.0, 44.0))  # near, far edges
    assert observer._crosswalk_distance(None, bumper_s) == expected


def test_the_sensor_distance_is_the_zebra_bands_near_row_less_half_the_car() -> None:
    marks = types.SimpleNamespace(crosswalk=True, crosswalk_m=10.0, crosswalk_near_m=8.3)
    obs = types.SimpleNamespace(ego=types.SimpleNamespace(length_m=4.6))
    assert _crosswalk_near(marks, obs) == pytest.approx(6.0)
    marks.crosswalk_near_m = 1.0  # the band reaches under the bonnet: on it
    assert _crosswalk_near(marks, obs) == 0.0
