"""The background for the minimum speed (``oracles.background_speeds``): as the source's
``MinimumSpeedRouteTest``, every background vehicle near the ego counts, standing or moving."""

from __future__ import annotations

from types import SimpleNamespace

from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState
from asildrive.world.oracles import BACKGROUND_RADIUS_M, background_speeds


def _actor(name: str, x: float, speed: float, **kw) -> ActorState:
    kind = kw.pop("kind", ObjectClass.VEHICLE)
    return ActorState(name, kind, x, 0.0, 0.0, speed, 4.5, 1.9, **kw)


def test_standing_background_vehicles_count_parked_scripted_far_and_walkers_do_not() -> None:
    actors = (
        _actor("moving", 10.0, 8.0),
        _actor("waiting at a light", 20.0, 0.0),
        _actor("parked", 5.0, 0.0, parked=True),
        _actor("hazard", 6.0, 3.0, scripted=True),
        _actor("far", BACKGROUND_RADIUS_M + 1.0, 9.0),
        _actor("walker", 3.0, 1.4, kind=ObjectClass.PEDESTRIAN),
    )
    obs = SimpleNamespace(ego=SimpleNamespace(x=0.0, y=0.0), actors=actors)
    assert sorted(background_speeds(obs)) == [0.0, 8.0]
