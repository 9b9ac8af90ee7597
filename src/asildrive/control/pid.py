"""A small discrete PID controller with feed-forward and anti-windup (after openpilot's
``PIDController``): the integrator only moves when that does not push a saturated output
further into its limit, and the integral term itself is clamped."""

from __future__ import annotations

import math

from asildrive.numeric import clamp, finite_or


def _require_finite(**values: float) -> None:
    for name, value in values.items():
        if not math.isfinite(value):
            raise ValueError(f"PID {name} must be finite, got {value!r}")


class PID:
    """``u = kp*e + ki*integral(e dt) + kd*de/dt + kf*feedforward``, clipped to the limits.

    Gains are in output units per error unit (``kp``), per error unit*s (``ki``) and per error
    unit/s (``kd``). ``i_limit`` bounds the integral *term* (output units). The last output, P,
    I, D and F terms are public attributes for traces.
    """

    __slots__ = (
        "_prev_error",
        "control",
        "d",
        "f",
        "i",
        "i_limit",
        "kd",
        "kf",
        "ki",
        "kp",
        "neg_limit",
        "p",
        "pos_limit",
    )

    def __init__(
        self,
        kp: float,
        ki: float = 0.0,
        kd: float = 0.0,
        *,
        kf: float = 1.0,
        pos_limit: float = 1.0,
        neg_limit: float = -1.0,
        i_limit: float | None = None,
    ) -> None:
        if i_limit is None:
            i_limit = max(abs(pos_limit), abs(neg_limit))
        _require_finite(kp=kp, ki=ki, kd=kd, kf=kf, pos_limit=pos_limit, neg_limit=neg_limit)
        _require_finite(i_limit=i_limit)
        if neg_limit > pos_limit or i_limit < 0.0:
            raise ValueError("PID needs neg_limit <= pos_limit and i_limit >= 0")
        self.kp, self.ki, self.kd, self.kf = float(kp), float(ki), float(kd), float(kf)
        self.pos_limit = float(pos_limit)  # output units
        self.neg_limit = float(neg_limit)  # output units
        self.i_limit = float(i_limit)  # output units, |integral term| <= i_limit
        self.reset()

    def reset(self) -> None:
        """Forget the integral, the previous error and the last output."""
        self.p = self.i = self.d = self.f = 0.0
        self.control = clamp(0.0, self.neg_limit, self.pos_limit)
        self._prev_error: float | None = None

    def update(self, error: float, dt: float, feedforward: float = 0.0) -> float:
        """One step; ``dt`` in s. A non-finite ``error`` or ``dt`` (or ``dt <= 0``) is ignored:
        the state is kept and the previous output returned."""
        if not (math.isfinite(error) and math.isfinite(dt)) or dt <= 0.0:
            return self.control
        p = self.kp * error
        f = self.kf * finite_or(feedforward, 0.0)
        prev = self._prev_error
        d = 0.0 if prev is None else self.kd * (error - prev) / dt
        i = self.i
        i_new = clamp(i + self.ki * error * dt, -self.i_limit, self.i_limit)
        trial = p + i_new + d + f
        # Integrate only when that moves the output away from a limit it is pushing against.
        if (error >= 0.0 and (trial <= self.pos_limit or i_new < 0.0)) or (
            error <= 0.0 and (trial >= self.neg_limit or i_new > 0.0)
        ):
            i = i_new
        control = p + i + d + f
        if control != control:  # inf - inf: keep the previous state
            return self.control
        self.p, self.i, self.d, self.f = p, i, d, f
        self._prev_error = error
        self.control = clamp(control, self.neg_limit, self.pos_limit)
        return self.control
