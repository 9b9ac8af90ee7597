"""The fog rules read the fog near the car (issue 16): CARLA's ClearNight and WetNight have
fog density 60 from 75 m on, which left every night tick at half speed and out of the ODD's
weather while the headlights saw 70 m."""

from __future__ import annotations

import pytest

from asildrive.knowledge.rules import default_engine
from asildrive.messages import PerceptionState, Visibility
from asildrive.world.weather import preset, visibility_range_m


def _fired(name: str) -> set[int]:
    w = preset(name)
    state = PerceptionState(
        environment=w.to_environment(), visibility=Visibility(range_m=visibility_range_m(w))
    )
    return {t.rule_id for t in default_engine().evaluate(state).triggered}


@pytest.mark.parametrize("name", ["ClearNight", "WetNight"])
def test_fog_beyond_50_m_fires_no_fog_rule(name: str) -> None:
    fired = _fired(name)
    assert not fired & {60, 61, 107}, sorted(fired)
    assert 100 in fired  # the night rule still does


@pytest.mark.parametrize("name", ["CloudyNight", "HardRainNight"])
def test_fog_from_the_car_on_still_fires_them(name: str) -> None:
    assert {60, 61, 107} <= _fired(name)
