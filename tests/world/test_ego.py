"""The ego's kinematic bicycle: actuator limits, braking distances, steering sign, friction."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from asildrive.messages import ControlCommand
from asildrive.numeric import GRAVITY_MPS2
from asildrive.world.ego import EgoParams, EgoVehicle

DT = 0.05  # [s] the world's tick
P = EgoParams()


def _drive(ego: EgoVehicle, command: ControlCommand, ticks: int, friction: float = 0.9) -> None:
    for _ in range(ticks):
        ego.step(command, DT, friction)


def _stopping_distance(v0: float, friction: float) -> tuple[float, int]:
    ego = EgoVehicle(0.0, 0.0, 0.0, v0)
    ticks = 0
    while ego.speed_mps > 0.0 and ticks < 2000:
        ego.step(ControlCommand(brake=1.0), DT, friction)
        ticks += 1
    assert ego.y == 0.0 and ego.yaw == 0.0  # straight braking stays straight
    assert ego.x == pytest.approx(ego.distance_m)
    return ego.distance_m, ticks


# --- longitudinal -------------------------------------------------------------------------


def test_first_tick_of_full_throttle_is_lagged() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0)
    ego.step(ControlCommand(throttle=1.0), DT, 0.9)
    alpha = DT / (P.pedal_time_constant_s + DT)  # 0.25
    assert ego.throttle == pytest.approx(alpha)
    assert ego.accel_mps2 == pytest.approx(alpha * P.max_accel_mps2)  # 0.875 m/s^2
    assert ego.speed_mps == pytest.approx(alpha * P.max_accel_mps2 * DT)


def test_full_throttle_accelerates_monotonically_and_is_capped() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0)
    speeds = []
    for _ in range(1200):  # 60 s
        ego.step(ControlCommand(throttle=1.0), DT, 0.9)
        speeds.append(ego.speed_mps)
    assert all(b >= a for a, b in itertools.pairwise(speeds))
    assert speeds[40] > 5.0  # ~3.3 m/s^2 after the pedal lag: ~6 m/s after 2 s
    assert max(speeds) == pytest.approx(P.max_speed_mps)
    assert max(speeds) <= P.max_speed_mps
    assert ego.y == 0.0


def test_low_friction_limits_traction() -> None:
    fast, slow = EgoVehicle(0.0, 0.0, 0.0), EgoVehicle(0.0, 0.0, 0.0)
    _drive(fast, ControlCommand(throttle=1.0), 40, friction=0.9)
    _drive(slow, ControlCommand(throttle=1.0), 40, friction=0.2)
    assert slow.speed_mps < fast.speed_mps
    assert slow.accel_mps2 <= 0.2 * GRAVITY_MPS2 + 1e-9


def test_brake_at_standstill_does_not_reverse() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0)
    _drive(ego, ControlCommand(brake=1.0), 20)
    assert ego.speed_mps == 0.0
    assert ego.x == 0.0
    assert ego.distance_m == 0.0


@pytest.mark.parametrize("friction", [0.9, 0.6])
def test_braking_distance_from_10_mps(friction: float) -> None:
    """Ideal ``v^2 / (2 mu g eta)`` plus the pedal lag.

    The first-order brake lag (tau = 0.15 s) and the one-tick discretisation add at most
    ``v0 * (tau + dt)`` = 2 m at 10 m/s; drag only shortens the distance. So the distance must
    lie in ``[ideal, ideal + v0 (tau + dt)]``.
    """
    v0 = 10.0
    ideal = v0**2 / (2.0 * friction * GRAVITY_MPS2 * P.brake_efficiency)
    distance, ticks = _stopping_distance(v0, friction)
    assert ideal <= distance <= ideal + v0 * (P.pedal_time_constant_s + DT)
    ideal_time = v0 / (friction * GRAVITY_MPS2 * P.brake_efficiency)
    assert ideal_time <= ticks * DT <= ideal_time + 0.5


def test_wet_road_needs_a_longer_braking_distance() -> None:
    dry, _ = _stopping_distance(10.0, 0.9)
    wet, _ = _stopping_distance(10.0, 0.6)
    assert wet > dry + 3.0  # ideal distances 7.08 m and 10.62 m
    assert dry == pytest.approx(7.08 + 1.2, abs=0.5)


def test_drag_slows_a_coasting_car() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 10.0)
    ego.step(ControlCommand(), DT, 0.9)
    assert ego.accel_mps2 == pytest.approx(-P.drag_per_mps * 10.0)
    assert ego.speed_mps == pytest.approx(10.0 - 0.2 * DT)


# --- lateral ------------------------------------------------------------------------------


def test_positive_steer_turns_right() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 5.0)  # heading east
    _drive(ego, ControlCommand(steer=0.5), 20)
    assert ego.yaw < -0.1
    assert ego.y < -0.5
    assert ego.x > 0.0


def test_negative_steer_turns_left() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 5.0)
    _drive(ego, ControlCommand(steer=-0.5), 20)
    assert ego.yaw > 0.1
    assert ego.y > 0.5


def test_positive_steer_turns_right_when_heading_north() -> None:
    ego = EgoVehicle(0.0, 0.0, math.pi / 2.0, 5.0)
    _drive(ego, ControlCommand(steer=0.5), 20)
    assert ego.yaw < math.pi / 2.0 - 0.1
    assert ego.x > 0.5  # right of north is east


def test_zero_steer_drives_straight() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 8.0)
    _drive(ego, ControlCommand(), 40)
    assert ego.y == 0.0 and ego.yaw == 0.0
    assert ego.x == pytest.approx(ego.distance_m)


def test_one_tick_of_steering_hand_computed() -> None:
    """From straight at 2 m/s (below the friction limit), one tick of full right lock."""
    ego = EgoVehicle(0.0, 0.0, 0.0, 2.0)
    ego.step(ControlCommand(steer=1.0), DT, 0.9)
    steer = P.max_steer_rate_per_s * DT  # 0.125: rate limited
    assert ego.steer == pytest.approx(steer)
    curvature = math.tan(-steer * P.max_steer_angle_rad) / P.wheelbase_m  # -0.0535 1/m
    v1 = 2.0 - P.drag_per_mps * 2.0 * DT
    v = 0.5 * (2.0 + v1)
    assert ego.yaw == pytest.approx(v * curvature * DT)
    assert ego.yaw == pytest.approx(-0.00535, abs=1e-4)


@given(st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=40))
@settings(max_examples=50, deadline=None)
def test_steer_rate_limit(targets: list[float]) -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 5.0)
    limit = P.max_steer_rate_per_s * DT
    for target in targets:
        before = ego.steer
        ego.step(ControlCommand(steer=target), DT, 0.9)
        assert abs(ego.steer - before) <= limit + 1e-12
        assert -1.0 <= ego.steer <= 1.0
        wanted = max(-1.0, min(1.0, target))
        if abs(wanted - before) <= limit:
            assert ego.steer == pytest.approx(wanted)  # reached within the tick


def test_full_lock_takes_eight_ticks() -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 5.0)
    steers = []
    for _ in range(10):
        ego.step(ControlCommand(steer=1.0), DT, 0.9)
        steers.append(ego.steer)
    assert steers[0] == pytest.approx(0.125)
    assert steers[6] < 1.0
    assert steers[7] == pytest.approx(1.0)  # 0.4 s to full lock
    assert steers[9] == pytest.approx(1.0)


@pytest.mark.parametrize("friction", [0.9, 0.6])
def test_lateral_acceleration_stays_within_the_friction_circle(friction: float) -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, 15.0)
    lateral = []
    for _ in range(40):
        yaw0, v0 = ego.yaw, ego.speed_mps
        ego.step(ControlCommand(steer=1.0), DT, friction)
        dyaw = (ego.yaw - yaw0 + math.pi) % (2.0 * math.pi) - math.pi
        v = 0.5 * (v0 + ego.speed_mps)
        lateral.append(abs(dyaw / DT) * v)
    limit = friction * GRAVITY_MPS2
    assert max(lateral) <= limit * (1.0 + 1e-9)
    assert lateral[-1] == pytest.approx(limit, rel=0.01)  # the cap binds at full lock
    # without the cap, full lock at 15 m/s would mean ~215 m/s^2
    kinematic = 15.0**2 * math.tan(P.max_steer_angle_rad) / P.wheelbase_m
    assert kinematic > 10.0 * limit


def test_yaw_stays_wrapped() -> None:
    ego = EgoVehicle(0.0, 0.0, 3.0, 10.0)
    for _ in range(400):
        ego.step(ControlCommand(steer=-1.0, throttle=0.3), DT, 0.9)
        assert -math.pi <= ego.yaw < math.pi


# --- non-finite inputs --------------------------------------------------------------------

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True)


@given(
    st.lists(st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT), min_size=1, max_size=30),
    st.floats(0.0, 25.0),
)
@settings(max_examples=80, deadline=None)
def test_non_finite_commands_keep_the_state_finite(
    commands: list[tuple[float, float, float, float]], v0: float
) -> None:
    ego = EgoVehicle(0.0, 0.0, 0.0, v0)
    for throttle, brake, steer, friction in commands:
        ego.step(ControlCommand(throttle=throttle, brake=brake, steer=steer), DT, friction)
        state = (ego.x, ego.y, ego.yaw, ego.speed_mps, ego.steer, ego.throttle, ego.brake)
        assert all(math.isfinite(v) for v in (*state, ego.accel_mps2, ego.distance_m))
        assert 0.0 <= ego.speed_mps <= P.max_speed_mps
        assert -1.0 <= ego.steer <= 1.0
        assert 0.0 <= ego.throttle <= 1.0
        assert 0.0 <= ego.brake <= 1.0


def test_nan_brake_brakes_and_nan_throttle_does_not_drive() -> None:
    nan = float("nan")
    reference = EgoVehicle(0.0, 0.0, 0.0, 10.0)
    ego = EgoVehicle(0.0, 0.0, 0.0, 10.0)
    _drive(reference, ControlCommand(throttle=0.0, brake=1.0), 10)
    _drive(ego, ControlCommand(throttle=nan, brake=nan, steer=nan), 10)
    assert ego.speed_mps == pytest.approx(reference.speed_mps)
    assert ego.x == pytest.approx(reference.x)
    assert ego.steer == 0.0


def test_nan_friction_is_treated_as_half() -> None:
    a, b = EgoVehicle(0.0, 0.0, 0.0, 10.0), EgoVehicle(0.0, 0.0, 0.0, 10.0)
    _drive(a, ControlCommand(brake=1.0, steer=1.0), 10, friction=float("nan"))
    _drive(b, ControlCommand(brake=1.0, steer=1.0), 10, friction=0.5)
    assert (a.x, a.y, a.yaw, a.speed_mps) == pytest.approx((b.x, b.y, b.yaw, b.speed_mps))


# --- reference points ---------------------------------------------------------------------


@pytest.mark.parametrize("yaw", [0.0, 0.7, math.pi / 2.0, -2.5])
def test_at_front_front_and_center_are_consistent(yaw: float) -> None:
    ego = EgoVehicle.at_front(10.0, 5.0, yaw, 8.0)
    assert ego.speed_mps == 8.0
    assert ego.front == (pytest.approx(10.0), pytest.approx(5.0))
    c, s = math.cos(yaw), math.sin(yaw)
    rear_axle_to_front = P.length_m - P.rear_overhang_m  # 3.8 m
    assert (ego.x, ego.y) == (
        pytest.approx(10.0 - rear_axle_to_front * c),
        pytest.approx(5.0 - rear_axle_to_front * s),
    )
    cx, cy = ego.center
    assert (cx, cy) == (
        pytest.approx(10.0 - P.length_m / 2.0 * c),
        pytest.approx(5.0 - P.length_m / 2.0 * s),
    )
    assert math.hypot(cx - ego.x, cy - ego.y) == pytest.approx(P.length_m / 2 - P.rear_overhang_m)


def test_at_front_with_custom_params() -> None:
    params = EgoParams(length_m=5.0, rear_overhang_m=1.0)
    ego = EgoVehicle.at_front(0.0, 0.0, 0.0, 0.0, params)
    assert ego.params is params
    assert (ego.x, ego.y) == (pytest.approx(-4.0), pytest.approx(0.0))
    assert ego.center == (pytest.approx(-2.5), pytest.approx(0.0))


def test_front_moves_with_the_car() -> None:
    ego = EgoVehicle.at_front(0.0, 0.0, 0.0, 10.0)
    _drive(ego, ControlCommand(throttle=0.2), 20)
    fx, fy = ego.front
    assert fx == pytest.approx(ego.distance_m)
    assert fy == 0.0
