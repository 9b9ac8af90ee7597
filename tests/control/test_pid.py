from __future__ import annotations

import math

import pytest

from asildrive.control.pid import PID


def test_proportional_only():
    pid = PID(kp=2.0)
    assert pid.update(0.25, 0.05) == pytest.approx(0.5)
    assert pid.update(-0.1, 0.05) == pytest.approx(-0.2)
    assert pid.i == 0.0


def test_integral_accumulates_error_times_dt():
    pid = PID(kp=0.0, ki=0.5)
    # i = 0.5 * 1.0 * 0.1 = 0.05, then + 0.5 * 2.0 * 0.1 = 0.15
    assert pid.update(1.0, 0.1) == pytest.approx(0.05)
    assert pid.update(2.0, 0.1) == pytest.approx(0.15)


def test_derivative_uses_error_change_over_dt_and_skips_first_sample():
    pid = PID(kp=0.0, kd=0.1)
    assert pid.update(1.0, 0.05) == 0.0  # no previous error yet
    # d = 0.1 * (1.2 - 1.0) / 0.05 = 0.4
    assert pid.update(1.2, 0.05) == pytest.approx(0.4)


def test_full_pid_with_feedforward_by_hand():
    pid = PID(kp=1.0, ki=2.0, kd=0.5, kf=0.5, pos_limit=10.0, neg_limit=-10.0)
    # step 1: p = 1.0, i = 2*1*0.1 = 0.2, d = 0, f = 0.5*2 = 1.0 -> 2.2
    assert pid.update(1.0, 0.1, feedforward=2.0) == pytest.approx(2.2)
    # step 2: p = 0.5, i = 0.2 + 2*0.5*0.1 = 0.3, d = 0.5*(0.5-1.0)/0.1 = -2.5, f = 0 -> -1.7
    assert pid.update(0.5, 0.1) == pytest.approx(-1.7)
    assert (pid.p, pid.i, pid.d, pid.f) == pytest.approx((0.5, 0.3, -2.5, 0.0))


def test_output_is_clipped_to_asymmetric_limits():
    pid = PID(kp=10.0, pos_limit=0.75, neg_limit=-0.5)
    assert pid.update(1.0, 0.05) == 0.75
    assert pid.update(-1.0, 0.05) == -0.5
    assert (pid.pos_limit, pid.neg_limit) == (0.75, -0.5)


def test_integral_stops_growing_when_saturated():
    pid = PID(kp=0.5, ki=1.0, pos_limit=1.0, neg_limit=-1.0, i_limit=5.0)
    for _ in range(100):
        pid.update(1.0, 0.1)
    assert pid.control == 1.0
    # p = 0.5, so integration stops once p + i exceeds the limit: i stays near 0.5, not 5.0
    assert pid.i <= 0.6


def test_output_recovers_quickly_after_saturation():
    pid = PID(kp=0.5, ki=1.0, i_limit=5.0)
    for _ in range(200):
        pid.update(2.0, 0.1)
    # the error changes sign: the output must leave the positive limit within a few ticks
    outputs = [pid.update(-1.0, 0.1) for _ in range(3)]
    assert outputs[0] < 1.0
    assert outputs[-1] < 0.0


def test_integral_term_is_clamped_even_unsaturated():
    pid = PID(kp=0.0, ki=1.0, pos_limit=10.0, neg_limit=-10.0, i_limit=0.3)
    for _ in range(50):
        pid.update(1.0, 0.1)
    assert pid.i == pytest.approx(0.3)
    assert pid.control == pytest.approx(0.3)


def test_integrator_may_unwind_while_saturated():
    pid = PID(kp=0.0, ki=1.0, kf=1.0, pos_limit=1.0, neg_limit=-1.0, i_limit=1.0)
    pid.update(-0.5, 1.0)  # i = -0.5
    # a large feed-forward saturates the output, but a positive error still unwinds i
    pid.update(0.2, 1.0, feedforward=5.0)
    assert pid.i == pytest.approx(-0.3)


@pytest.mark.parametrize("error", [math.nan, math.inf, -math.inf])
def test_non_finite_error_is_ignored(error):
    pid = PID(kp=1.0, ki=1.0, kd=0.1)
    first = pid.update(0.3, 0.1)
    state = (pid.i, pid.control)
    assert pid.update(error, 0.1) == first
    assert (pid.i, pid.control) == state
    assert math.isfinite(pid.update(0.3, 0.1))


@pytest.mark.parametrize("dt", [math.nan, math.inf, -math.inf, 0.0, -0.05])
def test_bad_dt_is_ignored(dt):
    pid = PID(kp=1.0, ki=1.0, kd=0.1)
    first = pid.update(0.3, 0.1)
    assert pid.update(0.9, dt) == first
    assert pid.i == pytest.approx(0.03)


def test_non_finite_feedforward_counts_as_zero():
    pid = PID(kp=1.0)
    assert pid.update(0.2, 0.1, feedforward=math.nan) == pytest.approx(0.2)


def test_overflowing_terms_stay_in_limits():
    pid = PID(kp=2.0, kd=1.0)
    pid.update(1.5e308, 0.05)
    out = pid.update(1.0e308, 1e-300)  # p = +inf, d = -inf
    assert math.isfinite(out) and -1.0 <= out <= 1.0
    assert math.isfinite(pid.i)


def test_reset_clears_state():
    pid = PID(kp=1.0, ki=1.0, kd=1.0)
    pid.update(0.5, 0.1)
    pid.update(0.7, 0.1)
    pid.reset()
    assert (pid.p, pid.i, pid.d, pid.f, pid.control) == (0.0, 0.0, 0.0, 0.0, 0.0)
    fresh = PID(kp=1.0, ki=1.0, kd=1.0)
    assert pid.update(0.4, 0.1) == fresh.update(0.4, 0.1)


def test_invalid_construction_is_rejected():
    with pytest.raises(ValueError):
        PID(kp=math.nan)
    with pytest.raises(ValueError):
        PID(kp=1.0, pos_limit=-1.0, neg_limit=1.0)
    with pytest.raises(ValueError):
        PID(kp=1.0, i_limit=-0.1)
