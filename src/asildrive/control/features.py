"""Observation features of the two controllers, shared by training and run time.

Both are computed from the PerceptionState alone (what the runtime strategies have), so a policy
sees the same inputs in the gymnasium environment and in the tick.
"""

from __future__ import annotations

import math

import numpy as np

from asildrive.messages import PerceptionState

OBS_LIMIT = 10.0


def waypoint_angle(state: PerceptionState, ahead_m: float) -> float:
    """Angle (rad, > 0 left) from the heading to the lane centre ``ahead_m`` ahead, from the lane
    geometry: the centre line bends by ``k L^2 / 2`` while the ego is ``offset`` off it."""
    lane = state.lane
    lateral = 0.5 * lane.curvature_1pm * ahead_m * ahead_m - lane.center_offset_m
    angle = math.atan2(lateral, ahead_m) - lane.heading_error_rad
    return angle if angle == angle else 0.0


def clip(values: list[float]) -> np.ndarray:
    arr = np.nan_to_num(
        np.asarray(values, dtype=np.float32), nan=0.0, posinf=OBS_LIMIT, neginf=-OBS_LIMIT
    )
    return np.clip(arr, -OBS_LIMIT, OBS_LIMIT)


def _table3(state: PerceptionState) -> list[float]:
    lane = state.lane
    return [
        lane.center_offset_m / 2.0,
        lane.curvature_1pm * 10.0,
        state.ego_speed_kmh / 50.0,
        state.front_distance_m / 50.0,
    ]


def paper_curve_features(state: PerceptionState) -> np.ndarray:
    """The paper's Table 3 for the curve controller: [offset/2, 10 curvature, speed/50,
    front/50]."""
    return clip(_table3(state))


def curve_features(state: PerceptionState, previous_steer: float) -> np.ndarray:
    """Ours, the richer observation (an ablation of the paper's): [offset/2, 10 curvature,
    speed/50, front/50, heading error, wp 6 m, wp 12 m, last steer]."""
    return clip(
        [
            *_table3(state),
            state.lane.heading_error_rad,
            waypoint_angle(state, 6.0),
            waypoint_angle(state, 12.0),
            previous_steer,
        ]
    )


# the curve controller's observations by name, with their sizes: Table 3's, and ours
CURVE_OBSERVATIONS = {"paper": 4, "ours": 8}


def curve_observation(kind: str, state: PerceptionState, previous_steer: float) -> np.ndarray:
    """The curve controller's observation ``kind`` (``CURVE_OBSERVATIONS``)."""
    if kind == "paper":
        return paper_curve_features(state)
    return curve_features(state, previous_steer)


def observation_of_size(size: int) -> str | None:
    """The curve observation a policy with ``size`` inputs was trained on, or None."""
    return next((k for k, n in CURVE_OBSERVATIONS.items() if n == size), None)


def speed_features(state: PerceptionState, target_kmh: float) -> np.ndarray:
    """The paper's Table 3: [speed/50, target/50, front/50, front-left/30, front-right/30]."""
    return clip(
        [
            state.ego_speed_kmh / 50.0,
            target_kmh / 50.0,
            state.front_distance_m / 50.0,
            state.front_left_distance_m / 30.0,
            state.front_right_distance_m / 30.0,
        ]
    )
