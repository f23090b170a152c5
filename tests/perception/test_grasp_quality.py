"""The risk of instability of thesis §5.5.5 on hand-computed forces, and the RI_max / final-RI bookkeeping of one grasp."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.perception.grasp_quality import FINAL_WINDOW, MIN_NORMAL, RiskTracker, risk_of_instability

Y = np.array([[0.0, 1.0, 0.0]])


def test_ri_is_the_tangential_over_the_normal_force() -> None:
    forces = np.array([[0.0, 2.0, 0.0], [1.0, 1.0, 0.0], [3.0, -4.0, 0.0], [0.0, 1.0, 1.0]])
    ri = risk_of_instability(forces, np.repeat(Y, 4, axis=0))
    np.testing.assert_allclose(ri, [0.0, 1.0, 0.75, 1.0])  # a press along the normal, 45°, a pull (|f_N| = 4), 45° in z


def test_the_normal_need_not_be_unit_and_its_sign_does_not_matter() -> None:
    f = np.array([[0.3, 2.0, 0.4]])
    expected = np.hypot(0.3, 0.4) / 2.0
    assert risk_of_instability(f, 5 * Y)[0] == pytest.approx(expected)
    assert risk_of_instability(f, -Y)[0] == pytest.approx(expected)


def test_ri_is_undefined_out_of_contact() -> None:
    ri = risk_of_instability(np.array([[0.01, 0.5 * MIN_NORMAL, 0.0], [0.0, MIN_NORMAL, 0.0]]), np.repeat(Y, 2, axis=0))
    assert np.isnan(ri[0]) and ri[1] == 0.0


def test_ri_max_counts_only_from_the_first_reach_of_the_lower_bound() -> None:
    tracker = RiskTracker(Y, lower=0.9)
    tracker.update(np.array([[1.0, 0.5, 0.0]]), strength=0.5, now=0.0)  # RI 2 on the way in: before the band
    assert np.isnan(tracker.maximum[0])
    tracker.update(np.array([[0.1, 1.0, 0.0]]), strength=0.95, now=0.1)
    tracker.update(np.array([[0.3, 0.6, 0.0]]), strength=0.7, now=0.2)  # fell back under it: still counted
    tracker.update(np.array([[0.0, 1.0, 0.0]]), strength=1.0, now=0.3)
    assert tracker.maximum[0] == pytest.approx(0.5)


def test_the_final_ri_is_the_mean_over_the_last_window() -> None:
    tracker = RiskTracker(Y, lower=0.0)
    tracker.update(np.array([[1.0, 1.0, 0.0]]), 1.0, 0.0)  # RI 1, older than the window at the end
    for k in range(1, 6):
        tracker.update(np.array([[0.2, 1.0, 0.0]]), 1.0, FINAL_WINDOW * k / 5 + 0.01)
    assert tracker.final[0] == pytest.approx(0.2)
    assert np.isnan(RiskTracker(Y, lower=1.0).final[0])  # never read
