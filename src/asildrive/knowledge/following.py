"""The constant time-gap following policy, shared by the Planning agent and the knowledge base.

The policy keeps ``desired gap = standstill + time_gap * v`` to the vehicle ahead. Solved for
the speed, the largest speed that the current gap allows is
``v = max(0, (gap - standstill) / time_gap)``. Gaps in metres, time gaps in seconds, the
speeds that cross this module's boundary in km/h (see :mod:`asildrive.messages`).
"""

from __future__ import annotations

import math

from asildrive.numeric import finite_or, mps_to_kmh


def _valid(gap_m: float, standstill_m: float, time_gap_s: float) -> bool:
    finite = math.isfinite(gap_m) and math.isfinite(standstill_m) and math.isfinite(time_gap_s)
    return finite and time_gap_s > 0.0


def time_gap_speed_kmh(gap_m: float, standstill_m: float, time_gap_s: float) -> float:
    """Speed (km/h) at which ``gap_m`` is exactly the desired time gap: ``max(0, (gap - s0) / T)``.

    Total and conservative: a non-finite input or result, or a time gap <= 0 s, gives 0 km/h.
    """
    if not _valid(gap_m, standstill_m, time_gap_s):
        return 0.0
    speed_kmh = mps_to_kmh(max(0.0, (gap_m - standstill_m) / time_gap_s))
    return finite_or(speed_kmh, 0.0)  # an absurd gap can overflow to inf
