from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from asildrive.knowledge.following import time_gap_speed_kmh


def test_time_gap_law_hand_computed() -> None:
    # (24 m - 4 m) / 2 s = 10 m/s = 36 km/h
    assert time_gap_speed_kmh(24.0, 4.0, 2.0) == pytest.approx(36.0)
    # (13 m - 4 m) / 1.5 s = 6 m/s = 21.6 km/h
    assert time_gap_speed_kmh(13.0, 4.0, 1.5) == pytest.approx(21.6)


@pytest.mark.parametrize("gap_m", [4.0, 3.0, 0.0, -5.0])
def test_no_speed_inside_the_standstill_gap(gap_m: float) -> None:
    assert time_gap_speed_kmh(gap_m, 4.0, 2.0) == 0.0


@pytest.mark.parametrize(
    ("gap_m", "standstill_m", "time_gap_s"),
    [
        (math.nan, 4.0, 2.0),
        (math.inf, 4.0, 2.0),
        (24.0, math.nan, 2.0),
        (24.0, 4.0, math.nan),
        (24.0, 4.0, 0.0),
        (24.0, 4.0, -1.0),
        (1e308, -1e308, 1e-300),  # overflows to inf
    ],
)
def test_invalid_inputs_give_zero(gap_m: float, standstill_m: float, time_gap_s: float) -> None:
    assert time_gap_speed_kmh(gap_m, standstill_m, time_gap_s) == 0.0


@given(st.floats(), st.floats(), st.floats())
def test_always_finite_and_non_negative(gap: float, standstill: float, time_gap: float) -> None:
    speed = time_gap_speed_kmh(gap, standstill, time_gap)
    assert math.isfinite(speed)
    assert speed >= 0.0
