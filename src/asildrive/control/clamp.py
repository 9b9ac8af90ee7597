"""The safety clamp: the last step for every command, whatever strategy produced it."""

from __future__ import annotations

import math

from asildrive.messages import ControlCommand, Decision, DrivingMode

MIN_STOP_BRAKE = 0.5  # pedal, brake floor while the decision says stop
EMERGENCY_BRAKE = 1.0  # pedal, brake floor in DrivingMode.EMERGENCY
OVERSPEED_MARGIN_KMH = 5.0  # km/h over the decision's target: no throttle, whatever asks for it


def _finite(value: float) -> bool:
    try:
        return math.isfinite(value)
    except TypeError:  # not a number at all
        return False


def _fmt(value: float) -> str:
    try:
        return format(value, "g")
    except (TypeError, ValueError):
        return repr(value)


def _fix(
    value: float, low: float, high: float, fallback: float, name: str, notes: list[str]
) -> float:
    """``value`` if finite and in [low, high]; else ``fallback`` (non-finite) or the bound."""
    if not _finite(value):
        notes.append(f"clamp: {name} {_fmt(value)} -> {fallback:g}")
        return fallback
    if low <= value <= high:
        return value
    bound = low if value < low else high
    notes.append(f"clamp: {name} {_fmt(value)} -> {bound:g}")
    return bound


def _brake_floor(decision: Decision) -> float:
    if decision.mode is DrivingMode.EMERGENCY:
        return EMERGENCY_BRAKE
    return MIN_STOP_BRAKE if decision.stop else 0.0


def _is_clean(command: ControlCommand, floor: float, overspeed: bool) -> bool:
    """The fast path: True when the clamp has nothing to correct."""
    try:
        if not command.is_valid():
            return False
    except TypeError:  # a value that is not a number
        return False
    throttle, brake = command.throttle, command.brake
    if overspeed and throttle > 0.0:
        return False
    if floor > 0.0:
        return throttle == 0.0 and brake >= floor
    return throttle == 0.0 or brake == 0.0


def _overspeed(decision: Decision, ego_speed_kmh: float | None) -> bool:
    """The ego is known to be more than ``OVERSPEED_MARGIN_KMH`` above the decision's target."""
    if ego_speed_kmh is None:
        return False
    try:
        return ego_speed_kmh > decision.target_speed_kmh + OVERSPEED_MARGIN_KMH  # False for NaN
    except TypeError:
        return False


def safety_clamp(
    command: ControlCommand, decision: Decision, ego_speed_kmh: float | None = None
) -> ControlCommand:
    """A valid command: non-finite values replaced (throttle 0, brake 1, steer 0), values
    clipped to range, brake wins over throttle, and a stop (or ``DrivingMode.EMERGENCY``)
    forces throttle 0 with at least ``MIN_STOP_BRAKE`` (``EMERGENCY_BRAKE``). Given the ego
    speed, no throttle more than ``OVERSPEED_MARGIN_KMH`` above the target (a learned speed
    policy that ignores its target is overridden). Each correction adds a note; a command that
    needs none is returned as it is."""
    floor = _brake_floor(decision)
    overspeed = _overspeed(decision, ego_speed_kmh)
    if _is_clean(command, floor, overspeed):
        return command
    notes: list[str] = []
    throttle = _fix(command.throttle, 0.0, 1.0, 0.0, "throttle", notes)
    brake = _fix(command.brake, 0.0, 1.0, 1.0, "brake", notes)
    steer = _fix(command.steer, -1.0, 1.0, 0.0, "steer", notes)
    if throttle > 0.0 and brake > 0.0:
        notes.append(f"clamp: throttle {throttle:g} with brake {brake:g} -> 0")
        throttle = 0.0
    if overspeed and throttle > 0.0 and floor == 0.0:
        notes.append(
            f"clamp: {ego_speed_kmh:.1f} km/h over the target "
            f"{decision.target_speed_kmh:.1f} km/h, throttle {throttle:g} -> 0"
        )
        throttle = 0.0
    if floor > 0.0:
        if throttle > 0.0:
            notes.append(f"clamp: stop, throttle {throttle:g} -> 0")
            throttle = 0.0
        if brake < floor:
            notes.append(f"clamp: stop, brake {brake:g} -> {floor:g}")
            brake = floor
    return ControlCommand(
        throttle=float(throttle),
        brake=float(brake),
        steer=float(steer),
        source=command.source,
        notes=(*command.notes, *notes),
    )
