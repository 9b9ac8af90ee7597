from __future__ import annotations

import math

import pytest

from asildrive.control.lateral import LateralConfig, LateralController
from asildrive.control.vehicle import MAX_STEER_ANGLE_RAD, WHEELBASE_M, steer_from_curvature
from asildrive.messages import ControlCommand, LaneGeometry, PerceptionState

DT = 0.05  # s


def state(offset: float = 0.0, curvature: float = 0.0, heading: float = 0.0) -> PerceptionState:
    lane = LaneGeometry(center_offset_m=offset, curvature_1pm=curvature, heading_error_rad=heading)
    return PerceptionState(lane=lane)


P_ONLY = LateralConfig(ki=0.0, kd=0.0)


def test_ego_left_of_centre_steers_right():
    assert LateralController().update(state(offset=0.5), 0.0, DT) > 0.0


def test_ego_right_of_centre_steers_left():
    assert LateralController().update(state(offset=-0.5), 0.0, DT) < 0.0


def test_proportional_steer_by_hand():
    assert LateralController(P_ONLY).update(state(offset=0.5), 0.0, DT) == pytest.approx(0.05)


def test_target_offset_shifts_the_reference():
    ctrl = LateralController(P_ONLY)
    # aiming 0.5 m left while being 0.5 m left: nothing to correct
    assert ctrl.update(state(offset=0.5), 0.5, DT) == pytest.approx(0.0)
    # aiming 1.0 m left while on the centre: ego is right of the target -> steer left
    assert ctrl.update(state(offset=0.0), 1.0, DT) < 0.0


def test_heading_left_steers_right_through_lookahead():
    cfg = P_ONLY
    expected = cfg.kp * cfg.lookahead_m * math.sin(0.1)
    assert LateralController(cfg).update(state(heading=0.1), 0.0, DT) == pytest.approx(expected)


def test_left_bend_feedforward_is_negative():
    kappa = 0.02  # 1/m, 50 m radius left bend
    expected = -math.atan(WHEELBASE_M * kappa) / MAX_STEER_ANGLE_RAD
    assert steer_from_curvature(kappa) == pytest.approx(expected)
    assert expected < 0.0
    steer = LateralController().update(state(curvature=kappa), 0.0, DT)
    assert steer == pytest.approx(expected)
    assert LateralController().update(state(curvature=-kappa), 0.0, DT) == pytest.approx(-expected)


def test_steer_from_curvature_is_bounded_and_nan_safe():
    assert steer_from_curvature(1e9) == -1.0
    assert steer_from_curvature(-1e9) == 1.0
    assert steer_from_curvature(math.nan) == 0.0


def test_steer_is_limited():
    cfg = LateralConfig(kp=1.0, max_steer=0.6)
    assert LateralController(cfg).update(state(offset=1e6), 0.0, DT) == 0.6
    assert LateralController(cfg).update(state(offset=-1e6), 0.0, DT) == -0.6


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_inputs_count_as_zero_error(bad):
    ctrl = LateralController(P_ONLY)
    assert ctrl.update(state(offset=bad), 0.0, DT) == 0.0
    assert ctrl.update(state(heading=bad, curvature=bad), 0.0, DT) == 0.0
    assert ctrl.update(state(offset=0.5), bad, DT) == pytest.approx(0.05)


def test_nan_dt_keeps_previous_output():
    ctrl = LateralController()
    first = ctrl.update(state(offset=0.5), 0.0, DT)
    assert ctrl.update(state(offset=-2.0), 0.0, math.nan) == first


def test_integral_removes_a_steady_offset_bias():
    ctrl = LateralController()
    first = ctrl.update(state(offset=0.3), 0.0, DT)
    for _ in range(100):
        last = ctrl.update(state(offset=0.3), 0.0, DT)
    assert last > first


def test_reset_matches_a_fresh_controller():
    ctrl = LateralController()
    for _ in range(20):
        ctrl.update(state(offset=1.0), 0.0, DT)
    ctrl.reset()
    assert ctrl.update(state(offset=0.2), 0.0, DT) == LateralController().update(
        state(offset=0.2), 0.0, DT
    )


def test_invalid_config_is_rejected():
    with pytest.raises(ValueError):
        LateralConfig(max_steer=1.5)


def _turn_path(radius_m: float):
    """30 m straight east, a 90 deg left turn of ``radius_m``, 40 m straight north."""
    from asildrive.world.geometry import Path

    pts = [(float(x), 0.0) for x in range(-30, 0)]
    a = 0.0
    while a < math.pi / 2:
        pts.append((radius_m * math.sin(a), radius_m * (1.0 - math.cos(a))))
        a += 1.0 / radius_m
    pts += [(radius_m, radius_m + float(d)) for d in range(40)]
    return Path.from_points(pts, 1.0)


def _drive_turn(radius_m: float, speed_mps: float) -> float:
    """The largest distance of the body's centre from the path on the turn, our ego model
    driven by the lateral controller at a constant speed (the perception state as the world
    reports it: the centre's offset, the mean curvature 6 m ahead, the path ahead)."""
    from asildrive.corridor import bumper_frame
    from asildrive.world.ego import EgoVehicle
    from asildrive.world.geometry import wrap_angle

    path, ctl = _turn_path(radius_m), LateralController()
    ego, i, worst = EgoVehicle.at_front(-25.0, 0.0, 0.0, speed_mps), 0, 0.0
    while i < len(path.s) - 3:
        i, offset = path.project(*ego.center, hint=i)
        heading = wrap_angle(ego.yaw - path.heading_list[i])
        curvature = path.mean_curvature(i, min(i + 6, len(path.s) - 1))
        ahead = bumper_frame(path.ahead(i, 40.0), *ego.front, ego.yaw)
        state = PerceptionState(
            lane=LaneGeometry(offset, curvature, heading, 3.5, abs(curvature) > 0.01, 1.0),
            ego_speed_kmh=speed_mps * 3.6,
            path=tuple((x, y) for x, y in ahead if x > 0.0),
        )
        steer = ctl.update(state, 0.0, 0.05)
        ego.step(ControlCommand(throttle=0.0, brake=0.0, steer=steer), 0.05, 1.0)
        ego.speed_mps = speed_mps
        worst = max(worst, abs(offset))
    return worst


@pytest.mark.parametrize(("radius_m", "kmh"), [(8.0, 5.0), (8.0, 15.0), (12.0, 25.0)])
def test_a_tight_turn_is_driven_within_a_third_of_a_metre(radius_m: float, kmh: float) -> None:
    """Town02 route 15 seed 2 and town routes 9 and 15: the ego left a turn's path by 0.5-1.1 m
    and its body touched walkers on the kerb. The feed-forward was the lane's mean curvature 6 m
    ahead of the centre (it steers into a bend early and out of it early: 1.0 m off on this
    turn at any speed); the pursuit point keeps it within 0.35 m."""
    assert _drive_turn(radius_m, kmh / 3.6) < 0.35
