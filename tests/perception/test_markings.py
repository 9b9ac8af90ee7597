"""Stop lines, crosswalks and lane width from frames rendered at known distances ahead."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asildrive.perception.sensor.lanes import LaneDetector
from asildrive.perception.sensor.markings import STOP_BAR_M, MarkingDetector
from asildrive.world.ego import EgoParams
from support import place

APPROACHES = ("e_n1_c1", "e_e2_s2")  # straight; the end of the R 25 m bend
BUMPER_DISTANCES = (5.0, 8.0, 12.0, 16.0, 20.0, 25.0)  # front bumper to the stop line
BUMPER = EgoParams().length_m / 2.0  # ego centre to front bumper


def lane_length(world, edge: str) -> float:
    shape = np.asarray(world.network.lane_shape(world.network.driving_lane(edge)))
    return float(np.hypot(*np.diff(shape, axis=0).T).sum())


def truth(world, obs, edge: str) -> tuple[float, float]:
    """Ego-frame x of the stop bar's middle and of the crosswalk's centre line."""
    net = world.network
    c, s = math.cos(obs.ego.yaw), math.sin(obs.ego.yaw)

    def ahead(p) -> float:
        return (p[0] - obs.ego.x) * c + (p[1] - obs.ego.y) * s

    end = net.lane_shape(net.driving_lane(edge))[-1]
    crossing = next(k for k in net.crossings_at(net.junction_of(edge)) if edge in k.crossed_edges)
    (x1, y1), (x2, y2) = crossing.shape[0], crossing.shape[-1]
    return ahead(end) - STOP_BAR_M / 2.0, ahead(((x1 + x2) / 2.0, (y1 + y2) / 2.0))


def frames(world, camera, edge: str, weather: str, distances=BUMPER_DISTANCES):
    lanes, marks = LaneDetector(camera.spec), MarkingDetector(camera.spec)
    for d in distances:
        obs = place(world, edge, lane_length(world, edge) - BUMPER - d, weather)
        image = camera.render(obs, 5)
        lanes.reset()
        yield obs, truth(world, obs, edge), marks.detect(image, lanes.detect(image))


@pytest.mark.parametrize("edge", APPROACHES)
def test_stop_line_and_crosswalk_found_at_5_to_25_m(world, camera, edge) -> None:
    for obs, (stop, zebra), est in frames(world, camera, edge, "ClearNoon"):
        d = stop - obs.ego.length_m / 2.0
        assert est.stop_line, d
        assert abs(est.stop_line_m - stop) <= 0.3 + 0.04 * d, (d, est.stop_line_m, stop)
        assert est.crosswalk, d
        assert abs(est.crosswalk_m - zebra) <= 0.5 + 0.04 * d, (d, est.crosswalk_m, zebra)
        assert est.crosswalk_near_m < zebra < est.crosswalk_far_m
        # the world's junction distance counts from the bumper to the bar's far edge
        bumper = est.stop_distance_m(obs.ego.length_m / 2.0)
        assert abs(bumper - obs.intersection.distance_m) <= 1.0 + 0.04 * d  # world: 1 m steps
        assert abs(est.lane_width_m - obs.lane.lane_width_m) <= 0.2


def test_near_markings_in_heavy_rain(world, camera) -> None:
    for obs, (stop, zebra), est in frames(
        world, camera, APPROACHES[0], "HardRainNoon", (5.0, 8.0, 12.0)
    ):
        d = stop - obs.ego.length_m / 2.0
        assert est.stop_line and abs(est.stop_line_m - stop) <= 0.3 + 0.04 * d
        assert est.crosswalk and abs(est.crosswalk_m - zebra) <= 0.5 + 0.04 * d


def test_nothing_between_junctions(world, camera) -> None:
    marks, lanes = MarkingDetector(camera.spec), LaneDetector(camera.spec)
    for edge, along, weather in (
        ("e_n1_c1", 20.0, "ClearNoon"),
        ("e_nw_w1", 30.0, "ClearNoon"),
        ("e_n2_e1", 40.0, "ClearNoon"),  # in the R 45 m bend
        ("e_n1_c1", 20.0, "HardRainNoon"),
        ("e_n1_c1", 20.0, "ClearNight"),
    ):
        image = camera.render(place(world, edge, along, weather), 5)
        est = marks.detect(image, lanes.detect(image))
        assert not est.stop_line and not est.crosswalk, (edge, weather, est)


def test_lane_width_without_a_lane_estimate(world, camera) -> None:
    obs = place(world, "e_n1_c1", 30.0, "ClearNoon")
    est = MarkingDetector(camera.spec).detect(camera.render(obs, 5))
    assert abs(est.lane_width_m - 3.5) <= 0.2
    assert set(est.to_trace()) >= {"stop_line", "stop_line_m", "crosswalk", "crosswalk_m"}
