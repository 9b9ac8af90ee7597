"""Bench2Drive comfort with nuPlan bounds, on hand-made trajectories at 20 Hz."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asildrive.evaluation.leaderboard.comfort import comfort

DT = 0.05  # our ticks, 20 Hz


def test_smooth_constant_speed_drive_is_comfortable() -> None:
    t = np.arange(400) * DT  # 20 s -> 200 samples at 10 Hz -> 10 windows
    heading = 0.3
    x, y = 10.0 * t * np.cos(heading), 10.0 * t * np.sin(heading)
    result = comfort(t, x, y, np.full_like(t, heading))
    assert result.windows == 10
    assert result.share == 1.0
    assert all(v == 1.0 for v in result.per_bound.values())


def test_a_hard_brake_window_is_not_comfortable() -> None:
    t = np.arange(320) * DT  # 16 s -> 8 windows of 2 s
    v0, brake = 16.0, -8.0
    x = np.where(t < 4.0, v0 * t, 0.0)
    tb = np.clip(t - 4.0, 0.0, 2.0)  # -8 m/s^2 from 4 s, stopped at 6 s
    x = np.where(t >= 4.0, v0 * 4.0 + v0 * tb + 0.5 * brake * tb**2, x)
    result = comfort(t, x, np.zeros_like(t), np.zeros_like(t))
    assert result.windows == 8
    assert result.share == pytest.approx(7 / 8)
    assert result.per_bound["lon_acceleration"] == pytest.approx(7 / 8)
    assert result.per_bound["yaw_rate"] == 1.0


def circle(radius: float, speed: float) -> tuple[np.ndarray, ...]:
    t = np.arange(200) * DT
    a = speed / radius * t
    return t, radius * np.sin(a), radius * (1 - np.cos(a)), a


def test_lateral_acceleration_on_a_circle() -> None:
    gentle = comfort(*circle(20.0, 8.0))  # 3.2 m/s^2, 0.4 rad/s
    assert gentle.share == 1.0
    tight = comfort(*circle(10.0, 8.0))  # 6.4 m/s^2 > 4.89; 0.8 rad/s < 0.95
    assert tight.share == 0.0
    assert tight.per_bound["lat_acceleration"] == 0.0
    assert tight.per_bound["yaw_rate"] == 1.0
    assert tight.per_bound["lon_acceleration"] == 1.0


def test_heading_wrap_is_unwrapped() -> None:
    t, x, y, a = circle(20.0, 8.0)
    wrapped = (a + math.pi) % (2 * math.pi) - math.pi
    assert comfort(t, x, y, wrapped + 3.0).share == 1.0


def test_too_short_episode_has_no_window() -> None:
    t = np.arange(6) * DT
    result = comfort(t, t, t, t)
    assert result.windows == 0 and math.isnan(result.share)
