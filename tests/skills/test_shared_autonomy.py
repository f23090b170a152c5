"""The loop of Fig. 5.1 on hand-made inputs: Q̇ = Λ S_G σ_db per joint (Eq. 5.7–5.8), the band feedback, and what the
phase models observe (tactile readings, or ch. 6's [v, ‖T‖] with v = −σ_db)."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.perception.vibrotactile import BandEncoding
from tactree.skills.shared_autonomy import SharedAutonomyLoop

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
