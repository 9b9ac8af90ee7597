"""Small numeric guards shared by the runtime: nothing non-finite leaves a guarded function."""

from __future__ import annotations

import math

KMH_PER_MPS = 3.6
GRAVITY_MPS2 = 9.81
# Thresholds compare with this tolerance, so a value that is the threshold in exact arithmetic
# (0.5 * 0.9 + 0.15 + 0.1 = 0.7) is on the threshold, not past it (0.7000000000000001).
THRESHOLD_TOLERANCE = 1e-9


def exceeds(value: float, threshold: float) -> bool:
    """``value > threshold`` beyond the tolerance (False for NaN)."""
    return value > threshold + THRESHOLD_TOLERANCE


def below(value: float, threshold: float) -> bool:
    """``value < threshold`` beyond the tolerance (False for NaN)."""
    return value < threshold - THRESHOLD_TOLERANCE


def finite_or(value: float, default: float) -> float:
    """``value`` if it is a finite number, else ``default``."""
    try:
        return value if math.isfinite(value) else default
    except TypeError:
        return default


def clamp(value: float, low: float, high: float) -> float:
    """``value`` limited to [low, high]; NaN maps to ``low`` (the conservative end)."""
    if value != value:  # NaN
        return low
    return low if value < low else high if value > high else value


def kmh_to_mps(speed_kmh: float) -> float:
    return speed_kmh / KMH_PER_MPS


def mps_to_kmh(speed_mps: float) -> float:
    return speed_mps * KMH_PER_MPS


def percentile(sorted_values: list[float], q: float) -> float:
    """Nearest-rank percentile of an ascending list (q in [0, 100])."""
    if not sorted_values:
        return float("nan")
    rank = max(1, min(len(sorted_values), round(q / 100.0 * len(sorted_values) + 0.5)))
    return sorted_values[rank - 1]
