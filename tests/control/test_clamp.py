from __future__ import annotations

import math

import pytest

from asildrive.control.clamp import EMERGENCY_BRAKE, MIN_STOP_BRAKE, safety_clamp
from asildrive.messages import ControlCommand, Decision, DrivingMode, OddStatus, SafeState, Turn


def decision(*, stop: bool = False, mode: DrivingMode = DrivingMode.NORMAL) -> Decision:
    return Decision(
        tick=1,
        timestamp_s=0.05,
        target_speed_kmh=30.0,
        steering_offset_m=0.0,
        stop=stop,
        mode=mode,
        turn=Turn.LANE_FOLLOW,
        safe_state=SafeState.NORMAL,
        odd_status=OddStatus.NORMAL,
        decided_by="fusion",
    )


GO = decision()


def test_valid_command_passes_unchanged():
    cmd = ControlCommand(throttle=0.4, brake=0.0, steer=-0.2, source="base", notes=("x",))
    assert safety_clamp(cmd, GO) is cmd


def test_nan_steer_becomes_zero_with_a_note():
    out = safety_clamp(ControlCommand(throttle=0.3, steer=math.nan), GO)
    assert out.steer == 0.0 and out.throttle == 0.3
    assert out.notes == ("clamp: steer nan -> 0",)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_throttle_and_brake_are_replaced_conservatively(bad):
    out = safety_clamp(ControlCommand(throttle=bad, brake=bad, steer=bad), GO)
    assert (out.throttle, out.brake, out.steer) == (0.0, 1.0, 0.0)
    assert out.is_valid()
    assert len(out.notes) == 3


def test_out_of_range_values_are_clipped():
    out = safety_clamp(ControlCommand(throttle=1.5, brake=0.0, steer=-3.0), GO)
    assert (out.throttle, out.brake, out.steer) == (1.0, 0.0, -1.0)
    assert out.notes == ("clamp: throttle 1.5 -> 1", "clamp: steer -3 -> -1")
    out = safety_clamp(ControlCommand(throttle=-0.2, brake=2.0, steer=1.01), GO)
    assert (out.throttle, out.brake, out.steer) == (0.0, 1.0, 1.0)


def test_brake_wins_over_throttle():
    out = safety_clamp(ControlCommand(throttle=0.6, brake=0.2), GO)
    assert (out.throttle, out.brake) == (0.0, 0.2)
    assert len(out.notes) == 1 and "throttle" in out.notes[0]


def test_stop_forces_no_throttle_and_a_brake_floor():
    out = safety_clamp(ControlCommand(throttle=0.5, brake=0.0), decision(stop=True))
    assert out.throttle == 0.0 and out.brake == MIN_STOP_BRAKE
    assert out.notes


def test_stop_keeps_a_stronger_brake():
    cmd = ControlCommand(throttle=0.0, brake=0.9)
    assert safety_clamp(cmd, decision(stop=True)) is cmd


@pytest.mark.parametrize("stop", [True, False])
def test_emergency_forces_full_brake(stop):
    cmd = ControlCommand(throttle=0.0, brake=0.5, steer=0.1)
    out = safety_clamp(cmd, decision(stop=stop, mode=DrivingMode.EMERGENCY))
    assert out.brake == EMERGENCY_BRAKE == 1.0 and out.throttle == 0.0
    assert out.steer == 0.1


def test_notes_and_source_are_kept():
    cmd = ControlCommand(steer=math.inf, source="ppo", notes=("earlier",))
    out = safety_clamp(cmd, GO)
    assert out.source == "ppo"
    assert out.notes == ("earlier", "clamp: steer inf -> 0")


def test_non_numeric_values_are_replaced():
    cmd = ControlCommand(throttle=None, brake="x", steer=0.0)  # type: ignore[arg-type]
    out = safety_clamp(cmd, GO)
    assert (out.throttle, out.brake, out.steer) == (0.0, 1.0, 0.0)


def test_no_throttle_far_over_the_target() -> None:
    cmd = ControlCommand(throttle=0.8)
    over = safety_clamp(cmd, GO, ego_speed_kmh=GO.target_speed_kmh + 10.0)
    assert over.throttle == 0.0 and "over the target" in over.notes[-1]
    assert safety_clamp(cmd, GO, ego_speed_kmh=GO.target_speed_kmh + 4.0) is cmd
    assert safety_clamp(cmd, GO, ego_speed_kmh=math.nan) is cmd  # unknown: control's to judge
    assert safety_clamp(cmd, GO) is cmd
