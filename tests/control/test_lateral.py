from __future__ import annotations

import math

import pytest

from asildrive.control.lateral import LateralConfig, LateralController
from asildrive.control.vehicle import MAX_STEER_ANGLE_RAD, WHEELBASE_M, steer_from_curvature
from asildrive.messages import LaneGeometry, PerceptionState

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
