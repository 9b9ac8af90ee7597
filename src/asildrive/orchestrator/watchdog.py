"""The watchdog: bad ticks (invalid or stale input, optionally deadline overruns) counted in a
sliding window. Any bad tick in the last ``window`` ticks degrades the drive; ``minimal_risk_after``
of them (k of the last n) demand a minimal-risk stop. A window, not a run of consecutive ticks:
a value that is bad on every other tick trips it too (10 of 20: within 1 s at 20 Hz), and the
state clears by itself once the bad ticks have left the window (1 s after the last one)."""

from __future__ import annotations

from collections import deque

from asildrive.messages import WatchdogState


class Watchdog:
    def __init__(self, minimal_risk_after: int = 10, window: int = 20) -> None:
        if minimal_risk_after < 1:
            raise ValueError("minimal_risk_after must be >= 1 tick")
        if window < minimal_risk_after:
            raise ValueError("window must be >= minimal_risk_after ticks")
        self.minimal_risk_after = minimal_risk_after
        self.window = window
        self._recent: deque[bool] = deque(maxlen=window)
        self.bad_ticks = 0  # bad ticks in the window

    def update(self, bad: bool) -> WatchdogState:
        """Feed one tick; the state after it."""
        if len(self._recent) == self.window and self._recent[0]:
            self.bad_ticks -= 1
        self._recent.append(bad)
        self.bad_ticks += bad
        if self.bad_ticks == 0:
            return WatchdogState.OK
        if self.bad_ticks >= self.minimal_risk_after:
            return WatchdogState.MINIMAL_RISK
        return WatchdogState.DEGRADED

    def reset(self) -> None:
        self._recent.clear()
        self.bad_ticks = 0
