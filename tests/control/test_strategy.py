from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from asildrive.control import (
    STRATEGIES,
    BaseStrategy,
    ControlStrategy,
    UnknownStrategyError,
    make_strategy,
    safety_clamp,
)
from asildrive.messages import (
    Decision,
    DrivingMode,
    LaneGeometry,
    OddStatus,
    PerceptionState,
    SafeState,
    Turn,
)

DT = 0.05  # s


def decision(
    target_kmh: float = 30.0,
    offset_m: float = 0.0,
    *,
    stop: bool = False,
    mode: DrivingMode = DrivingMode.NORMAL,
) -> Decision:
    return Decision(
        tick=0,
        timestamp_s=0.0,
        target_speed_kmh=target_kmh,
        steering_offset_m=offset_m,
        stop=stop,
        mode=mode,
        turn=Turn.LANE_FOLLOW,
        safe_state=SafeState.NORMAL,
        odd_status=OddStatus.NORMAL,
        decided_by="fusion",
    )


def perception(speed: float = 20.0, offset: float = 0.0, curvature: float = 0.0, heading=0.0):
    lane = LaneGeometry(center_offset_m=offset, curvature_1pm=curvature, heading_error_rad=heading)
    return PerceptionState(ego_speed_kmh=speed, lane=lane)


def test_registry_and_factory():
    assert set(STRATEGIES) == {"base", "curve", "speed", "hybrid"}
    strategy = make_strategy("base")
    assert isinstance(strategy, BaseStrategy)
    assert isinstance(strategy, ControlStrategy)
    assert strategy.name == "base"
    assert make_strategy("base") is not strategy  # a fresh instance each time


def test_unknown_strategy_lists_the_choices():
    with pytest.raises(UnknownStrategyError) as info:
        make_strategy("foo")
    assert isinstance(info.value, ValueError)
    assert str(info.value) == "unknown strategy 'foo' (choose from: base, curve, speed, hybrid)"
    assert "\n" not in str(info.value)


def test_base_strategy_combines_steer_and_speed():
    cmd = BaseStrategy().control(decision(30.0), perception(speed=20.0, offset=0.5), DT)
    assert cmd.steer > 0.0 and cmd.throttle > 0.0 and cmd.brake == 0.0
    assert cmd.source == "base"
    assert cmd.is_valid()


def test_base_strategy_follows_the_decision_offset():
    cmd = BaseStrategy().control(decision(30.0, offset_m=1.0), perception(offset=0.0), DT)
    assert cmd.steer < 0.0  # target 1 m to the left -> steer left


def test_stop_still_steers():
    cmd = BaseStrategy().control(decision(stop=True), perception(speed=40.0, offset=-0.5), DT)
    assert cmd.throttle == 0.0 and cmd.brake >= 0.5 and cmd.steer < 0.0


def test_reset_matches_a_fresh_strategy():
    strategy = BaseStrategy()
    for _ in range(40):
        strategy.control(decision(50.0), perception(speed=10.0, offset=0.8), DT)
    strategy.reset()
    args = (decision(30.0), perception(speed=25.0, offset=0.2), DT)
    assert strategy.control(*args) == BaseStrategy().control(*args)


any_float = st.floats(allow_nan=True, allow_infinity=True)
tick = st.tuples(
    any_float,  # ego_speed_kmh
    any_float,  # center_offset_m
    any_float,  # curvature_1pm
    any_float,  # heading_error_rad
    any_float,  # target_speed_kmh
    any_float,  # steering_offset_m
    st.booleans(),  # stop
    st.sampled_from(DrivingMode),
    st.one_of(st.just(DT), any_float),  # dt
)


@settings(max_examples=300, deadline=None)
@given(st.lists(tick, min_size=1, max_size=8))
def test_base_strategy_and_clamp_always_give_a_valid_command(ticks):
    strategy = BaseStrategy()
    for speed, offset, kappa, heading, target, steer_offset, stop, mode, dt in ticks:
        state = perception(speed, offset, kappa, heading)
        dec = decision(target, steer_offset, stop=stop, mode=mode)
        raw = strategy.control(dec, state, dt)
        assert raw.is_valid()
        cmd = safety_clamp(raw, dec)
        assert cmd.is_valid()
        assert not (cmd.throttle > 0.0 and cmd.brake > 0.0)
        if stop or mode is DrivingMode.EMERGENCY:
            assert cmd.throttle == 0.0 and cmd.brake >= 0.5
        if mode is DrivingMode.EMERGENCY:
            assert cmd.brake == 1.0
        assert all(math.isfinite(v) for v in (strategy.lateral.pid.i, strategy.longitudinal.pid.i))
