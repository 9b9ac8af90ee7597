"""The actors of one tick as numpy columns, built once per Observation and shared.

The world's occlusion and the privileged perception's range / bearing / free-space maths work on
every actor in range every tick. :func:`columns` turns the actor tuple into arrays once (cached
by identity of the tuple, the last one only) and both read them. (Measured: with ~15 actors this
is no faster than the per-actor Python it replaced; it keeps the maths in one shape.)
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState, EgoState


@dataclasses.dataclass(frozen=True)
class ActorColumns:
    """One array per ActorState field that the maths needs, in the tuple's order."""

    actors: tuple[ActorState, ...]
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    parked: np.ndarray  # bool
    standing_vehicle: np.ndarray  # bool: a vehicle that is parked or below 0.5 m/s

    def __len__(self) -> int:
        return len(self.actors)


_cache: list = [None, None]


def columns(actors: tuple[ActorState, ...]) -> ActorColumns:
    """The columns of ``actors`` (the last tuple's are kept, so each tick builds them once)."""
    if _cache[0] is actors:
        return _cache[1]
    n = len(actors)
    raw = np.array(
        [(a.x, a.y, a.yaw, a.speed_mps, a.length_m, a.width_m) for a in actors], dtype=float
    ).reshape(n, 6)
    parked = np.array([a.parked for a in actors], dtype=bool)
    vehicle = np.array([a.kind is ObjectClass.VEHICLE for a in actors], dtype=bool)
    cols = ActorColumns(
        actors,
        raw[:, 0],
        raw[:, 1],
        raw[:, 2],
        raw[:, 3],
        raw[:, 4],
        raw[:, 5],
        parked,
        vehicle & (parked | (raw[:, 3] < 0.5)),
    )
    _cache[0], _cache[1] = actors, cols
    return cols


def front_bumper(ego: EgoState) -> tuple[float, float]:
    half = ego.length_m / 2.0
    return ego.x + half * math.cos(ego.yaw), ego.y + half * math.sin(ego.yaw)
