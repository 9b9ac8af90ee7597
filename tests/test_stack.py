"""The whole decision stack: finite, in-range commands for any input; identical replays."""

from __future__ import annotations

import dataclasses
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from asildrive.bench.states import random_states
from asildrive.messages import TIMING_FIELDS, Decision, PerceptionState, to_jsonable
from asildrive.stack import DecisionStack

# one stack per module: agents keep memory across examples, which is part of what is tested
STACK = DecisionStack()


def _finite_decision(d: Decision) -> bool:
    return all(math.isfinite(v) for v in (d.target_speed_kmh, d.steering_offset_m)) and (
        d.target_speed_kmh >= 0.0
    )


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.from_type(PerceptionState))
def test_commands_finite_and_in_range_for_any_state(state: PerceptionState) -> None:
    decision, command = STACK.step(state)
    assert command.is_valid(), command
    assert _finite_decision(decision), decision
    assert all(math.isfinite(w.weight) and w.weight >= 0 for w in decision.weights)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.from_type(PerceptionState), min_size=2, max_size=8))
def test_sequences_of_hostile_states_stay_valid(states: list[PerceptionState]) -> None:
    stack = DecisionStack()
    for state in states:
        decision, command = stack.step(state)
        assert command.is_valid() and _finite_decision(decision)


def _untimed(decision: Decision) -> dict:
    data = to_jsonable(decision)
    return {k: v for k, v in data.items() if k not in TIMING_FIELDS}


def _replay(states: list[PerceptionState], seed: int) -> list[tuple[dict, dict]]:
    stack = DecisionStack(seed=seed)
    out = []
    for state in states:
        decision, command = stack.step(state)
        out.append((_untimed(decision), to_jsonable(command)))
    return out


def test_identical_inputs_give_identical_decisions() -> None:
    states = random_states(400, seed=7)
    first, second = _replay(states, seed=3), _replay(states, seed=3)
    assert first == second
    assert len({str(d["triggered_rules"]) for d, _ in first}) > 5  # the states are varied


def test_reset_replays_the_episode() -> None:
    states = random_states(120, seed=11)
    stack = DecisionStack(seed=5)
    first = [_untimed(stack.step(s)[0]) for s in states]
    stack.reset()
    assert [_untimed(stack.step(s)[0]) for s in states] == first


def test_stop_decision_brakes() -> None:
    stack = DecisionStack()
    state = PerceptionState(ego_speed_kmh=30.0, front_distance_m=3.0)
    decision, command = stack.step(state)
    assert decision.stop and command.brake > 0.0 and command.throttle == 0.0
    assert dataclasses.asdict(command)["brake"] == command.brake
