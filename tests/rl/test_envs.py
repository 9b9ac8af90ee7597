"""The RL environments: gymnasium's checker, seeds, the safety override, the reward wiring."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from asildrive.rl import envs
from asildrive.rl.envs import CurveSteeringEnv, SpeedControlEnv, speed_reward


@pytest.mark.parametrize(("observation", "size"), [("paper", 4), ("ours", 8)])
def test_curve_env_passes_the_checker(world, observation: str, size: int) -> None:
    # (acts everywhere: a reset runs on to the first curve otherwise, slow for the checker's
    # many resets; the curves-only protocol has its own test below)
    env = CurveSteeringEnv(
        reward="v3", steps=40, world=world, observation=observation, acts="everywhere"
    )
    check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (size,)
    obs, _ = env.reset(seed=5)
    state = env.episode.state  # Table 3: offset/2, 10 curvature, speed/50, front/50
    expected = [state.lane.center_offset_m / 2, 10 * state.lane.curvature_1pm]
    expected += [state.ego_speed_kmh / 50, state.front_distance_m / 50]
    assert obs[:4] == pytest.approx(expected, abs=1e-6)


def test_unknown_observation_names_the_choices(world) -> None:
    with pytest.raises(ValueError, match=r"unknown observation 'full' \(choose from: paper, ours"):
        CurveSteeringEnv(world=world, observation="full")


def test_speed_env_passes_the_checker(world) -> None:
    env = SpeedControlEnv(steps=40, world=world)
    check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (5,)


def test_registered_ids() -> None:
    envs.register()
    assert "asildrive/CurveSteering-v0" in gym.registry
    assert "asildrive/SpeedControl-v0" in gym.registry


def test_same_seed_same_episode(world) -> None:
    env = CurveSteeringEnv(reward="v0", steps=60, world=world)

    def rollout() -> list[float]:
        env.reset(seed=11)
        rewards = []
        for k in range(60):
            _, r, term, trunc, _ = env.step(np.array([0.05 * math.sin(k / 5)], np.float32))
            rewards.append(r)
            if term or trunc:
                break
        return rewards

    assert rollout() == rollout()


def test_the_safety_stop_overrides_the_speed_policy(world) -> None:
    env = SpeedControlEnv(steps=200, world=world)
    env.reset(seed=3)
    for _ in range(200):
        decision, command = env.episode.decide()
        injected = env._inject(command, decision, 1.0)  # full throttle requested
        from asildrive.control.clamp import safety_clamp

        final = safety_clamp(injected, decision)
        if decision.stop:
            assert final.throttle == 0.0 and final.brake > 0.0
            break
        if env.episode.act(final, decision):
            break


def test_speed_reward_by_hand() -> None:
    assert speed_reward(25.0, 28.0, 2.0, 0.0, False) == pytest.approx(-0.1)
    assert speed_reward(28.0, 28.0, 1.0, 0.2, False) == pytest.approx(-0.5 - 0.1)
    assert speed_reward(28.0, 28.0, 3.0, 0.0, True) == pytest.approx(-10.0)


def _second_episode_world(world, steer: float, respawn: bool) -> tuple:
    """The start of episode 1 after an episode 0 driven with a constant ``steer``."""
    env = CurveSteeringEnv(reward="v0", steps=80, world=world, respawn=respawn, acts="everywhere")
    env._seed = 40 - 1  # episode 0 on world 40, as train sets it
    env.reset()
    for _ in range(80):
        *_, term, trunc, _ = env.step(np.array([steer], np.float32))
        if term or trunc:
            break
    obs, info = env.reset()
    actors = sorted((a.id, round(a.x, 6), round(a.y, 6)) for a in env.episode.obs.actors)
    return info["seed"], obs.tolist(), actors


def test_episode_k_of_every_run_drives_the_same_world(world) -> None:
    # two policies that drove episode 0 differently start episode 1 in the same world: world 41
    # as loaded fresh from its seed
    left, right = (
        _second_episode_world(world, -0.4, False),
        _second_episode_world(world, 0.4, False),
    )
    fresh = CurveSteeringEnv(reward="v0", steps=80, world=world, acts="everywhere")
    obs, _ = fresh.reset(seed=41)
    actors = sorted((a.id, round(a.x, 6), round(a.y, 6)) for a in fresh.episode.obs.actors)
    assert left[0] == right[0] == 41
    assert left == right == (41, obs.tolist(), actors) and actors
    # respawning the ego in the running simulation keeps episode 0's traffic moving instead
    assert _second_episode_world(world, 0.4, True)[2] != actors


def _drive(env: CurveSteeringEnv, seed: int) -> tuple[int, list[bool], bool]:
    """(agent steps, whether the policy steered the tick after each, truncated at the end)."""
    env.reset(seed=seed)
    steps, steers = 0, []
    rng = np.random.default_rng(seed)
    while True:
        *_, term, trunc, _ = env.step(rng.uniform(-0.3, 0.3, 1).astype(np.float32))
        steps += 1
        if term or trunc:
            return steps, steers, trunc
        steers.append(env._policy_steers())


def test_curves_only_the_policy_trains_on_the_ticks_it_steers(world) -> None:
    env = CurveSteeringEnv(reward="v2", steps=600, world=world, acts="curves")
    steps, steers, _ = _drive(env, 12)
    assert all(steers)  # every transition the agent sees is one its action shares in
    assert steps < env.episode.ticks  # PID drove the straights inside the steps
    everywhere = CurveSteeringEnv(reward="v2", steps=600, world=world, acts="everywhere")
    steps, steers, _ = _drive(everywhere, 12)
    assert all(steers) and steps == everywhere.episode.ticks


def test_unknown_acts_names_the_choices(world) -> None:
    with pytest.raises(ValueError, match=r"unknown acts 'sometimes' \(choose from: curves, ever"):
        CurveSteeringEnv(world=world, acts="sometimes")


def test_a_tanh_env_squashes_the_sample_and_widens_its_space(world) -> None:
    tanh = CurveSteeringEnv(reward="v0", steps=40, world=world, acts="everywhere", squash="tanh")
    clip = CurveSteeringEnv(reward="v0", steps=40, world=world, acts="everywhere")
    assert tanh.action_space.high[0] == envs.TANH_RANGE and clip.action_space.high[0] == 1.0
    steers = []
    for env, raw in ((tanh, 2.0), (clip, math.tanh(2.0))):
        env.reset(seed=3)
        decision, command = env.episode.decide()
        steers.append(env._inject(command, decision, raw).steer)
    assert steers[0] == pytest.approx(steers[1])  # tanh(sample) is what the clip env is given
    with pytest.raises(ValueError, match=r"unknown squash 'sigmoid' \(choose from: clip, tanh"):
        CurveSteeringEnv(world=world, squash="sigmoid")
