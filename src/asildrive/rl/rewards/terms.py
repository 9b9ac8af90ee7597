"""Reward terms for the curve-steering controller (paper, Appendix B).

Every term is a pure function of a :class:`StepContext` and its own parameters, returns a signed
value (penalties negative, rewards positive) and belongs to exactly one of the five groups the
LLM adjusts: ``lane_keeping``, ``smoothness``, ``curve_tracking``, ``safety``, ``progress``.
A version (YAML) picks terms, their weights and parameters, and a weight per group; the reward
of a step is ``sum(group_weight[g] * weight * term(ctx, **params))``.

Conventions: ``steer`` > 0 turns right (CARLA); ``wp_angle_*_rad`` > 0 means the waypoint at that
lookahead lies to the left of the heading, so the feed-forward steering towards it is negative.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

from asildrive.control.vehicle import steer_from_curvature
from asildrive.defaults import AXLE_TO_BUMPER_M

GROUPS = ("lane_keeping", "smoothness", "curve_tracking", "safety", "progress")


@dataclasses.dataclass(frozen=True, slots=True)
class StepContext:
    """What one control step of the curve controller looked like."""

    lane_error_m: float  # |centre offset|
    heading_error_rad: float  # |heading error|
    steer: float  # this step's command, [-1, 1], > 0 right
    steer_prev: float
    steer_prev2: float
    sign_change_rate: float  # share of steer sign changes over the recent window, [0, 1]
    is_curve: bool
    curvature_1pm: float  # > 0 left
    wp_angle_6_rad: float  # angle to the path point 6 m ahead, > 0 left
    wp_angle_12_rad: float  # ... 12 m ahead
    progress_m: float  # path distance gained this step
    collided: bool = False
    off_road: bool = False


def huber(x: float, delta: float) -> float:
    """Quadratic within ``delta``, linear beyond (slope-continuous)."""
    a = abs(x)
    return 0.5 * a * a if a <= delta else delta * (a - 0.5 * delta)


def _sign_change(a: float, b: float) -> bool:
    return a * b < 0.0


# --- lane_keeping --------------------------------------------------------------------------


def lane_linear(c: StepContext) -> float:
    """V0: -|lane error| (m)."""
    return -c.lane_error_m


def lane_quadratic(c: StepContext) -> float:
    """V1: -lane_error^2."""
    return -(c.lane_error_m**2)


def lane_huber_capped(c: StepContext, max_lane: float = 2.0) -> float:
    """V2: the lane penalty capped with the Huber loss, ``delta = max_lane``: quadratic
    (``e^2 / 2``) inside it, linear beyond, so its slope never exceeds ``max_lane`` (the Huber
    loss caps the gradient, the error clipped to +-delta)."""
    return -huber(c.lane_error_m, max_lane)


def lane_two_stage(
    c: StepContext, delta: float = 0.5, hinge_at: float = 0.5, hinge_slope: float = 2.0
) -> float:
    """V3: the Huber loss near the centre (``delta``) plus a boundary hinge of slope
    ``hinge_slope`` per metre beyond ``hinge_at`` (m)."""
    hinge = hinge_slope * max(c.lane_error_m - hinge_at, 0.0)
    return -(huber(c.lane_error_m, delta) + hinge)


# --- smoothness ----------------------------------------------------------------------------


def steer_change(c: StepContext) -> float:
    """V0: steering discontinuity, -|steer - steer_prev|."""
    return -abs(c.steer - c.steer_prev)


def oscillation_curve_weighted(c: StepContext, curve_weight: float = 2.0) -> float:
    """V1: -1 per steer sign change, ``curve_weight`` times that in a curve."""
    changed = _sign_change(c.steer, c.steer_prev)
    return -(curve_weight if c.is_curve else 1.0) * float(changed)


def jerk(c: StepContext) -> float:
    """V1: -|second difference of steer|."""
    return -abs(c.steer - 2.0 * c.steer_prev + c.steer_prev2)


def jerk_capped(c: StepContext, max_jerk: float = 0.5) -> float:
    """V2: the jerk penalty capped with the Huber loss, ``delta = max_jerk``."""
    return -huber(c.steer - 2.0 * c.steer_prev + c.steer_prev2, max_jerk)


def oscillation_rate(
    c: StepContext, max_oscillation: float = 1.0, curve_weight: float = 1.5
) -> float:
    """V2: the oscillation as a bounded rate, the recent share of steer sign changes in [0, 1],
    ``curve_weight`` times heavier in curves (V1's stronger weighting kept), capped with the
    Huber loss, ``delta = max_oscillation``."""
    weight = curve_weight if c.is_curve else 1.0
    return -huber(weight * c.sign_change_rate, max_oscillation)


def action_derivative(c: StepContext, deadband: float = 0.05, max_jerk: float = 0.5) -> float:
    """V3: penalise only true instability: second differences beyond a dead band."""
    j = abs(c.steer - 2.0 * c.steer_prev + c.steer_prev2)
    return -min(max(j - deadband, 0.0), max_jerk)


# --- curve_tracking ------------------------------------------------------------------------


def anticipation(c: StepContext, lookahead_m: float = 12.0) -> float:
    """V1: curve anticipation, heading towards the far waypoint: ``cos(angle) - 1``, 0 when
    the car points at it, down to -2 pointing away (no constant part: a per-step payment for
    merely driving on would drown the signal)."""
    angle = c.wp_angle_12_rad if lookahead_m >= 9.0 else c.wp_angle_6_rad
    return math.cos(angle) - 1.0


def _adaptive(c: StepContext, sharp_curvature: float) -> tuple[float, float]:
    """The curvature-adaptive lookahead (m) and the waypoint angle there: 6 m in sharp bends,
    12 m else."""
    if abs(c.curvature_1pm) >= sharp_curvature:
        return 6.0, c.wp_angle_6_rad
    return 12.0, c.wp_angle_12_rad


def _adaptive_angle(c: StepContext, sharp_curvature: float) -> float:
    """The waypoint angle at the curvature-adaptive lookahead."""
    return _adaptive(c, sharp_curvature)[1]


def anticipation_adaptive(c: StepContext, sharp_curvature: float = 0.03) -> float:
    """V2: the anticipation at the curvature-adaptive lookahead (6 m where ``|k| >=
    sharp_curvature`` 1/m, 12 m else)."""
    return math.cos(_adaptive_angle(c, sharp_curvature)) - 1.0


def _curve_progress(c: StepContext, min_progress_m: float) -> bool:
    """A curve step that kept making progress and did not end the episode."""
    alive = not (c.collided or c.off_road)
    return c.is_curve and alive and c.progress_m >= min_progress_m


def curve_survival(c: StepContext, bonus: float = 0.05, min_progress_m: float = 0.05) -> float:
    """V2: the curve-survival bonus, per curve step that keeps progressing (at least
    ``min_progress_m`` a step) without failure."""
    return bonus if _curve_progress(c, min_progress_m) else 0.0


def curvature_consistency(c: StepContext, sharp_curvature: float = 0.03) -> float:
    """V3: -|steer - feed-forward target|, the target the pure-pursuit steer (Coulter 1992)
    whose arc takes the rear axle through the adaptive-lookahead waypoint (6 m or 12 m ahead at
    its angle; the car's wheelbase and steering lock). Ours: the paper names "a feed-forward
    steering target from the waypoint angle" without its law, and where the rear axle sits:
    the angle is measured from the ego's centre (the lane geometry's point), and the axle is
    taken ``AXLE_TO_BUMPER_M`` (3.8 m) behind it. Of 0, 1.45 m (the true centre-to-axle) and
    3.8 m this keeps the stack's lane-tracking PID closest in the curves of three held-out
    worlds (mean |steer - target| 0.051, 0.027, 0.012): the lane's curvature is the bend's
    ahead, which the PID steers into gradually. A fixed gain of 2 on the angle was 0.18-0.38
    off and paid V3 -0.21 a curve step for driving well, more than its progress earned."""
    ahead, angle = _adaptive(c, sharp_curvature)
    return -abs(c.steer - pursuit_steer(angle, ahead))


def pursuit_steer(angle_rad: float, ahead_m: float) -> float:
    """The normalised steer (> 0 right, within [-1, 1]) whose arc takes the rear axle, taken
    ``AXLE_TO_BUMPER_M`` behind the point the angle is measured from, through the point
    ``ahead_m`` ahead of that one at ``angle_rad`` (> 0 left) off the heading."""
    x = AXLE_TO_BUMPER_M + ahead_m * math.cos(angle_rad)
    y = ahead_m * math.sin(angle_rad)
    return steer_from_curvature(2.0 * y / (x * x + y * y))


def counter_steer(c: StepContext, threshold_deg: float = 10.0) -> float:
    """V3: -1 when steering away from a waypoint more than ``threshold_deg`` off the heading."""
    angle = c.wp_angle_12_rad
    if abs(math.degrees(angle)) <= threshold_deg:
        return 0.0
    return -1.0 if c.steer * angle > 0.0 else 0.0  # same signs: steering away from it


def heading_alignment_curve_weighted(c: StepContext, curve_weight: float = 2.0) -> float:
    """V3: heading alignment, ``cos(heading error) - 1`` (0 aligned), ``curve_weight`` times
    heavier in curves."""
    return (curve_weight if c.is_curve else 1.0) * (math.cos(c.heading_error_rad) - 1.0)


def survival_gated(
    c: StepContext,
    bonus: float = 0.05,
    max_lane: float = 0.35,
    max_heading: float = 0.3,
    min_progress_m: float = 0.05,
) -> float:
    """V3: the curve-survival bonus, now only while the lane error is below ``max_lane`` (m)
    and the heading error below ``max_heading`` (rad)."""
    ok = c.lane_error_m < max_lane and c.heading_error_rad < max_heading
    return bonus if ok and _curve_progress(c, min_progress_m) else 0.0


# --- safety --------------------------------------------------------------------------------


def terminal_failure(c: StepContext, collision: float = 100.0, off_road: float = 100.0) -> float:
    """All versions: a large penalty on collision or leaving the road (the episode ends)."""
    return -(collision * c.collided + off_road * c.off_road)


# --- progress ------------------------------------------------------------------------------


def progress(c: StepContext, per_m: float = 1.0) -> float:
    """V0-V2: path metres gained this step."""
    return per_m * c.progress_m


def progress_gated(c: StepContext, per_m: float = 1.0, k: float = 2.0) -> float:
    """V3: progress x exp(-k (lane error + heading error)): no progress reward for bad tracking."""
    return per_m * c.progress_m * math.exp(-k * (c.lane_error_m + c.heading_error_rad))


Term = Callable[..., float]

TERMS: dict[str, tuple[str, Term]] = {
    "lane_linear": ("lane_keeping", lane_linear),
    "lane_quadratic": ("lane_keeping", lane_quadratic),
    "lane_huber_capped": ("lane_keeping", lane_huber_capped),
    "lane_two_stage": ("lane_keeping", lane_two_stage),
    "steer_change": ("smoothness", steer_change),
    "oscillation_curve_weighted": ("smoothness", oscillation_curve_weighted),
    "jerk": ("smoothness", jerk),
    "jerk_capped": ("smoothness", jerk_capped),
    "oscillation_rate": ("smoothness", oscillation_rate),
    "action_derivative": ("smoothness", action_derivative),
    "anticipation": ("curve_tracking", anticipation),
    "anticipation_adaptive": ("curve_tracking", anticipation_adaptive),
    "curve_survival": ("curve_tracking", curve_survival),
    "curvature_consistency": ("curve_tracking", curvature_consistency),
    "counter_steer": ("curve_tracking", counter_steer),
    "heading_alignment_curve_weighted": ("curve_tracking", heading_alignment_curve_weighted),
    "survival_gated": ("curve_tracking", survival_gated),
    "terminal_failure": ("safety", terminal_failure),
    "progress": ("progress", progress),
    "progress_gated": ("progress", progress_gated),
}
