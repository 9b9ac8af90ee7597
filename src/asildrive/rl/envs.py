"""Gymnasium environments over the embedded world and the runtime stack (issue 5, first part).

Both are the episode loop of :mod:`asildrive.episode` with the policy's action injected between
the decision and the world step, so training and run time share one tick path. The Safety agent
keeps its override authority: whatever the policy asks, a stop decision brakes (the safety clamp
runs last on every command).

Protocol (documented, the same for every experiment): randomised worlds (``random`` scenario:
weather, light, spawn, traffic, pedestrians and cyclists from the episode's seed), episode ``k``
of a run on world ``seed + k``, each reloaded from its seed, so episode ``k`` of every reward
version drives the same world whatever the policies did before (paired worlds; a reload costs
about 50 ms, 2 % of a 600-tick episode). ``respawn=True`` keeps SUMO running between episodes
instead and only respawns the ego (faster, but the traffic then depends on the history: not
paired). At most 600 ticks (30 s at 20 Hz); the episode ends on a collision or leaving the
road (``world.oracles.THRESHOLDS``).

- ``asildrive/CurveSteering-v0``: observation ``observation="paper"``, the paper's Table 3
  ``[offset/2, 10*curvature, speed/50, front/50]``, or ``"ours"``, those and ``[heading_error,
  wp_angle_6m, wp_angle_12m, previous steer]`` (``control.features``), action steer in
  [-1, 1]; speed from the stack's PID; reward from a reward version (``v0`` ... ``v3`` or a
  YAML file).
- ``asildrive/SpeedControl-v0``: observation ``[speed/50, target/50, front/50, front_left/30,
  front_right/30]``, action one longitudinal value in [-1, 1] (> 0 throttle, < 0 brake); steer
  from the stack's PID; reward :func:`speed_reward`.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from asildrive.control.blend import BlendConfig, CurveBlend
from asildrive.control.clamp import safety_clamp
from asildrive.control.features import (
    CURVE_OBSERVATIONS,
    OBS_LIMIT,
    curve_observation,
    speed_features,
    waypoint_angle,
)
from asildrive.drivers.stack import StackDriver
from asildrive.episode import Episode
from asildrive.messages import ControlCommand, Decision
from asildrive.rl.metrics import EpisodeMetrics
from asildrive.rl.rewards.terms import StepContext
from asildrive.rl.rewards.version import load_version
from asildrive.world.base import EventKind, Observation
from asildrive.world.oracles import COLLISIONS, THRESHOLDS
from asildrive.world.scenario import random_scenario

SIGN_WINDOW = 20  # ticks over which the steer sign-change rate is measured (1 s)


class _StackEnv(gym.Env):
    """Common part: episodes, seeds, termination, the injected command."""

    metadata: ClassVar[dict[str, Any]] = {"render_modes": []}

    def __init__(
        self, steps: int = THRESHOLDS.max_ticks, world: Any = None, respawn: bool = False
    ) -> None:
        from asildrive.world.factory import make_world

        self.world = world or make_world()
        self.respawn = respawn
        self.driver = StackDriver()  # the stack's PID drives what the policy does not
        self.steps = steps
        self._seed = 0
        self.seed_offset = 0  # a vectorised run gives each process its own range of worlds
        self.episode: Episode | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        if seed is not None:
            self._seed = seed + self.seed_offset
        else:
            self._seed += 1
        scenario = random_scenario(self._seed)
        # every episode reloads its world from its seed (paired across runs), unless the env
        # was made to respawn the ego in the running simulation on a plain reset()
        respawn = self.respawn and seed is None and self.episode is not None
        self.episode = Episode(
            self.world,
            self.driver,
            None,
            scenario,
            self._seed,
            steps=self.steps,
            respawn=respawn,
        )
        self.episode.reset()
        self._on_reset()
        return self._observation(), {"seed": self._seed, "weather": scenario.weather}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        assert self.episode is not None, "call reset() first"
        decision, command = self.episode.decide()
        command = safety_clamp(
            self._inject(command, decision, float(np.asarray(action)[0])),
            decision,
            self.episode.state.ego_speed_kmh,  # as at run time: no throttle far over the target
        )
        before = self.episode.obs
        self._state_before = self.episode.state
        done = self.episode.act(command, decision)
        after = before if done else self.episode.obs  # the tick the command led to
        events = {e.kind for e in after.events}
        crashed = bool(events & COLLISIONS)
        off_road = EventKind.OFF_ROAD in events
        terminated = crashed or off_road
        truncated = done and not terminated
        reward = self._reward(before, command, decision, crashed, off_road)
        info: dict[str, Any] = {"decided_by": decision.decided_by, "seed": self._seed}
        if terminated or truncated:
            info["episode_metrics"] = self._episode_metrics(self._outcome(crashed, off_road))
        return self._observation(), reward, terminated, truncated, info

    def _outcome(self, crashed: bool, off_road: bool) -> str:
        if crashed:
            return "collision"
        if off_road:
            return "off_road"
        progress = self.episode.obs.ego.distance_m
        if self.episode.ticks >= self.steps:
            return "completed"
        return "good_progress" if progress >= THRESHOLDS.good_progress_m else "timeout"

    def _episode_metrics(self, outcome: str) -> dict[str, Any]:
        return {
            "outcome": outcome,
            "steps": self.episode.ticks,
            "progress_m": self.episode.obs.ego.distance_m,
        }

    def close(self) -> None:
        if self.episode is not None and self.episode.writer:
            self.episode.finish()

    # subclasses
    def _on_reset(self) -> None: ...

    def _observation(self) -> np.ndarray:
        raise NotImplementedError

    def _inject(self, command: ControlCommand, decision: Decision, value: float) -> ControlCommand:
        raise NotImplementedError

    def _reward(
        self,
        obs: Observation,
        command: ControlCommand,
        decision: Decision,
        crashed: bool,
        off_road: bool,
    ) -> float:
        raise NotImplementedError


ACTS = ("curves", "everywhere")  # where the curve policy steers during training
# how the policy's Gaussian sample becomes a steer: clipped to [-1, 1] (SB3's way), or tanh
SQUASHES = ("clip", "tanh")
TANH_RANGE = 5.0  # the tanh policy's sample is bounded here only (tanh(5) = 0.9999)
NO_CURVE_TRIES = 100  # worlds tried in a row for one whose policy gets to steer


class CurveSteeringEnv(_StackEnv):
    """``acts``: where the policy steers. ``curves`` (the Curve strategy's handover: PID on
    straights, the same hysteresis blend at curve entry and exit): the ticks where the blend
    gives the policy no share are not the policy's transitions, PID drives them inside one
    ``step`` (their rewards are PID's and dropped; an episode that ends there is truncated, not
    terminated: the end was not the policy's doing), and a reset runs on to the first tick the
    policy steers (a world where it never would is skipped, for every run alike: the pairing
    holds). ``everywhere``: the policy steers every tick, as the paper's controller.
    ``straight_share`` (the Hybrid's PID + RL share on straights) overrides ``acts``."""

    def __init__(
        self,
        reward: str = "v0",
        steps: int = THRESHOLDS.max_ticks,
        world: Any = None,
        straight_share: float | None = None,
        observation: str = "paper",
        respawn: bool = False,
        acts: str = "curves",
        squash: str = "clip",
    ) -> None:
        super().__init__(steps, world, respawn)
        if squash not in SQUASHES:
            raise ValueError(f"unknown squash {squash!r} (choose from: {', '.join(SQUASHES)})")
        self.squash = squash
        if observation not in CURVE_OBSERVATIONS:
            raise ValueError(f"unknown observation {observation!r} (choose from: paper, ours)")
        if acts not in ACTS:
            raise ValueError(f"unknown acts {acts!r} (choose from: {', '.join(ACTS)})")
        self.acts = acts
        if straight_share is None:
            straight_share = 1.0 if acts == "everywhere" else 0.0
        self.straight_share = straight_share
        self.observation = observation
        self.reward_version = load_version(reward)
        size = CURVE_OBSERVATIONS[observation]
        self.observation_space = gym.spaces.Box(-OBS_LIMIT, OBS_LIMIT, (size,), np.float32)
        bound = TANH_RANGE if squash == "tanh" else 1.0
        self.action_space = gym.spaces.Box(-bound, bound, (1,), np.float32)

    def _on_reset(self) -> None:
        self._steers: deque[float] = deque([0.0, 0.0], maxlen=2)
        self._changes: deque[bool] = deque(maxlen=SIGN_WINDOW)
        self._metrics = EpisodeMetrics()
        self._blend = CurveBlend(BlendConfig(straight_share=self.straight_share))

    def _episode_metrics(self, outcome: str) -> dict[str, Any]:
        return self._metrics.summary(outcome)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        obs, info = super().reset(seed=seed, options=options)
        for _ in range(NO_CURVE_TRIES):
            if self._policy_steers() or self._run_pid():
                return self._observation(), info
            obs, info = super().reset()  # no curve in this world: the next one
        return obs, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        obs, reward, terminated, truncated, info = super().step(action)
        if terminated or truncated or self._policy_steers():
            return obs, reward, terminated, truncated, info
        if not self._run_pid():  # the episode ended on PID's ticks
            info = {**info, **self._ended}
            return self._observation(), reward, False, True, info
        return self._observation(), reward, False, False, info

    def _policy_steers(self) -> bool:
        """Whether the policy's action has a share in the next tick's steer."""
        peek = copy.copy(self._blend)
        return peek.update(bool(self.episode.state.lane.is_curve)) > 0.0

    def _run_pid(self) -> bool:
        """PID's ticks up to the next one the policy steers; False if the episode ended first
        (``self._ended``: that step's info)."""
        while not self._policy_steers():
            *_, terminated, truncated, info = super().step(np.zeros(1, np.float32))
            if terminated or truncated:
                self._ended = info
                return False
        return True

    def _observation(self) -> np.ndarray:
        return curve_observation(self.observation, self.episode.state, self._steers[-1])

    def _inject(self, command: ControlCommand, decision: Decision, value: float) -> ControlCommand:
        raw = float(np.nan_to_num(value))
        rl = math.tanh(raw) if self.squash == "tanh" else min(max(raw, -1.0), 1.0)
        self._blend.update(bool(self.episode.state.lane.is_curve))
        steer = self._blend.mix(command.steer, rl)  # the run-time Curve strategy's handover
        return ControlCommand(command.throttle, command.brake, steer, "rl_curve", command.notes)

    def _reward(
        self,
        obs: Observation,
        command: ControlCommand,
        decision: Decision,
        crashed: bool,
        off_road: bool,
    ) -> float:
        prev, prev2 = self._steers[-1], self._steers[-2]
        state = self._state_before
        self._changes.append(command.steer * prev < 0.0)
        rate = sum(self._changes) / max(len(self._changes), 1)
        ctx = StepContext(
            lane_error_m=abs(obs.lane.center_offset_m),
            heading_error_rad=abs(obs.lane.heading_error_rad),
            steer=command.steer,
            steer_prev=prev,
            steer_prev2=prev2,
            sign_change_rate=rate,
            is_curve=obs.lane.is_curve,
            curvature_1pm=obs.lane.curvature_1pm,
            wp_angle_6_rad=waypoint_angle(state, 6.0),
            wp_angle_12_rad=waypoint_angle(state, 12.0),
            progress_m=self.episode.obs.ego.distance_m - obs.ego.distance_m,
            collided=crashed,
            off_road=off_road,
        )
        self._steers.append(command.steer)
        self._metrics.add(command.steer, ctx.lane_error_m, ctx.is_curve, ctx.progress_m)
        return float(self.reward_version.reward(ctx))


def speed_reward(
    speed_kmh: float, target_kmh: float, time_gap_s: float, jerk: float, crashed: bool
) -> float:
    """Speed-control reward (our design, documented): track the decided target speed
    (``-|v - v*| / 30``), keep at least a 1.5 s time gap (``-(1.5 - gap)`` below it), stay
    comfortable (``-0.5 |delta command|``), never collide (``-10``)."""
    tracking = -abs(speed_kmh - target_kmh) / 30.0
    gap = -max(1.5 - time_gap_s, 0.0)
    return tracking + gap - 0.5 * abs(jerk) - (10.0 if crashed else 0.0)


class SpeedControlEnv(_StackEnv):
    def __init__(
        self, steps: int = THRESHOLDS.max_ticks, world: Any = None, respawn: bool = False
    ) -> None:
        super().__init__(steps, world, respawn)
        self.observation_space = gym.spaces.Box(-OBS_LIMIT, OBS_LIMIT, (5,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def _on_reset(self) -> None:
        self._last = 0.0
        self._target = self.episode.state.road.speed_limit_kmh

    def _observation(self) -> np.ndarray:
        return speed_features(self.episode.state, self._target)

    def _inject(self, command: ControlCommand, decision: Decision, value: float) -> ControlCommand:
        u = float(np.clip(np.nan_to_num(value), -1.0, 1.0))
        self._target = 0.0 if decision.stop else decision.target_speed_kmh
        self._jerk, self._last = u - self._last, u
        return ControlCommand(max(u, 0.0), max(-u, 0.0), command.steer, "rl_speed", command.notes)

    def _reward(
        self,
        obs: Observation,
        command: ControlCommand,
        decision: Decision,
        crashed: bool,
        off_road: bool,
    ) -> float:
        e = obs.ego
        gap = min(self.episode.state.front_distance_m / max(e.speed_mps, 0.1), 10.0)
        return speed_reward(e.speed_mps * 3.6, self._target, gap, self._jerk, crashed or off_road)


def register() -> None:
    """Register the environments with gymnasium (idempotent)."""
    for env_id, entry in (
        ("asildrive/CurveSteering-v0", "asildrive.rl.envs:CurveSteeringEnv"),
        ("asildrive/SpeedControl-v0", "asildrive.rl.envs:SpeedControlEnv"),
    ):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry)


register()
