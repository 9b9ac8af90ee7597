"""Bench2Drive's comfort ("Driving Smoothness") with nuPlan's bounds, from poses.

Source: ``tools/efficiency_smoothness_benchmark.py`` of ``Thinklab-SJTU/Bench2Drive`` at
``7ec25d1c9f7522d923ce5f3420986cef1cb2d956`` (``seg_compute_comfort_metric``,
``compute_comfort_metric``): 10 Hz samples (``time_interval = 0.1``) cut in non-overlapping
20-sample windows (``per_step = 20``; a shorter trailing window is skipped, an episode of 20
samples or fewer is one window); in each, Savitzky-Golay filters of window 7 and order 2
(``window_size = min(7, n)``, ``poly_order = 2``); a window is comfortable when all six
quantities stay strictly inside their bounds; the score is the share of comfortable windows.

Bounds: nuPlan's ``nuplan/planning/script/config/common/simulation_metric/low_level/
ego_*_statistics.yaml`` (``motional/nuplan-devkit`` ``e9241677997dd86bfc0bcd44817ab04fe631405b``),
the same numbers Bench2Drive copies.

Derivatives as nuPlan's ``approximate_derivatives`` (``nuplan/planning/metrics/utils/
state_extractors.py``): ``savgol_filter(..., deriv=d, delta=mean(dt))``, scipy's default
``mode='interp'``; yaw rate ``deriv=1`` of the unwrapped heading, yaw acceleration ``deriv=2``
with ``poly_order=3`` (``ego_yaw_acceleration.py``), jerk ``deriv=1`` of the acceleration's
magnitude, longitudinal jerk ``deriv=1`` of the longitudinal acceleration. (Bench2Drive's yaw
"acceleration" omits ``deriv``; we follow nuPlan there.)

Ours: both sources read the simulator's acceleration vector; we only have poses, so the world
acceleration is the second Savitzky-Golay derivative of x and y (window 7, order 2), projected
on the heading (longitudinal) and its left normal (lateral), then filtered as Bench2Drive does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import savgol_filter

# name: (min, max), strict; nuPlan ego_*_statistics.yaml (e9241677).
BOUNDS: dict[str, tuple[float, float]] = {
    "lon_acceleration": (-4.05, 2.40),  # ego_lon_acceleration: min_lon_accel, max_lon_accel
    "lat_acceleration": (-4.89, 4.89),  # ego_lat_acceleration: max_abs_lat_accel
    "jerk": (-8.37, 8.37),  # ego_jerk: max_abs_mag_jerk
    "lon_jerk": (-4.13, 4.13),  # ego_lon_jerk: max_abs_lon_jerk
    "yaw_rate": (-0.95, 0.95),  # ego_yaw_rate: max_abs_yaw_rate
    "yaw_acceleration": (-1.93, 1.93),  # ego_yaw_acceleration: max_abs_yaw_accel
}
WINDOW_SAMPLES = 20  # Bench2Drive per_step, at 10 Hz
FILTER_WINDOW = 7  # Bench2Drive window_size
POLY_ORDER = 2  # Bench2Drive poly_order
YAW_ACC_POLY_ORDER = 3  # nuPlan ego_yaw_acceleration.py: {'deriv_order': 2, 'poly_order': 3}
DECIMATE = 2  # ours: our 20 Hz ticks -> 10 Hz, every second tick


@dataclass(frozen=True)
class Comfort:
    """``share``: comfortable windows / windows (NaN with no window); ``per_bound``: the share
    of windows inside each bound alone."""

    share: float
    windows: int
    per_bound: dict[str, float]


def _sg(y: np.ndarray, window: int, order: int, deriv: int = 0, delta: float = 1.0) -> np.ndarray:
    return savgol_filter(y, window_length=window, polyorder=order, deriv=deriv, delta=delta)


def window_quantities(
    t_s: np.ndarray, x: np.ndarray, y: np.ndarray, yaw: np.ndarray
) -> dict[str, np.ndarray]:
    """The six quantities over one window of 10 Hz samples (at least 4)."""
    n = len(t_s)
    w = min(FILTER_WINDOW, n)  # Bench2Drive: window_size = min(window_size, len(acceleration))
    dt = float(np.mean(np.diff(t_s)))
    ax = _sg(x, w, POLY_ORDER, deriv=2, delta=dt)
    ay = _sg(y, w, POLY_ORDER, deriv=2, delta=dt)
    heading = np.unwrap(yaw)
    lon = ax * np.cos(heading) + ay * np.sin(heading)
    lat = -ax * np.sin(heading) + ay * np.cos(heading)
    lon_acc = _sg(lon, w, POLY_ORDER)
    magnitude = _sg(np.hypot(ax, ay), w, POLY_ORDER)
    return {
        "lon_acceleration": lon_acc,
        "lat_acceleration": _sg(lat, w, POLY_ORDER),
        "jerk": _sg(magnitude, w, POLY_ORDER, deriv=1, delta=dt),
        "lon_jerk": _sg(lon_acc, w, POLY_ORDER, deriv=1, delta=dt),
        "yaw_rate": _sg(heading, w, POLY_ORDER, deriv=1, delta=dt),
        "yaw_acceleration": _sg(heading, w, YAW_ACC_POLY_ORDER, deriv=2, delta=dt),
    }


def _inside(values: dict[str, np.ndarray]) -> dict[str, bool]:
    return {k: bool(np.all((v > BOUNDS[k][0]) & (v < BOUNDS[k][1]))) for k, v in values.items()}


def comfort(t_s: np.ndarray, x: np.ndarray, y: np.ndarray, yaw: np.ndarray) -> Comfort:
    """Comfort of one episode from its ticks (20 Hz, every second one kept): time [s],
    position [m], heading [rad]. Fewer than 4 samples at 10 Hz give no window (ours: the
    order-3 yaw filter needs 4)."""
    cols = [np.asarray(a, dtype=float)[::DECIMATE] for a in (t_s, x, y, yaw)]
    n = len(cols[0])
    if any(len(c) != n for c in cols):
        raise ValueError("t_s, x, y and yaw must have the same length")
    if n <= WINDOW_SAMPLES:
        starts = [0] if n >= YAW_ACC_POLY_ORDER + 1 else []
    else:
        starts = list(range(0, n - WINDOW_SAMPLES + 1, WINDOW_SAMPLES))
    results = [
        _inside(window_quantities(*(c[s : s + WINDOW_SAMPLES] for c in cols))) for s in starts
    ]
    if not results:
        return Comfort(float("nan"), 0, {k: float("nan") for k in BOUNDS})
    per_bound = {k: sum(r[k] for r in results) / len(results) for k in BOUNDS}
    share = sum(all(r.values()) for r in results) / len(results)
    return Comfort(share, len(results), per_bound)
