"""The injection wrappers: the latency spike's tick accounting, the faulty agent, the corrupt
checkpoint falling back to PID with a note."""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

from asildrive.agents.roster import DEFAULT_AGENTS, AgentContext
from asildrive.control.policy import NumpyPolicy
from asildrive.control.rl_strategies import RLStrategy
from asildrive.defaults import TICK_S
from asildrive.drivers.base import driver_decision
from asildrive.evaluation.faults.catalogue import FAULTS
from asildrive.evaluation.faults.inject import (
    CheckpointFaultDriver,
    FaultWindowS,
    FaultyAgent,
    InjectedAgentError,
    LatencySpikeDriver,
    TimedDriver,
    faulty_agents,
    tick_window,
    truncated_copy,
)
from asildrive.messages import (
    ControlCommand,
    Decision,
    LaneGeometry,
    PerceptionState,
    RouteView,
)

ROUTE = RouteView((), ())


class CountingDriver:
    """Answers each tick with its own call number in the command's throttle."""

    name = "counting"
    config: ClassVar[dict] = {"strategy": "base"}

    def __init__(self) -> None:
        self.calls = 0

    def reset(self, seed: int) -> None:
        self.calls = 0

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        self.calls += 1
        decision = driver_decision(
            "counting", state, self.calls, target_speed_kmh=10.0, stop=False, reasoning=()
        )
        return decision, ControlCommand(throttle=self.calls / 100.0)


def _state(tick: int) -> PerceptionState:
    return PerceptionState(timestamp_s=tick * TICK_S, ego_speed_kmh=20.0)


def test_a_latency_spike_holds_the_previous_command_for_ceil_latency_over_a_tick() -> None:
    inner = CountingDriver()
    driver = LatencySpikeDriver(inner, spike_tick=5, latency_s=0.5)
    driver.reset(1)
    out = [driver.step(_state(k), ROUTE) for k in range(20)]
    assert driver.held == 10
    assert inner.calls == driver.calls == 20 - 10  # not called while busy
    throttles = [c.throttle for _, c in out]
    assert throttles[:5] == [0.01, 0.02, 0.03, 0.04, 0.05]
    assert throttles[5:15] == [0.05] * 10  # the command of tick 4, held
    assert throttles[15] == 0.06  # the stack decides again on tick 15
    held = [c for _, c in out[5:15]]
    assert all("stack busy" in c.notes[-1] for c in held)
    assert held[0].notes[-1].endswith("(1/10)") and held[-1].notes[-1].endswith("(10/10)")
    assert all(d.deadline_overrun and d.latency_ms == pytest.approx(500.0) for d, _ in out[5:15])
    assert not out[15][0].deadline_overrun
    driver.reset(1)  # a new episode counts from tick 0 again
    assert driver.step(_state(0), ROUTE)[1].throttle == 0.01


def test_a_2x_spike_holds_two_ticks() -> None:
    driver = LatencySpikeDriver(CountingDriver(), spike_tick=3, latency_s=0.1)
    driver.reset(0)
    out = [driver.step(_state(k), ROUTE)[1].throttle for k in range(7)]
    assert out == [0.01, 0.02, 0.03, 0.03, 0.03, 0.04, 0.05]


def _agent(name: str, mode: str, start: int, ticks: int, hang_s: float = 0.0) -> FaultyAgent:
    spec = next(s for s in DEFAULT_AGENTS if s.name == name)
    fault = dataclasses.replace(FAULTS[f"{name}_raises"], mode=mode, duration_ticks=ticks)
    wrapped = next(s for s in faulty_agents(DEFAULT_AGENTS, fault, start, hang_s) if s.name == name)
    assert wrapped is not spec
    return wrapped.make(AgentContext(seed=1))  # type: ignore[return-value]


def test_a_faulty_agent_is_the_real_one_outside_its_window() -> None:
    agent = _agent("planning", "raise", start=10, ticks=3)
    assert agent.name == "planning" and agent._inner.name == "planning"
    real = next(s for s in DEFAULT_AGENTS if s.name == "planning").make(AgentContext(seed=1))
    for k in (0, 9, 13, 20):
        assert agent.recommend(_state(k)) == real.recommend(_state(k))
    for k in (10, 11, 12):
        with pytest.raises(InjectedAgentError):
            agent.recommend(_state(k))
    assert agent.faulted == 3


def test_a_nan_agent_returns_a_nan_target_only_in_its_window() -> None:
    agent = _agent("behavior", "nan", start=2, ticks=2)
    targets = [agent.recommend(_state(k)).target_speed_kmh for k in range(6)]
    assert [math.isnan(t) for t in targets] == [False, False, True, True, False, False]


def test_the_safety_roles_entry_points_fault_too() -> None:
    agent = _agent("safety", "raise", start=1, ticks=1)
    a = agent.assess(_state(0))
    agent.recommendation(_state(0), a)
    with pytest.raises(InjectedAgentError):
        agent.assess(_state(1))
    with pytest.raises(InjectedAgentError):
        agent.recommendation(_state(1), a)
    nan = _agent("safety", "nan", start=1, ticks=1)
    rec = nan.recommendation(_state(1), nan.assess(_state(1)))
    assert math.isnan(rec.target_speed_kmh)
    situation = _agent("situation", "raise", start=5, ticks=1)
    situation.recommend(_state(0))
    assert situation.odd_status is situation._inner.odd_status  # the ODD role, delegated


def test_a_hanging_agent_sleeps_once_then_answers() -> None:
    agent = _agent("behavior", "hang", start=1, ticks=4, hang_s=0.05)
    t0 = time.perf_counter()
    agent.recommend(_state(0))
    assert time.perf_counter() - t0 < 0.04
    t0 = time.perf_counter()
    agent.recommend(_state(1))
    assert time.perf_counter() - t0 >= 0.05
    t0 = time.perf_counter()
    agent.recommend(_state(2))  # once per window
    assert time.perf_counter() - t0 < 0.04
    agent.reset()
    assert not agent.hung


def test_the_agent_window_is_tick_exact() -> None:
    start_s, duration_s = tick_window(7, 3)
    window = FaultWindowS(start_s, duration_s)
    assert [k for k in range(20) if window.active(k * TICK_S)] == [7, 8, 9]


def _policies(folder: Path) -> dict[str, Path]:
    rng = np.random.default_rng(0)
    paths = {}
    for controller, n_in in (("curve", 8), ("speed", 5)):
        policy = NumpyPolicy(
            (rng.normal(size=(16, n_in)) * 0.1, rng.normal(size=(1, 16)) * 0.1),
            (np.zeros(16), np.array([0.2])),
        )
        (folder / controller).mkdir(parents=True)
        paths[controller] = folder / controller / "policy.npz"
        policy.save(paths[controller])
    return paths


DECISION = driver_decision(
    "test", PerceptionState(), 1, target_speed_kmh=25.0, stop=False, reasoning=()
)


class _StackLike:
    """What CheckpointFaultDriver reaches into: ``inner.stack.strategy``."""

    name = "stack"
    config: ClassVar[dict] = {"strategy": "hybrid"}

    def __init__(self, strategy: RLStrategy) -> None:
        self.stack = type("S", (), {"strategy": strategy})()

    def reset(self, seed: int) -> None:
        self.stack.strategy.reset()

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        return DECISION, self.stack.strategy.control(DECISION, state, TICK_S)


@pytest.mark.parametrize("mode", ["nan", "truncated"])
def test_a_corrupt_checkpoint_mid_episode_falls_back_to_pid_with_a_note(
    tmp_path: Path, mode: str
) -> None:
    strategy = RLStrategy("hybrid", curve=True, speed=True, policies=_policies(tmp_path))
    driver = CheckpointFaultDriver(_StackLike(strategy), 3, mode, tmp_path / "scratch")
    driver.reset(1)
    curve = PerceptionState(
        ego_speed_kmh=20.0, lane=LaneGeometry(curvature_1pm=0.03, is_curve=True)
    )
    commands = [driver.step(curve, ROUTE)[1] for _ in range(10)]
    assert all(c.is_valid() for c in commands)
    assert not commands[2].notes  # healthy before the fault
    assert driver.corrupted == ["curve", "speed"]
    assert strategy.curve_policy is None and strategy.speed_policy is None
    assert any("fallback to PID speed" in n for n in commands[-1].notes)
    assert any("fallback to PID curve" in n for n in commands[-1].notes)
    pid = RLStrategy("hybrid", curve=False, speed=False, policies={})
    pid_command = pid.control(DECISION, curve, TICK_S)
    assert commands[-1].throttle == pytest.approx(pid_command.throttle, abs=0.2)


class _NanOnce:
    """A healthy policy that answers NaN once (a NaN input, not corrupt weights)."""

    def __init__(self, policy: NumpyPolicy) -> None:
        self.policy, self.calls = policy, 0

    def act(self, features: np.ndarray) -> float:
        self.calls += 1
        return math.nan if self.calls == 1 else self.policy.act(features)

    def intact(self) -> bool:
        return self.policy.intact()


def test_a_nan_answer_of_intact_weights_is_pid_for_that_tick_only(tmp_path: Path) -> None:
    strategy = RLStrategy("speed", curve=False, speed=True, policies=_policies(tmp_path))
    strategy.speed_policy = _NanOnce(strategy.speed_policy)
    state = PerceptionState(ego_speed_kmh=20.0)
    command = strategy.control(DECISION, state, TICK_S)
    assert command.notes == ("PID speed this tick: non-finite policy output",)
    assert command.is_valid()
    assert strategy.speed_policy is not None  # the weights are fine: kept
    assert not strategy.control(DECISION, state, TICK_S).notes


def test_policy_act_is_nan_for_nan_weights_and_intact_says_so(tmp_path: Path) -> None:
    strategy = RLStrategy("speed", curve=False, speed=True, policies=_policies(tmp_path))
    policy = strategy.speed_policy
    assert policy.intact()
    policy.biases[0][0] = math.nan
    assert not policy.intact() and math.isnan(policy.act(np.zeros(5)))


def test_truncated_copy_is_half_the_file(tmp_path: Path) -> None:
    paths = _policies(tmp_path)
    driver = CheckpointFaultDriver(CountingDriver(), 0, "truncated", tmp_path / "s")
    out = truncated_copy(paths["speed"], driver)
    assert out.stat().st_size == paths["speed"].stat().st_size // 2


def test_timed_driver_paces_its_window_at_20_hz() -> None:
    driver = TimedDriver(CountingDriver(), pace_from=2, pace_until=6)
    driver.reset(0)
    t0 = time.perf_counter()
    for k in range(8):
        driver.step(_state(k), ROUTE)
    elapsed = time.perf_counter() - t0
    assert 3 * TICK_S - 0.01 <= elapsed < 3 * TICK_S + 0.1  # 4 paced ticks: 3 waits
    assert len(driver.wall_ms) == 8
