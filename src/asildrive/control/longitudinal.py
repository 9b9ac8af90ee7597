"""Longitudinal control: PID on the speed error -> (throttle, brake), plus stop handling.

A stop brakes with the deceleration its remaining distance needs (``Decision.stop_distance_m``,
from the current speed and the friction of the reported wetness, an unknown wetness read as a
wet road), escalating to full; the comfortable ``stop_brake`` is the floor.
"""

from __future__ import annotations

import dataclasses

from asildrive.agents.safety import SafetyConfig, full_brake_decel_mps2
from asildrive.control.pid import PID
from asildrive.messages import Decision, DrivingMode, PerceptionState
from asildrive.numeric import KMH_PER_MPS, clamp, finite_or


@dataclasses.dataclass(frozen=True, slots=True)
class LongitudinalConfig:
    """Pedal values are CARLA's throttle / brake in [0, 1]."""

    kp: float = 0.5  # pedal per m/s of speed error
    ki: float = 0.1  # pedal per m (m/s of error * s)
    kd: float = 0.0  # pedal per m/s^2
    i_limit: float = 0.3  # pedal, bound on the integral term
    max_throttle: float = 0.75  # pedal, as CARLA's LocalPlanner default
    max_brake: float = 0.5  # pedal, while tracking a speed (stops use the values below)
    hysteresis: float = 0.05  # pedal: |u| needed to switch between throttle and brake
    stop_brake: float = 0.5  # pedal, controlled stop at speed (comfortable deceleration)
    slow_speed_kmh: float = 10.0  # km/h, below it the stop brake ramps up to 1.0
    standstill_kmh: float = 0.5  # km/h, at or below it a stop holds brake 1.0
    emergency_brake: float = 1.0  # pedal, DrivingMode.EMERGENCY
    blind_brake: float = 0.3  # pedal, when the ego speed is not finite (no throttle)
    max_speed_kmh: float = 250.0  # km/h, targets are clipped to [0, max_speed_kmh]
    max_valid_speed_kmh: float = 400.0  # km/h, an ego speed outside [0, this] is unknown
    brake_lag_s: float = 0.2  # s, covered at the current speed before the brake acts
    brake_gain: float = 1.25  # the needed deceleration's pedal is raised by this (model error)
    brake_physics: SafetyConfig = dataclasses.field(default_factory=SafetyConfig)  # friction

    def __post_init__(self) -> None:
        pedals = (self.max_throttle, self.max_brake, self.stop_brake, self.blind_brake)
        if not all(0.0 <= v <= 1.0 for v in (*pedals, self.emergency_brake)):
            raise ValueError("pedal values must be in [0, 1]")
        if not 0.0 <= self.standstill_kmh < self.slow_speed_kmh:
            raise ValueError("need 0 <= standstill_kmh < slow_speed_kmh")


class LongitudinalController:
    """Tracks ``decision.target_speed_kmh``; ``decision.stop`` (or a target at standstill) is
    a controlled stop, ``DrivingMode.EMERGENCY`` brakes with ``emergency_brake``."""

    __slots__ = ("_braking", "config", "pid")

    def __init__(self, config: LongitudinalConfig | None = None) -> None:
        self.config = config or LongitudinalConfig()
        c = self.config
        self.pid = PID(
            c.kp,
            c.ki,
            c.kd,
            pos_limit=c.max_throttle,
            neg_limit=-c.max_brake,
            i_limit=c.i_limit,
        )
        self._braking = False

    def stop_brake(self, ego_speed_kmh: float) -> float:
        """Brake of a controlled stop: ``stop_brake`` at speed, ramping to 1.0 at standstill."""
        c = self.config
        if ego_speed_kmh >= c.slow_speed_kmh:
            return c.stop_brake
        if ego_speed_kmh <= c.standstill_kmh:
            return 1.0
        slow = (c.slow_speed_kmh - ego_speed_kmh) / (c.slow_speed_kmh - c.standstill_kmh)
        return c.stop_brake + (1.0 - c.stop_brake) * slow

    def needed_brake(
        self, ego_speed_kmh: float, stop_distance_m: float | None, wetness: float
    ) -> float:
        """The pedal that stops within ``stop_distance_m``: the deceleration ``v^2 / 2 d`` (d
        less what the brake lag covers) over full braking's ``mu g eta``, times ``brake_gain``;
        1.0 when the distance is used up, 0 without one."""
        if stop_distance_m is None:
            return 0.0
        if stop_distance_m != stop_distance_m:  # NaN: unknown room, full brake
            return 1.0
        c = self.config
        v = max(ego_speed_kmh, 0.0) / KMH_PER_MPS
        room = stop_distance_m - v * c.brake_lag_s
        if v <= 0.0:
            return 0.0
        if room <= 0.05:
            return 1.0
        needed = v * v / (2.0 * room)
        pedal = c.brake_gain * needed / full_brake_decel_mps2(wetness, c.brake_physics)
        return clamp(pedal, 0.0, 1.0)

    def update(self, state: PerceptionState, decision: Decision, dt: float) -> tuple[float, float]:
        """(throttle, brake) for this tick (``dt`` in s)."""
        c = self.config
        if decision.mode is DrivingMode.EMERGENCY:
            return self._hold(c.emergency_brake)
        ego = state.ego_speed_kmh
        # A non-finite target counts as 0 km/h: stop rather than guess.
        target = clamp(finite_or(decision.target_speed_kmh, 0.0), 0.0, c.max_speed_kmh)
        stopping = decision.stop or target <= c.standstill_kmh
        if not _known_speed(ego, c.max_valid_speed_kmh):  # no throttle, keep the PID state
            return 0.0, max(c.stop_brake, c.blind_brake) if stopping else c.blind_brake
        if stopping:
            needed = self.needed_brake(ego, decision.stop_distance_m, state.environment.wetness)
            return self._hold(max(self.stop_brake(ego), needed))
        u = self.pid.update((target - ego) / KMH_PER_MPS, dt)
        if self._braking and u > c.hysteresis:
            self._braking = False
        elif not self._braking and u < -c.hysteresis:
            self._braking = True
        return (0.0, max(-u, 0.0)) if self._braking else (max(u, 0.0), 0.0)

    def _hold(self, brake: float) -> tuple[float, float]:
        self.pid.reset()
        self._braking = True
        return 0.0, brake

    def reset(self) -> None:
        self.pid.reset()
        self._braking = False


def _known_speed(speed_kmh: float, max_kmh: float) -> bool:
    try:
        return 0.0 <= speed_kmh <= max_kmh  # False for NaN
    except TypeError:
        return False
