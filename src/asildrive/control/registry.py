"""Control strategies by name (``--strategy``): the rows of the paper's Table 2."""

from __future__ import annotations

from collections.abc import Callable

from asildrive.control.rl_strategies import curve_strategy, hybrid_strategy, speed_strategy
from asildrive.control.strategy import BaseStrategy, ControlStrategy
from asildrive.errors import UserError

STRATEGIES: dict[str, Callable[..., ControlStrategy]] = {
    "base": BaseStrategy,
    "curve": curve_strategy,
    "speed": speed_strategy,
    "hybrid": hybrid_strategy,
}


class UnknownStrategyError(UserError):
    """A strategy name that is not in :data:`STRATEGIES`."""

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(f"unknown strategy {name!r} (choose from: {', '.join(STRATEGIES)})")


def make_strategy(name: str, **options: object) -> ControlStrategy:
    """A fresh strategy by its registry name (``base``, ``curve``, ``speed``, ``hybrid``);
    the RL ones take ``policies=`` (the folder of ``asildrive train`` outputs)."""
    factory = STRATEGIES.get(name)
    if factory is None:
        raise UnknownStrategyError(name)
    return factory(**options) if name != "base" else factory()
