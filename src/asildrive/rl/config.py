"""PPO's hyper-parameters for both controllers (stdlib only: the CLI reads the defaults)."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class PPOConfig:
    net_arch: tuple[int, ...] = (64, 64)
    learning_rate: float = 3e-4
    n_steps: int = 1024
    batch_size: int = 64
    n_epochs: int = 10
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0  # the entropy bonus (SB3's default)
    log_std_init: float = 0.0  # the Gaussian policy's initial log std: std 1 (SB3's default)
    squash: str = "clip"  # the curve policy's sample to steer: clipped (SB3's default) or tanh
