"""Feedback encoding (§5.3.4, §5.4.1, Eq. 5.13–5.14, 6.10–6.11): grip strength as a norm, the level ψ, the 0.5 s PWM
and the two-motor band encoding of the fixed-target experiment."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.perception.vibrotactile import (
    PWM_PERIOD,
    BandEncoding,
    BandHold,
    LevelEncoding,
    SteadyHold,
    feedback_level,
    grip_strength,
    pwm_on,
)


def test_grip_strength_is_the_norm_of_a_force_or_of_the_taxels() -> None:
    assert grip_strength([0.3, -0.4, 1.2]) == pytest.approx(1.3)  # Eq. 5.13
    assert grip_strength(np.full(25, 0.2)) == pytest.approx(1.0)  # Eq. 5.14: √(25 · 0.04)


def test_feedback_level_is_clipped_to_the_unit_range() -> None:
    assert feedback_level(1.5, 0.5, 2.5) == pytest.approx(0.5)
    assert (feedback_level(0.0, 0.5, 2.5), feedback_level(9.0, 0.5, 2.5)) == (0.0, 1.0)
    with pytest.raises(ValueError, match="empty"):
        feedback_level(1.0, 2.0, 2.0)


def test_pwm_is_on_for_the_duty_share_of_each_half_second() -> None:
    t = np.arange(0, 2.0, 0.001)
    for duty in (0.0, 0.3, 1.0):
        on = np.array([pwm_on(duty, x) for x in t])
        assert on.mean() == pytest.approx(duty, abs=0.002)
    assert pwm_on(0.3, 0.1) and not pwm_on(0.3, 0.2) and pwm_on(0.3, PWM_PERIOD + 0.1)


def test_the_band_encoding_drives_one_motor_per_side_and_none_inside() -> None:
    band = BandEncoding(1.5, tolerance=0.1, span=1.0)
    assert band.duties(0.0) == (1.0, 0.0)
    assert band.duties(1.0) == pytest.approx((0.4, 0.0))
    assert band.duties(1.45) == (0.0, 0.0) and band.inside(1.45)
    assert band.duties(2.1) == pytest.approx((0.0, 0.5))
    with pytest.raises(ValueError, match="span > 0"):
        BandEncoding(1.0, span=0.0)


def test_a_band_hold_needs_the_whole_hold_inside_and_restarts_on_leaving() -> None:
    held = BandHold(BandEncoding(1.5, tolerance=0.1), hold=1.0)
    assert not held.update(1.5, 0.0) and not held.update(1.45, 0.9)
    assert held.update(1.55, 1.0)
    assert not held.update(1.7, 1.1)  # out: the clock restarts
    assert not held.update(1.5, 1.2) and not held.update(1.5, 2.1) and held.update(1.5, 2.2)


def test_the_level_encoding_puts_the_grip_over_its_full_scale_on_one_motor() -> None:
    encoding = LevelEncoding(2.5)
    assert encoding.duties(1.25) == (pytest.approx(0.5), 0.0)
    assert encoding.duties(4.0) == (1.0, 0.0) and encoding.duties(0.0) == (0.0, 0.0)


def test_a_steady_hold_needs_the_grip_still_and_above_its_floor_for_the_whole_hold() -> None:
    hold = SteadyHold(tolerance=0.1, hold=1.0, floor=0.2)
    assert not hold.update(0.1, 0.0)  # under the floor: the open hand at rest
    assert not hold.update(1.0, 0.5) and not hold.update(1.05, 1.2)
    assert hold.update(0.95, 1.5)  # still within 0.1 of where it settled at 0.5 s, for 1 s
    assert not hold.update(1.3, 1.6)  # moved: a new spell starts
    assert not hold.update(1.3, 2.5) and hold.update(1.32, 2.6)
