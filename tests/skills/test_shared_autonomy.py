"""The loop of Fig. 5.1 on hand-made inputs: Q̇ = Λ S_G σ_db per joint (Eq. 5.7–5.8), the band feedback, and what the
phase models observe (tactile readings, or ch. 6's [v, ‖T‖] with v = −σ_db)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from tactree.perception.phase_gain import PhaseGain, evenly_spaced_gains
from tactree.perception.phase_hmm import train_phase_model
from tactree.perception.vibrotactile import BandEncoding
from tactree.skills.shared_autonomy import SharedAutonomyLoop, reference_intent

SYNERGY = np.array([5400.0, 5400.0, 5400.0, 5400.0])
JOINT_FINGER = np.array([0, 0, 1, 1])


class Recorder:
    """A stand-in for PhaseGain that records what it is fed and returns fixed gains."""

    def __init__(self, gains: list[float]) -> None:
        self.gain = np.array(gains)
        self.seen: list[np.ndarray] = []

    def update(self, observations: np.ndarray) -> np.ndarray:
        self.seen.append(np.array(observations))
        return self.gain


def test_the_command_is_the_gain_times_the_synergy_times_the_intent() -> None:
    loop = SharedAutonomyLoop(None, SYNERGY, JOINT_FINGER, BandEncoding(1.0), constant_gain=2.0)
    step = loop.tick(None, np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.2]]), 0.0, intent=-0.1)
    np.testing.assert_allclose(step.velocity, 2.0 * SYNERGY * -0.1)
    assert step.strength == pytest.approx(0.5) and step.motors == (True, False)  # under the band: the under-motor
    with pytest.raises(ValueError, match="needs its intent"):
        loop.tick(None, np.zeros((2, 3)), 0.0)


def test_each_joint_takes_its_finger_s_gain_and_the_models_see_what_they_were_trained_on() -> None:
    tactile = np.array([[0.3, 0.4, 0.0], [0.0, 0.0, 2.0]])
    phase = Recorder([1.0, 3.0])
    loop = SharedAutonomyLoop(None, SYNERGY, JOINT_FINGER, BandEncoding(1.0), phase=phase)  # type: ignore[arg-type]
    step = loop.tick(None, tactile, 0.0, intent=-0.2)
    np.testing.assert_allclose(step.velocity, np.array([1.0, 1.0, 3.0, 3.0]) * SYNERGY * -0.2)
    np.testing.assert_array_equal(phase.seen[0], tactile)
    vf = Recorder([1.0, 3.0])
    SharedAutonomyLoop(None, SYNERGY, JOINT_FINGER, BandEncoding(1.0), phase=vf, observation="velocity_force").tick(  # type: ignore[arg-type]
        None, tactile, 0.0, intent=-0.2)
    np.testing.assert_allclose(vf.seen[0], [[0.2, 0.5], [0.2, 2.0]])  # closing intent v = −σ_db, and ‖T‖ per finger


_RNG = np.random.default_rng(0)
_PRESSES = [np.concatenate([np.zeros((20, 3)), np.linspace(0, 1, 20)[:, None] * [0.1, 0.2, 2.0], np.full((20, 3), [0.1, 0.2, 2.0])])
            + _RNG.normal(0, 0.01, (60, 3)) for _ in range(4)]
MODELS = [train_phase_model(_PRESSES, 3, seed=0), train_phase_model(_PRESSES, 3, seed=1)]


@settings(max_examples=40, deadline=None)
@given(tactile=arrays(np.float64, st.tuples(st.integers(1, 30), st.just(2), st.just(3)), elements=st.floats(-40.0, 40.0)),
       intents=st.lists(st.floats(-1.0, 1.0), min_size=30, max_size=30), k_min=st.floats(0.001, 2.0), spread=st.floats(0.0, 4.0),
       sigma_bar=st.floats(0.01, 1.0))
def test_the_command_never_exceeds_k_max_times_the_synergy_times_the_intent_bound(
        tactile: np.ndarray, intents: list[float], k_min: float, spread: float, sigma_bar: float) -> None:
    """§5.3.3: whatever the sensors read and the user wants (|σ| ≤ σ̄), k_min ≤ λ_i ≤ k_max and
    ‖Q̇‖ ≤ k_max ‖S_G‖ σ̄."""
    k_max = k_min + spread
    phase = PhaseGain(MODELS, evenly_spaced_gains(k_min, k_max, 3), alpha=0.2)
    loop = SharedAutonomyLoop(None, SYNERGY, JOINT_FINGER, BandEncoding(1.0), phase=phase)
    for reading, sigma in zip(tactile, intents, strict=False):
        step = loop.tick(None, reading, 0.0, intent=float(np.clip(sigma, -sigma_bar, sigma_bar)))
        assert np.all(step.gains >= k_min - 1e-9) and np.all(step.gains <= k_max + 1e-9)
        assert np.linalg.norm(step.velocity) <= k_max * np.linalg.norm(SYNERGY) * sigma_bar * (1 + 1e-9)


def test_the_constant_speed_reference_closes_under_the_band_and_opens_over_it() -> None:
    band = BandEncoding(1.5, 0.1)
    assert [reference_intent(band, f, 0.1) for f in (0.2, 1.45, 1.9)] == [-0.1, 0.0, 0.1]
