"""Series extraction: infinite TTC clipped, missing values NaN, runs of True."""

from __future__ import annotations

import math

import numpy as np

from asildrive.report.series import TTC_CLIP_S, runs, series


def _tick(ttc: float | None, share: float = 0.5) -> dict:
    safety = {
        "agent": "safety",
        "metrics": {"ttc_s": ttc, "holistic_risk": 0.2, "r_collision": 0.1},
    }
    return {
        "t": 0.0,
        "tick": 0,
        "ego": {"speed_mps": 10.0},
        "decision": {
            "recommendations": [safety],
            "stop": True,
            "target_speed_kmh": 0.0,
            "weights": [{"agent": "safety", "share": share}],
        },
    }


def test_infinite_ttc_is_the_clip_and_large_ttc_is_clipped() -> None:
    s = series([_tick(None), _tick(42.0), _tick(2.5)])
    assert list(s.ttc_s) == [TTC_CLIP_S, TTC_CLIP_S, 2.5]
    assert s.speed_kmh[0] == 36.0
    assert s.stop.all()


def test_missing_parts_become_nan() -> None:
    s = series([{"t": 0.0, "tick": 3, "decision": {}}])
    assert math.isnan(s.ttc_s[0]) and math.isnan(s.holistic_risk[0])
    assert math.isnan(s.shares["planning"][0]) and math.isnan(s.speed_kmh[0])
    assert s.safe_state == ["normal"] and s.rules == [[]]


def test_runs() -> None:
    assert runs(np.array([1, 1, 0, 1, 0, 0, 1], dtype=bool)) == [(0, 2), (3, 1), (6, 1)]
    assert runs(np.zeros(3, dtype=bool)) == []
