"""Lane detection on frames rendered from the SUMO world at known poses, against obs.lane."""

from __future__ import annotations

import numpy as np
import pytest

from asildrive.perception.sensor.lanes import LaneDetector
from support import place

# (edge, metres along its lane, ego left of the lane centre [m], heading offset [rad])
STRAIGHT = [
    ("e_n1_c1", 30.0, 0.0, 0.0),
    ("e_n1_c1", 35.0, 0.5, 0.0),
    ("e_n1_c1", 40.0, -0.5, 0.05),
    ("e_nw_w1", 40.0, 0.3, -0.05),
]
CURVED = [  # inside the town's bends: R 45 m (north-east) and R 25 m (south-east)
    ("e_n2_e1", 30.0, 0.0, 0.0),
    ("e_n2_e1", 40.0, 0.4, 0.0),
    ("e_e1_n2", 45.0, -0.4, 0.0),
    ("e_e2_s2", 30.0, 0.0, 0.0),
    ("e_e2_s2", 32.0, 0.4, 0.0),
    ("e_s2_e2", 48.0, -0.4, 0.0),
]
POSES = STRAIGHT + CURVED


def at_pose(world, pose: tuple[str, float, float, float], weather: str):
    """``support.place`` for one of this module's (edge, along, left, dyaw) poses."""
    edge, along, left, dyaw = pose
    return place(world, edge, along, weather, left, dyaw)


def measure(world, camera, poses, weather: str) -> list[tuple]:
    detector = LaneDetector(camera.spec)
    out = []
    for pose in poses:
        obs = at_pose(world, pose, weather)
        detector.reset()
        out.append((pose, obs.lane, detector.detect(camera.render(obs, 5))))
    return out


def errors(results) -> np.ndarray:
    return np.array(
        [
            (
                abs(e.center_offset_m - t.center_offset_m),
                abs(e.curvature_1pm - t.curvature_1pm),
                abs(e.heading_error_rad - t.heading_error_rad),
            )
            for _, t, e in results
        ]
    )


def test_clear_day_lanes_within_tolerance(world, camera) -> None:
    results = measure(world, camera, POSES, "ClearNoon")
    err = errors(results)
    assert err[:, 0].max() <= 0.15, err[:, 0]  # centre offset [m]
    assert err[:, 1].max() <= 0.01, err[:, 1]  # curvature [1/m]
    assert err[:, 2].max() <= 0.05, err[:, 2]  # heading [rad]
    for _, truth, est in results:
        assert est.found_left and est.found_right and est.confidence >= 0.5
        assert abs(est.lane_width_m - truth.lane_width_m) <= 0.2
        assert est.to_geometry().is_curve == (abs(est.curvature_1pm) > 0.01)


def test_heavy_rain_lanes_within_tolerance_and_less_confident(world, camera) -> None:
    clear = measure(world, camera, POSES, "ClearNoon")
    rain = measure(world, camera, POSES, "HardRainNoon")
    err = errors(rain)
    assert err[:, 0].max() <= 0.3, err[:, 0]
    assert err[:, 1].max() <= 0.02, err[:, 1]
    for (_, _, dry), (_, _, wet) in zip(clear, rain, strict=True):
        assert wet.confidence < dry.confidence


def test_night_lanes_in_the_headlights(world, camera) -> None:
    err = errors(measure(world, camera, STRAIGHT + CURVED[:3], "ClearNight"))
    assert err[:, 0].max() <= 0.15 and err[:, 1].max() <= 0.01


def test_no_markings_confidence_zero_then_the_last_estimate_is_held(world, camera) -> None:
    detector = LaneDetector(camera.spec)
    blank = np.full((camera.spec.height, camera.spec.width, 3), 80, np.uint8)
    first = detector.detect(blank)
    assert first.confidence == 0.0 and not (first.found_left or first.found_right)
    good = detector.detect(camera.render(at_pose(world, STRAIGHT[1], "ClearNoon"), 5))
    held = detector.detect(blank)
    assert held.held and not (held.found_left or held.found_right)
    assert held.center_offset_m == good.center_offset_m
    assert held.confidence == pytest.approx(good.confidence * detector.config.hold_decay)


def test_one_line_gives_the_lane_from_that_line_and_the_width(world, camera) -> None:
    obs = at_pose(world, STRAIGHT[1], "ClearNoon")
    image = camera.render(obs, 5)
    both = LaneDetector(camera.spec).detect(image)
    left_gone = image.copy()
    v0 = int(camera.spec.height * 0.45)
    left_gone[v0:, : camera.spec.width // 2] = image[-1, camera.spec.width // 2]  # asphalt
    one = LaneDetector(camera.spec).detect(left_gone)
    assert one.found_right and not one.found_left
    assert abs(one.center_offset_m - obs.lane.center_offset_m) <= 0.3
    assert 0.0 < one.confidence <= 0.5 < both.confidence  # one side: at most half
