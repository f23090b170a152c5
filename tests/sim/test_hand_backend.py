"""The ``sim`` backend of a hand cell: the hand moves at the velocity last set, the operator's sEMG arrives as the
world steps, the motors take duties, and stopping holds the hand and silences them."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.sim.hand_backend import HandBackend
from tests.conftest import TASK_SPECS


@pytest.fixture
def backend() -> HandBackend:
    return HandBackend(tactree.load(TASK_SPECS / "hitl_ar10_fixed_object.yaml").cell, seed=1)


def test_the_operator_s_semg_arrives_as_the_world_steps(backend: HandBackend) -> None:
    for _ in range(3):
        backend.step(0.01)
    assert backend.clock.now() == pytest.approx(0.03)
    assert backend.human.emg().shape == (30, 8)
    assert backend.human.emg().shape == (0, 8)  # nothing new since the last read


def test_the_hand_moves_at_the_velocity_last_set_and_stop_holds_it(backend: HandBackend) -> None:
    hand = backend.hands["hand"]
    start = hand.rig.setpoint.copy()
    hand.set_velocity(np.full(10, -1000.0))
    for _ in range(10):
        backend.step(0.01)
    np.testing.assert_allclose(hand.rig.setpoint, start - 100.0)
    backend.stop_all()
    backend.step(0.05)
    np.testing.assert_allclose(hand.rig.setpoint, start - 100.0)
    with pytest.raises(ValueError, match="10 finite numbers"):
        hand.set_velocity(np.zeros(3))


def test_motors_take_duties_and_stop_silences_them(backend: HandBackend) -> None:
    human = backend.human
    human.vibrate("under", 1.4)
    assert human.duty == {"under": 1.0, "over": 0.0}
    with pytest.raises(ValueError, match="unknown vibration pattern `side`; choose one of under, over"):
        human.vibrate("side", 0.5)
    backend.stop_all()
    assert human.duty == {"under": 0.0, "over": 0.0}
    raw, cues = human.calibration()
    assert raw.shape[1] == 8 and set(cues) == {"rest", "open", "close"}
