from __future__ import annotations

import math

import pytest

from asildrive.control.longitudinal import LongitudinalConfig, LongitudinalController
from asildrive.messages import (
    Decision,
    DrivingMode,
    OddStatus,
    PerceptionState,
    SafeState,
    Turn,
)

DT = 0.05  # s


def decision(
    target_kmh: float = 30.0, *, stop: bool = False, mode: DrivingMode = DrivingMode.NORMAL
) -> Decision:
    return Decision(
        tick=0,
        timestamp_s=0.0,
        target_speed_kmh=target_kmh,
        steering_offset_m=0.0,
        stop=stop,
        mode=mode,
        turn=Turn.LANE_FOLLOW,
        safe_state=SafeState.NORMAL,
        odd_status=OddStatus.NORMAL,
        decided_by="fusion",
    )


def ego(speed_kmh: float) -> PerceptionState:
    return PerceptionState(ego_speed_kmh=speed_kmh)


def test_below_target_throttles():
    throttle, brake = LongitudinalController().update(ego(20.0), decision(30.0), DT)
    assert throttle > 0.0 and brake == 0.0


def test_above_target_brakes():
    throttle, brake = LongitudinalController().update(ego(40.0), decision(30.0), DT)
    assert throttle == 0.0 and brake > 0.0


def test_speed_error_is_in_mps_by_hand():
    cfg = LongitudinalConfig(kp=0.5, ki=0.0)
    throttle, _ = LongitudinalController(cfg).update(ego(26.4), decision(30.0), DT)
    assert throttle == pytest.approx(0.5 * 1.0)  # 3.6 km/h = 1 m/s


def test_pedals_respect_limits():
    cfg = LongitudinalConfig()
    assert LongitudinalController(cfg).update(ego(0.0), decision(120.0), DT)[0] == cfg.max_throttle
    assert LongitudinalController(cfg).update(ego(120.0), decision(10.0), DT)[1] == cfg.max_brake


def test_hysteresis_prevents_chatter():
    ctrl = LongitudinalController(LongitudinalConfig(kp=1.0, ki=0.0))
    assert ctrl.update(ego(31.0), decision(30.0), DT)[1] > 0.0  # braking
    # a small positive demand (0.02 < hysteresis 0.05) coasts instead of throttling
    assert ctrl.update(ego(29.928), decision(30.0), DT) == (0.0, 0.0)
    # a clear demand switches to throttle
    throttle, brake = ctrl.update(ego(29.0), decision(30.0), DT)
    assert throttle > 0.0 and brake == 0.0
    # and a small negative demand now coasts instead of braking
    assert ctrl.update(ego(30.072), decision(30.0), DT) == (0.0, 0.0)


def test_controlled_stop_brakes_and_ramps_to_full_when_slow():
    ctrl = LongitudinalController()
    fast = ctrl.update(ego(50.0), decision(30.0, stop=True), DT)
    assert fast == (0.0, 0.5)
    slow = ctrl.update(ego(5.0), decision(30.0, stop=True), DT)
    assert slow[0] == 0.0 and 0.5 < slow[1] < 1.0
    assert ctrl.update(ego(0.0), decision(30.0, stop=True), DT) == (0.0, 1.0)


def test_zero_target_at_standstill_holds_the_brake():
    assert LongitudinalController().update(ego(0.0), decision(0.0), DT) == (0.0, 1.0)


@pytest.mark.parametrize("stop", [True, False])
def test_emergency_brakes_fully(stop):
    ctrl = LongitudinalController()
    result = ctrl.update(ego(50.0), decision(50.0, stop=stop, mode=DrivingMode.EMERGENCY), DT)
    assert result == (0.0, 1.0)


def test_stop_resets_the_integrator():
    ctrl = LongitudinalController()
    for _ in range(50):
        ctrl.update(ego(48.0), decision(50.0), DT)
    assert ctrl.pid.i > 0.0
    ctrl.update(ego(0.0), decision(50.0, stop=True), DT)
    assert ctrl.pid.i == 0.0


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_ego_speed_gives_no_throttle(bad):
    cfg = LongitudinalConfig()
    assert LongitudinalController(cfg).update(ego(bad), decision(30.0), DT) == (
        0.0,
        cfg.blind_brake,
    )
    throttle, brake = LongitudinalController(cfg).update(ego(bad), decision(30.0, stop=True), DT)
    assert throttle == 0.0 and brake >= cfg.stop_brake


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_target_means_stop(bad):
    throttle, brake = LongitudinalController().update(ego(30.0), decision(bad), DT)
    assert throttle == 0.0 and brake >= 0.5


def test_reset_matches_a_fresh_controller():
    ctrl = LongitudinalController()
    for _ in range(30):
        ctrl.update(ego(10.0), decision(50.0), DT)
    ctrl.reset()
    fresh = LongitudinalController()
    assert ctrl.update(ego(29.0), decision(30.0), DT) == fresh.update(ego(29.0), decision(30.0), DT)


def test_invalid_config_is_rejected():
    with pytest.raises(ValueError):
        LongitudinalConfig(max_throttle=1.2)
    with pytest.raises(ValueError):
        LongitudinalConfig(standstill_kmh=20.0, slow_speed_kmh=10.0)
