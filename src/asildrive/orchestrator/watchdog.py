"""The watchdog: consecutive bad ticks (invalid or stale input, optionally deadline overruns)
first degrade the drive and, after ``minimal_risk_after`` ticks, demand a minimal-risk stop."""

from __future__ import annotations

from asildrive.messages import WatchdogState


class Watchdog:
    def __init__(self, minimal_risk_after: int = 10) -> None:
        if minimal_risk_after < 1:
            raise ValueError("minimal_risk_after must be >= 1 tick")
        self.minimal_risk_after = minimal_risk_after
        self.bad_ticks = 0

    def update(self, bad: bool) -> WatchdogState:
        """Feed one tick; the state after it."""
        self.bad_ticks = self.bad_ticks + 1 if bad else 0
        if self.bad_ticks == 0:
            return WatchdogState.OK
        if self.bad_ticks >= self.minimal_risk_after:
            return WatchdogState.MINIMAL_RISK
        return WatchdogState.DEGRADED

    def reset(self) -> None:
        self.bad_ticks = 0
