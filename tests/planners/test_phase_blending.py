"""Blending of local reconstructions (thesis Eq. 7.6–7.9): the weights are a distribution at every step, follow the
posteriors they smooth, and blend the local trajectories by them."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.ndimage import gaussian_filter1d

from tactree.planners.phase_blending import blend, gaussian_kernel, smoothed_weights


def step_posteriors(t: int = 200, switch: int = 120) -> np.ndarray:
    gamma = np.zeros((t, 2))
    gamma[:switch, 0] = 1.0
    gamma[switch:, 1] = 1.0
    return gamma


@settings(max_examples=30, deadline=None)
@given(st.integers(min_value=5, max_value=80), st.integers(min_value=2, max_value=4), st.integers(min_value=0, max_value=10_000))
def test_weights_sum_to_one_at_every_step(t: int, n: int, seed: int) -> None:
    raw = np.random.default_rng(seed).random((t, n))
    w = smoothed_weights(raw / raw.sum(axis=1, keepdims=True), sigma=3.0, radius=9)
    assert np.all(w >= 0)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-8)


def test_the_weights_follow_the_posterior_and_cross_fade_at_its_switch() -> None:
    gamma = step_posteriors()
    w = smoothed_weights(gamma, sigma=10.0, radius=30)
    assert w[:80, 0] == pytest.approx(1.0, abs=1e-6) and w[160:, 1] == pytest.approx(1.0, abs=1e-6)
    assert 0.3 < w[120, 0] < 0.7, "at the switch the two states share the weight"
    assert np.all(np.diff(w[:, 0]) <= 1e-12), "the fade is monotone"
    assert np.argmax(w[100]) == 0 and np.argmax(w[140]) == 1


def test_the_ends_are_padded_with_their_own_values() -> None:
    t = np.linspace(0.0, 1.0, 60)
    gamma = np.stack([1.0 - t, t], axis=1)  # a ramp running into both ends
    w = smoothed_weights(gamma, sigma=4.0, radius=12)
    expected = gaussian_filter1d(gamma, 4.0, axis=0, mode="nearest", truncate=3.0)
    np.testing.assert_allclose(w, expected / expected.sum(axis=1, keepdims=True), atol=1e-8)
    assert w[0, 0] > 0.97, "zero padding would pull the first weight down"


def test_without_smoothing_the_weights_are_the_posteriors() -> None:
    gamma = np.random.default_rng(1).dirichlet(np.ones(3), size=50)
    np.testing.assert_allclose(smoothed_weights(gamma, sigma=0.0, radius=0), gamma, atol=1e-8)


def test_the_kernel_is_a_normalised_gaussian() -> None:
    g = gaussian_kernel(2.0, 6)
    assert len(g) == 13 and g.sum() == pytest.approx(1.0) and g[6] == g.max()
    assert g[6 + 2] / g[6] == pytest.approx(np.exp(-0.5))


def test_blend_weights_the_local_trajectories() -> None:
    local = np.stack([np.zeros((4, 2)), np.ones((4, 2))])
    w = np.array([[1.0, 0.0], [0.75, 0.25], [0.5, 0.5], [0.0, 1.0]])
    np.testing.assert_allclose(blend(local, w)[:, 0], [0.0, 0.25, 0.5, 1.0])
    with pytest.raises(ValueError, match="do not match"):
        blend(local, w[:3])
