"""A trained PPO actor as plain numpy: cheap, thread-free inference inside the 50 ms tick.

``policy.npz`` holds the deterministic actor of an SB3 ``MlpPolicy``: the hidden layers of its
policy network (tanh) and the action head; the action is the mean, clipped to [-1, 1] (or
squashed by tanh, for a policy trained that way: ``squash``). A missing
or corrupt file gives ``None`` and a one-line reason, and the strategy falls back to PID; so does
a policy whose output is not finite (NaN in, or weights corrupted in memory: ``act`` returns NaN
and :meth:`NumpyPolicy.intact` tells the two apart).
"""

from __future__ import annotations

import dataclasses
import math
import zipfile
from pathlib import Path

import numpy as np


@dataclasses.dataclass(frozen=True)
class NumpyPolicy:
    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    squash: str = "clip"  # how the mean becomes the action: clipped to [-1, 1], or tanh

    def act(self, observation: np.ndarray) -> float:
        x = np.asarray(observation, dtype=np.float64)
        for w, b in zip(self.weights[:-1], self.biases[:-1], strict=True):
            x = np.tanh(w @ x + b)
        y = self.weights[-1] @ x + self.biases[-1]
        value = float(y[0])
        if value != value:
            return math.nan
        return math.tanh(value) if self.squash == "tanh" else max(-1.0, min(1.0, value))

    @property
    def inputs(self) -> int:
        """The size of the observation it takes."""
        return int(self.weights[0].shape[1])

    def intact(self) -> bool:
        """Every weight and bias finite (a corrupted policy is not)."""
        return all(np.isfinite(a).all() for a in (*self.weights, *self.biases))

    def save(self, path: Path) -> None:
        arrays = {f"w{i}": w for i, w in enumerate(self.weights)}
        arrays |= {f"b{i}": b for i, b in enumerate(self.biases)}
        np.savez(path, squash=np.array(self.squash), **arrays)


def load_policy(path: Path) -> tuple[NumpyPolicy | None, str]:
    """(policy, "") or (None, why it could not be loaded)."""
    path = Path(path)
    if not path.exists():
        return None, f"no policy checkpoint at {path}"
    try:
        with np.load(path) as data:
            n = len([k for k in data.files if k.startswith("w")])
            weights = tuple(np.asarray(data[f"w{i}"], dtype=np.float64) for i in range(n))
            biases = tuple(np.asarray(data[f"b{i}"], dtype=np.float64) for i in range(n))
            squash = str(data["squash"]) if "squash" in data.files else "clip"
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as exc:
        return None, f"corrupt policy checkpoint {path}: {type(exc).__name__}"
    if (
        not weights
        or any(w.ndim != 2 for w in weights)
        or not all(np.isfinite(a).all() for a in (*weights, *biases))
    ):
        return None, f"corrupt policy checkpoint {path}: bad weights"
    if squash not in ("clip", "tanh"):
        return None, f"corrupt policy checkpoint {path}: unknown squash {squash!r}"
    return NumpyPolicy(weights, biases, squash), ""


def from_sb3(model: object, squash: str = "clip") -> NumpyPolicy:
    """The deterministic actor of a trained SB3 PPO MlpPolicy (``squash``: how its
    environment turned the action into a steer)."""
    policy = model.policy  # type: ignore[attr-defined]
    layers = [m for m in policy.mlp_extractor.policy_net if hasattr(m, "weight")]
    weights = [m.weight.detach().cpu().numpy() for m in layers]
    biases = [m.bias.detach().cpu().numpy() for m in layers]
    head = policy.action_net
    weights.append(head.weight.detach().cpu().numpy())
    biases.append(head.bias.detach().cpu().numpy())
    return NumpyPolicy(tuple(weights), tuple(biases), squash)
