"""RL strategies: the curve handover never jumps, numpy actors, PID fallback recorded."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from asildrive.control.blend import BlendConfig, CurveBlend
from asildrive.control.policy import NumpyPolicy, load_policy
from asildrive.control.registry import make_strategy
from asildrive.messages import (
    Decision,
    DrivingMode,
    LaneGeometry,
    OddStatus,
    PerceptionState,
    SafeState,
    Turn,
)

DECISION = Decision(
    tick=1,
    timestamp_s=0.0,
    target_speed_kmh=25.0,
    steering_offset_m=0.0,
    stop=False,
    mode=DrivingMode.NORMAL,
    turn=Turn.LANE_FOLLOW,
    safe_state=SafeState.NORMAL,
    odd_status=OddStatus.NORMAL,
    decided_by="fusion",
)


def _policy(folder: Path, controller: str, bias: float, n_in: int | None = None) -> None:
    rng = np.random.default_rng(0)
    n_in = n_in or (8 if controller == "curve" else 5)
    policy = NumpyPolicy(
        (rng.normal(size=(16, n_in)) * 0.1, np.zeros((1, 16))), (np.zeros(16), np.array([bias]))
    )
    (folder / controller).mkdir(parents=True)
    policy.save(folder / controller / "policy.npz")


def test_blend_hysteresis_and_rate() -> None:
    blend = CurveBlend(BlendConfig(enter_ticks=2, exit_ticks=10, rate_per_tick=0.1))
    alphas = [blend.update(True) for _ in range(14)]
    assert alphas[0] == 0.0  # one curve tick is not enough (hysteresis)
    assert all(b - a <= 0.1 + 1e-12 for a, b in itertools.pairwise(alphas))
    assert alphas[-1] == pytest.approx(1.0)
    assert [blend.update(False) for _ in range(9)][-1] == pytest.approx(1.0)  # not yet out
    blend.update(False)
    assert blend.update(False) < 1.0


def test_steering_does_not_jump_at_curve_entry(tmp_path: Path) -> None:
    _policy(tmp_path, "curve", bias=-0.8)  # the RL steer differs a lot from PID's
    strategy = make_strategy("curve", policies=tmp_path)
    steers = []
    for k in range(60):
        curve = k >= 20
        state = PerceptionState(
            timestamp_s=k * 0.05,
            ego_speed_kmh=25.0,
            lane=LaneGeometry(is_curve=curve, curvature_1pm=0.03 * curve),
        )
        steers.append(strategy.control(DECISION, state, 0.05).steer)
    jumps = np.abs(np.diff(steers))
    assert jumps.max() < 0.12  # the handover is spread over 0.5 s
    assert steers[-1] < steers[19] - 0.5  # and the RL steer did take over


@pytest.mark.parametrize("inputs", [4, 8])
def test_a_curve_policy_gets_the_observation_it_was_trained_on(tmp_path: Path, inputs) -> None:
    # a 4-input policy (the paper's Table 3) and an 8-input one (ours) both steer
    _policy(tmp_path, "curve", bias=-0.8, n_in=inputs)
    strategy = make_strategy("curve", policies=tmp_path)
    state = PerceptionState(ego_speed_kmh=25.0, lane=LaneGeometry(is_curve=True))
    commands = [strategy.control(DECISION, state, 0.05) for _ in range(40)]
    assert not any("fallback" in n for c in commands for n in c.notes)
    assert commands[-1].steer < -0.5  # the policy's steer took over


def test_a_curve_policy_of_another_size_falls_back_to_pid(tmp_path: Path) -> None:
    _policy(tmp_path, "curve", bias=-0.8, n_in=6)
    command = make_strategy("curve", policies=tmp_path).control(DECISION, PerceptionState(), 0.05)
    assert command.is_valid()
    assert any("takes 6 inputs, a curve policy 4 (paper), 8 (ours)" in n for n in command.notes)


def test_numpy_policy_round_trip(tmp_path: Path) -> None:
    _policy(tmp_path, "speed", bias=0.3)
    policy, why = load_policy(tmp_path / "speed" / "policy.npz")
    assert why == "" and policy is not None
    assert policy.act(np.zeros(5)) == pytest.approx(np.tanh(0.0) * 0 + 0.3)
    assert -1.0 <= policy.act(np.full(5, 1e9)) <= 1.0


@pytest.mark.parametrize("content", [None, b"not a zip", b"PK\x03\x04garbage"])
def test_missing_or_corrupt_checkpoint_falls_back_to_pid(tmp_path: Path, content) -> None:
    if content is not None:
        (tmp_path / "speed").mkdir()
        (tmp_path / "speed" / "policy.npz").write_bytes(content)
    strategy = make_strategy("speed", policies=tmp_path)
    command = strategy.control(DECISION, PerceptionState(ego_speed_kmh=10.0), 0.05)
    assert command.is_valid()
    assert any(n.startswith("fallback to PID speed:") for n in command.notes)


def test_resolve_policies_from_folders_and_files(tmp_path: Path) -> None:
    from asildrive.control.rl_strategies import PolicyPathError, resolve_policies

    _policy(tmp_path, "curve", bias=0.1)
    _policy(tmp_path, "speed", bias=0.1)
    both = resolve_policies([tmp_path])
    assert both == {
        "curve": tmp_path / "curve" / "policy.npz",
        "speed": tmp_path / "speed" / "policy.npz",
    }
    assert resolve_policies([tmp_path / "speed" / "policy.npz"]) == {
        "speed": tmp_path / "speed" / "policy.npz"
    }
    with pytest.raises(PolicyPathError, match="not a policy checkpoint or train folder"):
        resolve_policies([tmp_path / "nowhere"])


def test_a_tanh_policy_squashes_its_mean_and_keeps_its_squash(tmp_path: Path) -> None:
    weights = (np.zeros((4, 3)), np.ones((1, 4)))
    biases = (np.zeros(4), np.array([0.8]))
    NumpyPolicy(weights, biases, "tanh").save(tmp_path / "policy.npz")
    policy, why = load_policy(tmp_path / "policy.npz")
    assert why == "" and policy is not None and policy.squash == "tanh"
    assert policy.act(np.zeros(3)) == pytest.approx(math.tanh(0.8))
    clipped = NumpyPolicy(weights, (biases[0], np.array([1.7])))
    assert clipped.act(np.zeros(3)) == 1.0  # the default: clipped, as SB3 clips its samples
