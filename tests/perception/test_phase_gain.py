"""The shared-autonomy gain (§5.3.1, §5.3.3): evenly spaced gains, the first-order filter of Eq. 5.9, λ bounded by
k_min and k_max for any observation sequence (the property of §5.3.3), and the hardware gain design of
Eq. 5.5–5.6 on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from tactree.perception.phase_gain import (
    PhaseGain,
    ProbabilityFilter,
    evenly_spaced_gains,
    k_max_for_closure_time,
    k_min_for_touch,
)
from tactree.perception.phase_hmm import PhaseModel, sequential_topology

MODEL = PhaseModel(
    startprob=[1.0, 0.0, 0.0],
    transmat=np.where(sequential_topology(3), [[0.9, 0.1, 0], [0.05, 0.9, 0.05], [0, 0.1, 0.9]], 0.0),
    means=[[0.0, 0.0, 0.0], [0.2, 0.4, 2.0], [0.5, 1.0, 5.0]],
    covars=np.stack([np.eye(3) * v for v in (0.01, 0.3, 0.5)]),
)


def test_gains_run_from_k_max_in_the_first_state_to_k_min_in_the_last() -> None:
    np.testing.assert_allclose(evenly_spaced_gains(0.1, 2.0, 4), [2.0, 1.3666667, 0.7333333, 0.1], rtol=1e-6)
    np.testing.assert_allclose(evenly_spaced_gains(0.5, 0.5, 1), [0.5])
    with pytest.raises(ValueError, match="k_min ≤ k_max"):
        evenly_spaced_gains(2.0, 1.0, 3)


def test_the_probability_filter_is_first_order() -> None:
    f = ProbabilityFilter(0.25)
    np.testing.assert_allclose(f.update([1.0, 0.0]), [1.0, 0.0])
    np.testing.assert_allclose(f.update([0.0, 1.0]), [0.75, 0.25])
    np.testing.assert_allclose(f.update([0.0, 1.0]), [0.5625, 0.4375])
    assert ProbabilityFilter.with_cutoff(1.0, 50.0).alpha == pytest.approx(1 - np.exp(-2 * np.pi / 50))
    with pytest.raises(ValueError, match=r"\(0, 1\]"):
        ProbabilityFilter(0.0)


def test_the_gain_falls_from_k_max_to_k_min_as_the_contact_builds() -> None:
    gain = PhaseGain(MODEL, evenly_spaced_gains(0.1, 2.0, 3), alpha=0.2)
    free = [gain.update(np.zeros(3)) for _ in range(10)]
    pressed = [gain.update(np.array([0.5, 1.0, 5.0])) for _ in range(60)]
    assert free[-1] == pytest.approx(2.0, abs=1e-6)
    assert pressed[-1] == pytest.approx(0.1, abs=0.01)
    assert np.all(np.diff(pressed) <= 1e-12)  # falls smoothly, never back up


def test_gains_must_match_the_states() -> None:
    with pytest.raises(ValueError, match="2 gains for a model of 3 states"):
        PhaseGain(MODEL, [1.0, 0.1])
    with pytest.raises(ValueError, match="positive"):
        PhaseGain(MODEL, [1.0, 0.5, 0.0])


@settings(max_examples=60, deadline=None)
@given(obs=arrays(np.float64, st.tuples(st.integers(1, 40), st.just(3)), elements=st.floats(-1e3, 1e3)),
       k_min=st.floats(0.001, 1.0), spread=st.floats(0.0, 3.0), alpha=st.floats(0.01, 1.0))
def test_lambda_stays_between_k_min_and_k_max_for_any_observations(obs: np.ndarray, k_min: float, spread: float,
                                                                    alpha: float) -> None:
    k_max = k_min + spread
    gain = PhaseGain(MODEL, evenly_spaced_gains(k_min, k_max, 3), alpha=alpha)
    for o in obs:
        lam = gain.update(o)
        assert k_min - 1e-9 <= lam <= k_max + 1e-9
        assert gain.smoothing.value.sum() == pytest.approx(1.0)


def test_k_max_matches_the_closure_times() -> None:
    # a ramp intent 0 → 0.5 over 1.2 s integrates to 0.3; to cover a travel of 5400 servo units with S_G = 5400
    # the gain must be 1 / 0.3
    assert k_max_for_closure_time(1.2, 0.5, travel=5400, synergy=5400) == pytest.approx(1 / 0.3)
    with pytest.raises(ValueError, match="positive"):
        k_max_for_closure_time(0.0, 0.5)


def test_k_min_is_the_largest_gain_whose_first_contact_peak_stays_under_the_threshold() -> None:
    assert k_min_for_touch([0.01, 0.05, 0.1, 0.5, 1.0], [0.02, 0.08, 0.15, 0.6, 1.3], threshold=0.2) == 0.1
    with pytest.raises(ValueError, match="measure lower gains"):
        k_min_for_touch([0.5, 1.0], [0.6, 1.3], threshold=0.2)


def test_a_hand_runs_its_fingers_together_with_gains_per_finger() -> None:
    gains = np.array([evenly_spaced_gains(0.1, 2.0, 3), evenly_spaced_gains(0.2, 1.0, 3)])
    hand = PhaseGain([MODEL, MODEL], gains, alpha=0.5)
    np.testing.assert_allclose(hand.gain, [2.0, 1.0])
    thumb, index = PhaseGain(MODEL, gains[0], alpha=0.5), PhaseGain(MODEL, gains[1], alpha=0.5)
    for o in ([0, 0, 0], [0.2, 0.4, 2.0], [0.5, 1.0, 5.0], [0.5, 1.0, 5.0]):
        lam = hand.update(np.array([o, [0.0, 0.0, 0.0]]))
        np.testing.assert_allclose(lam, [thumb.update(np.array(o, dtype=float)), index.update(np.zeros(3))])
    with pytest.raises(ValueError, match="2 gains for a model of 3 states"):
        PhaseGain([MODEL, MODEL], np.ones((2, 2)))
