"""The hard-stop rule of the guarded insertion (skills/insertion.py): how far the push rose over the last stroke."""

from __future__ import annotations

import pytest

from tactree.skills.insertion import LANDING_FORCE, LANDING_STROKE, rise_within_stroke


def test_a_steep_rise_from_an_unloaded_wrist_is_a_hard_stop() -> None:
    pushes = [(0.0100, 0.4), (0.0102, 2.0), (0.0104, 6.1)]
    assert rise_within_stroke(pushes, 0.0104, 6.1) == pytest.approx(5.7)
    assert rise_within_stroke(pushes, 0.0104, 6.1) >= LANDING_FORCE


def test_only_the_last_stroke_counts() -> None:
    """The sprung tab ramps rise about 2.5 N/mm: over many millimetres that is more than LANDING_FORCE, over one
    stroke it is not."""
    pushes = [(i * 1e-4, 2.5e3 * i * 1e-4) for i in range(41)]  # 4 mm at 2.5 N/mm
    travel, push = pushes[-1]
    assert push > LANDING_FORCE
    assert rise_within_stroke(pushes, travel, push) == pytest.approx(2.5e3 * LANDING_STROKE)


def test_coming_back_from_a_dip_under_zero_is_no_hard_stop() -> None:
    """A compliant push re-planned every tick can pull the wrist below zero for a moment; the rise counts from the
    unloaded wrist at least, so coming back from -5 N is not read as a 5 N hard stop (it failed locked housings)."""
    pushes = [(0.0110, -5.2), (0.0111, -1.0), (0.0112, 0.3)]
    assert rise_within_stroke(pushes, 0.0112, 0.3) == pytest.approx(0.3)
