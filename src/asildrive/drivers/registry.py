"""Drivers by name: ``--driver NAME`` and ``asildrive drivers``.

Each entry builds a fresh driver from keyword options: the CLI passes ``strategy`` and
``policies`` (the stack's); a driver that has no use for them accepts and ignores them. A new
driver is a module in ``drivers/`` and one :func:`register` call here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from asildrive.drivers.base import Driver
from asildrive.drivers.stack import StackConfig, StackDriver
from asildrive.errors import UserError


class UnknownDriverError(UserError):
    """A driver name that is not registered: one line with the valid choices."""

    def __init__(self, name: str) -> None:
        super().__init__(f"unknown driver {name!r} (choose from: {', '.join(DRIVERS)})")


@dataclasses.dataclass(frozen=True)
class DriverEntry:
    build: Callable[..., Driver]
    summary: str  # one line for ``asildrive drivers``


DRIVERS: dict[str, DriverEntry] = {}


def register(name: str, build: Callable[..., Driver], summary: str) -> None:
    DRIVERS[name] = DriverEntry(build, summary)


def make_driver(name: str, **options: Any) -> Driver:
    """A fresh driver by its registry name."""
    entry = DRIVERS.get(name)
    if entry is None:
        raise UnknownDriverError(name)
    return entry.build(**options)


def _stack(strategy: str = "base", policies: Any = None) -> Driver:
    return StackDriver(StackConfig(strategy=strategy, policies=policies), name="stack")


def _stack_no_rules(strategy: str = "base", policies: Any = None) -> Driver:
    config = StackConfig(strategy=strategy, rules=False, policies=policies)
    return StackDriver(config, name="stack_no_rules")


register(
    "stack",
    _stack,
    "the paper's stack: four agents, orchestrator, control strategy (--strategy), rules on",
)
register(
    "stack_no_rules",
    _stack_no_rules,
    "the same stack with the common-sense rule base switched off (the rules ablation)",
)
register(
    "stack-no-rules",
    lambda strategy="base", policies=None: StackDriver(
        StackConfig(strategy=strategy, rules=False, policies=policies), name="stack-no-rules"
    ),
    "stack_no_rules under the benchmark's spelling",
)


class MissingPoliciesError(UserError):
    """A strategy driver whose PPO policies cannot be loaded: it would drive as the base stack."""


def _stack_with(strategy_name: str) -> Callable[..., Driver]:
    def build(strategy: str = "base", policies: Any = None) -> Driver:
        from asildrive.control.registry import make_strategy

        missing = getattr(make_strategy(strategy_name, policies=policies), "warnings", ())
        if missing:  # the strategy would fall back to PID: a comparison of base with base
            raise MissingPoliciesError(
                f"driver stack-{strategy_name} needs its PPO policies: {'; '.join(missing)} "
                "(give --policies DIR, a folder with curve/ and speed/ of 'asildrive train')"
            )
        config = StackConfig(strategy=strategy_name, policies=policies)
        return StackDriver(config, name=f"stack-{strategy_name}")

    return build


for _strategy in ("curve", "speed", "hybrid"):  # the benchmark compares strategies by driver
    register(
        f"stack-{_strategy}",
        _stack_with(_strategy),
        f"the stack with the {_strategy} control strategy (the PPO policies of --policies)",
    )


def _behavior(profile: str) -> Callable[..., Driver]:
    def build(strategy: str = "base", policies: Any = None) -> Driver:
        from asildrive.drivers.baselines.behavior import BehaviorDriver

        return BehaviorDriver(profile)

    return build


for _profile in ("cautious", "normal", "aggressive"):
    register(
        f"behavior-{_profile}",
        _behavior(_profile),
        f"CARLA's BehaviorAgent, {_profile} profile (a baseline; ignores stop signs, as published)",
    )


def _rl_only(strategy: str = "base", policies: Any = None) -> Driver:
    from asildrive.drivers.rl_only import RlOnlyDriver

    return RlOnlyDriver(policies)


register(
    "rl-only",
    _rl_only,
    "the PPO curve and speed policies alone (--policies), no agents, no rules; clamp on",
)


def _pdm_lite(strategy: str = "base", policies: Any = None) -> Driver:
    from asildrive.drivers.baselines.pdm_lite import PdmLiteDriver

    return PdmLiteDriver()


def _idm(strategy: str = "base", policies: Any = None) -> Driver:
    from asildrive.drivers.baselines.idm import IdmDriver

    return IdmDriver()


register(
    "pdm-lite",
    _pdm_lite,
    "PDM-Lite, the CARLA Leaderboard 2.0 rule expert: forecast boxes + IDM (a baseline)",
)
register("idm", _idm, "nuPlan's IDM planner on the route, its baseline of record (a baseline)")
