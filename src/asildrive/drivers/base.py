"""The driver slot: whatever turns a perception state and a route into a decision and a command.

The decision stack (agents + orchestrator + control strategy) is one driver; a baseline (a rule
cascade, an RL-only policy) is another. The episode loop runs any of them the same way, and a
driver that is not the stack still fills a :class:`Decision` (its target, stop flag and
reasoning; ``decided_by`` = driver; safe state and ODD status not assessed), so every tick of
every driver's trace can be explained.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

from asildrive.messages import (
    Asil,
    ControlCommand,
    DecidedBy,
    Decision,
    DrivingMode,
    OddStatus,
    PerceptionState,
    Recommendation,
    RouteView,
    SafeState,
    Turn,
)


class Driver(Protocol):
    """One driving policy. ``name`` is its registry name (in meta.json and the trace);
    ``config`` its settings as plain JSON data (meta.json)."""

    name: str
    config: Mapping[str, Any]

    def reset(self, seed: int) -> None:
        """A new episode with this seed: forget every memory; the same seed replays exactly."""
        ...

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        """One tick. The command must be finite and in range for any input."""
        ...


def driver_decision(
    driver: str,
    state: PerceptionState,
    tick: int,
    *,
    target_speed_kmh: float,
    stop: bool,
    reasoning: tuple[str, ...],
    turn: Turn = Turn.LANE_FOLLOW,
    mode: DrivingMode = DrivingMode.NORMAL,
) -> Decision:
    """The Decision of a driver that is not the stack: its advice as one QM recommendation."""
    advice = Recommendation(
        agent=driver,
        asil=Asil.QM,
        target_speed_kmh=0.0 if stop else max(target_speed_kmh, 0.0),
        stop=stop,
        mode=mode,
        reasoning=reasoning,
        turn=turn,
    )
    return Decision(
        tick=tick,
        timestamp_s=state.timestamp_s,
        target_speed_kmh=advice.target_speed_kmh,
        steering_offset_m=0.0,
        stop=stop,
        mode=mode,
        turn=turn,
        safe_state=SafeState.NOT_ASSESSED,
        odd_status=OddStatus.NOT_ASSESSED,
        decided_by=DecidedBy.DRIVER,
        recommendations=(advice,),
    )
