"""The CARLA Leaderboard's route metrics, simulator-neutral (pure numpy; scipy for comfort).

Per-tick monitors fed plain numbers (:mod:`.criteria`, :mod:`.collisions`), the 2.0 and 2.1
infraction penalties and driving score (:mod:`.score`), Bench2Drive's comfort ("smoothness",
:mod:`.comfort`, imported on its own: it needs scipy) and bootstrap intervals over routes
(:mod:`.stats`). Each constant's docstring or comment names its source: a repository, a file and
the commit read; what no source gives is marked as ours.

Sources (commits read):

- ``carla-simulator/leaderboard``, branch leaderboard-2.0
  ``a87a3419e9d2e0d36deb25f1f26c17edee2d1420`` and branch leaderboard-2.1
  ``cfecdc8d99f933a09b27176829ce7b8d63d66d8d``.
- ``carla-simulator/scenario_runner``, branch leaderboard-2.0
  ``d7bcaf0dee05fdfd720bda45740b8c9f11ee478a`` (criteria and route timeout).
- ``Thinklab-SJTU/Bench2Drive`` ``7ec25d1c9f7522d923ce5f3420986cef1cb2d956`` (comfort, success).
- ``motional/nuplan-devkit`` ``e9241677997dd86bfc0bcd44817ab04fe631405b`` (comfort bounds,
  derivative arguments).
"""

from __future__ import annotations

from asildrive.evaluation.leaderboard.collisions import CollisionLog, at_fault
from asildrive.evaluation.leaderboard.criteria import (
    Blocked,
    InRoute,
    MinimumSpeed,
    OutsideRouteLanes,
    RouteCompletion,
    RouteTimeout,
    route_timeout_s,
)
from asildrive.evaluation.leaderboard.score import (
    PENALTIES_20,
    WEIGHTS_21,
    driving_score,
    infractions_per_km,
    km_driven,
    penalty_20,
    penalty_21,
    success,
)
from asildrive.evaluation.leaderboard.stats import bootstrap_ci, paired_bootstrap_ci

__all__ = [
    "PENALTIES_20",
    "WEIGHTS_21",
    "Blocked",
    "CollisionLog",
    "InRoute",
    "MinimumSpeed",
    "OutsideRouteLanes",
    "RouteCompletion",
    "RouteTimeout",
    "at_fault",
    "bootstrap_ci",
    "driving_score",
    "infractions_per_km",
    "km_driven",
    "paired_bootstrap_ci",
    "penalty_20",
    "penalty_21",
    "route_timeout_s",
    "success",
]
