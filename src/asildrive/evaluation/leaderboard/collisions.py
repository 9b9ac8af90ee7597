"""Collision counting as the CARLA Leaderboard 2.0 does it, and our at-fault rule.

:class:`CollisionLog` mirrors ``CollisionTest`` of ``carla-simulator/scenario_runner``, branch
leaderboard-2.0, commit ``d7bcaf0dee05fdfd720bda45740b8c9f11ee478a``, file
``srunner/scenariomanager/scenarioatomics/atomic_criteria.py``. :func:`at_fault` is ours.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

# CollisionTest (atomic_criteria.py, leaderboard-2.0, d7bcaf0d): "Two collisions that happen
# within this distance count as one" / "... with the same id that happen within this time count
# as one" / "Collisions at lower this speed won't be counted as the actor's fault".
COLLISION_RADIUS_M = 5.0
MAX_ID_TIME_S = 5.0
EPSILON_MPS = 0.1

# The source's event type per other actor: 'static'/'traffic' type ids -> COLLISION_STATIC,
# 'vehicle' -> COLLISION_VEHICLE (CARLA's bicycles are vehicle.* blueprints, hence cyclist),
# 'walker' -> COLLISION_PEDESTRIAN; any other actor is remembered but makes no event.
_KIND = {"vehicle": "vehicle", "cyclist": "vehicle", "pedestrian": "pedestrian", "static": "static"}


class CollisionLog:
    """The collisions that count, per kind (``vehicle``, ``pedestrian``, ``static``).

    As ``CollisionTest._count_collisions``: a contact is dropped when its actor is the last
    counted collision's and that was at most ``MAX_ID_TIME_S`` ago, or when the ego is at most
    ``COLLISION_RADIUS_M`` from where the last counted collision happened (the ego's position,
    whatever the actor), or when the ego's speed is below ``EPSILON_MPS``. Static objects
    (``actor_id == 0`` in CARLA) are not remembered by id. The source forgets the last position
    on the first tick the ego is more than 5 m from it: call :meth:`update` every tick for that;
    :meth:`add` applies both forgetting rules at the contact's time and place too.

    Note: Leaderboard 1.0 (same file, branch leaderboard-1.0) used ``MIN_AREA_OF_COLLISION = 3``;
    2.0 replaced it by the 5 m radius, which also drops another actor's contact within 5 m.
    """

    def __init__(self) -> None:
        self.counts: dict[str, int] = {"vehicle": 0, "pedestrian": 0, "static": 0}
        self.events: list[tuple[float, int, str, float, float]] = []
        self._last_id: int | None = None
        self._last_time_s = -math.inf
        self._last_xy: tuple[float, float] | None = None

    def update(self, time_s: float, x: float, y: float) -> None:
        """Per tick (``CollisionTest.update``): forget the last position once the ego is more
        than 5 m from it, the last actor once more than 5 s have passed."""
        if self._last_xy is not None and math.dist((x, y), self._last_xy) > COLLISION_RADIUS_M:
            self._last_xy = None
        if self._last_id is not None and time_s - self._last_time_s > MAX_ID_TIME_S:
            self._last_id = None

    def add(
        self,
        time_s: float,
        actor_id: int,
        kind: str,
        x: float,
        y: float,
        ego_speed_mps: float | None = None,
    ) -> bool:
        """A contact of the ego, at ego position (x, y); True if it counts, False if dropped.

        ``kind``: vehicle, cyclist, pedestrian, static, or anything else (remembered, never
        counted). ``ego_speed_mps``: the ego's speed at contact; None skips the source's
        standstill rule (use :func:`at_fault` for ours)."""
        self.update(time_s, x, y)
        if self._last_id is not None and self._last_id == actor_id:
            return False
        if self._last_xy is not None:
            return False
        if ego_speed_mps is not None and ego_speed_mps < EPSILON_MPS:
            return False
        self._last_time_s = time_s
        self._last_xy = (x, y)
        if actor_id != 0:
            self._last_id = actor_id
        counted = _KIND.get(kind)
        if counted is None:
            return False
        self.counts[counted] += 1
        self.events.append((time_s, actor_id, counted, x, y))
        return True


# Ours (no Leaderboard source): the ego is not at fault when it stood (below 0.1 m/s, the
# source's EPSILON) for at least 0.5 s before the contact, or was hit on its rear third.
STANDSTILL_MPS = 0.1
STANDSTILL_S = 0.5


def at_fault(
    times_s: Sequence[float],
    speeds_mps: Sequence[float],
    contact_time_s: float,
    contact_x_m: float,
    ego_length_m: float,
) -> bool:
    """Whether the ego is at fault for a contact (our documented rule, not the Leaderboard's).

    Not at fault iff either (a) every speed sample in ``[contact - 0.5 s, contact)`` is below
    0.1 m/s and the history reaches back at least 0.5 s, or (b) the contact point lies on the
    ego's rear third: ``contact_x_m`` (ego frame, origin at the ego's centre, x forward) is
    behind ``-ego_length_m / 6``.
    """
    if contact_x_m < -ego_length_m / 6.0:
        return False
    t = np.asarray(times_s, dtype=float)
    v = np.asarray(speeds_mps, dtype=float)
    start = contact_time_s - STANDSTILL_S
    window = (t >= start - 1e-9) & (t < contact_time_s)
    covered = bool(t.size) and float(t.min()) <= start + 1e-9
    stood = covered and bool(window.any()) and bool(np.all(v[window] < STANDSTILL_MPS))
    return not stood
