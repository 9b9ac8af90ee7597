"""The paper's RL strategies (Table 2): Curve (RL steering in curves), Speed (RL longitudinal)
and Hybrid (both, with a PID + RL mix on straights), over numpy policies of ``asildrive train``.

A missing or corrupt checkpoint never stops a drive: the strategy falls back to PID for that
controller and says so in every command's ``notes`` (so the trace records it). The same holds
mid-episode: a policy whose weights turn non-finite is dropped for PID at the first tick it
answers NaN (with a note from then on), a NaN answer from a NaN input is replaced by PID for that
tick, and :meth:`RLStrategy.reload` (a hot swap of the checkpoint) falls back the same way when
the new file is missing or corrupt.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from asildrive.control.blend import BlendConfig, CurveBlend
from asildrive.control.features import (
    CURVE_OBSERVATIONS,
    curve_observation,
    observation_of_size,
    speed_features,
)
from asildrive.control.policy import NumpyPolicy, load_policy
from asildrive.control.strategy import BaseStrategy
from asildrive.errors import UserError
from asildrive.messages import ControlCommand, Decision, PerceptionState

# the policies of the committed experiment: <dir>/curve/policy.npz and <dir>/speed/policy.npz
DEFAULT_POLICIES = Path("results/policies")
CONTROLLERS = ("curve", "speed")


class PolicyPathError(UserError):
    """A --policy path that is neither a train folder nor a checkpoint: one line."""


def _controller_of(folder: Path) -> str | None:
    info = folder / "train.json"
    if info.exists():
        try:
            name = json.loads(info.read_text()).get("controller")
        except (OSError, ValueError):
            name = None
        if name in CONTROLLERS:
            return name
    return folder.name if folder.name in CONTROLLERS else None


def resolve_policies(paths: Sequence[Path]) -> dict[str, Path]:
    """Controller -> checkpoint from train folders, checkpoints or a folder of train folders."""
    found: dict[str, Path] = {}
    for path in map(Path, paths):
        folder = path.parent if path.is_file() else path
        controller = _controller_of(folder)
        if controller is not None:
            found[controller] = path if path.is_file() else folder / "policy.npz"
            continue
        subs = {c: path / c / "policy.npz" for c in CONTROLLERS if (path / c).is_dir()}
        if not subs:
            raise PolicyPathError(
                f"not a policy checkpoint or train folder: {path} (give a "
                "folder of 'asildrive train' or its policy.npz)"
            )
        found.update(subs)
    return found


def _load(
    policies: Mapping[str, Path], controller: str
) -> tuple[NumpyPolicy | None, tuple[str, ...]]:
    path = policies.get(controller)
    if path is None:
        return None, (f"fallback to PID {controller}: no {controller} policy given",)
    policy, why = load_policy(path)
    if policy is not None and controller == "curve" and observation_of_size(policy.inputs) is None:
        sizes = ", ".join(f"{n} ({k})" for k, n in CURVE_OBSERVATIONS.items())
        policy, why = None, f"{path} takes {policy.inputs} inputs, a curve policy {sizes}"
    return policy, (() if policy else (f"fallback to PID {controller}: {why}",))


class RLStrategy(BaseStrategy):
    """PID underneath; RL steering (blended in curves) and/or RL speed on top."""

    __slots__ = ("_last_steer", "blend", "curve_policy", "sources", "speed_policy", "warnings")

    def __init__(
        self,
        name: str,
        *,
        curve: bool,
        speed: bool,
        policies: Mapping[str, Path] | Path | None = None,
        blend: BlendConfig | None = None,
    ) -> None:
        super().__init__()
        self.name = name
        if policies is None or isinstance(policies, (str, Path)):
            folder = Path(policies or DEFAULT_POLICIES)
            policies = {c: folder / c / "policy.npz" for c in CONTROLLERS}
        self.sources = {c: Path(p) for c, p in policies.items()}  # the checkpoints loaded
        self.curve_policy, w1 = _load(policies, "curve") if curve else (None, ())
        self.speed_policy, w2 = _load(policies, "speed") if speed else (None, ())
        self.warnings = w1 + w2
        self.blend = CurveBlend(blend)
        self._last_steer = 0.0

    def control(self, decision: Decision, state: PerceptionState, dt: float) -> ControlCommand:
        pid = super().control(decision, state, dt)
        steer, throttle, brake = pid.steer, pid.throttle, pid.brake
        alpha = self.blend.update(bool(state.lane.is_curve))
        pid_now: tuple[str, ...] = ()  # controllers on PID this tick: non-finite output
        if self.curve_policy is not None:
            kind = observation_of_size(self.curve_policy.inputs) or "ours"
            rl = self._act("curve", curve_observation(kind, state, self._last_steer))
            if rl is None:
                pid_now += ("curve",)
            elif alpha > 0.0:
                steer = self.blend.mix(pid.steer, rl)
        if self.speed_policy is not None:
            target = 0.0 if decision.stop else decision.target_speed_kmh
            u = self._act("speed", speed_features(state, target))
            if u is None:
                pid_now += ("speed",)
            else:
                throttle, brake = max(u, 0.0), max(-u, 0.0)
        self._last_steer = steer
        notes = self.warnings + tuple(
            f"PID {c} this tick: non-finite policy output" for c in pid_now
        )
        return ControlCommand(throttle, brake, steer, self.name, notes)

    def _act(self, controller: str, features: Any) -> float | None:
        """The policy's action, or None (PID) when it is not finite; a policy whose weights are
        no longer finite is dropped for PID for the rest of the episode, with a note."""
        policy = getattr(self, f"{controller}_policy")
        u = policy.act(features)
        if math.isfinite(u):
            return u
        if not policy.intact():
            setattr(self, f"{controller}_policy", None)
            self.warnings += (f"fallback to PID {controller}: policy weights not finite",)
        return None

    def reload(self, controller: str, path: Path) -> None:
        """Swap ``controller``'s policy for the checkpoint at ``path`` (a hot reload); a missing
        or corrupt file leaves PID in its place, with the reason in every command's notes."""
        if controller not in CONTROLLERS:
            raise ValueError(f"unknown controller {controller!r} (choose from: {CONTROLLERS})")
        policy, why = _load({controller: Path(path)}, controller)
        setattr(self, f"{controller}_policy", policy)
        self.sources[controller] = Path(path)
        self.warnings = (
            tuple(w for w in self.warnings if not w.startswith(f"fallback to PID {controller}:"))
            + why
        )

    def reset(self) -> None:
        super().reset()
        self.blend.reset()
        self._last_steer = 0.0


def curve_strategy(policies: Mapping[str, Path] | Path | None = None) -> RLStrategy:
    return RLStrategy("curve", curve=True, speed=False, policies=policies)


def speed_strategy(policies: Mapping[str, Path] | Path | None = None) -> RLStrategy:
    return RLStrategy("speed", curve=False, speed=True, policies=policies)


def hybrid_strategy(policies: Mapping[str, Path] | Path | None = None) -> RLStrategy:
    return RLStrategy(
        "hybrid", curve=True, speed=True, policies=policies, blend=BlendConfig(straight_share=0.3)
    )
