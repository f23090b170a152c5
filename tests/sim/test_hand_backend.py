"""The ``sim`` backend of a hand cell: the hand moves at the velocity last set, the operator's sEMG arrives as the
world steps, the motors take duties, and stopping holds the hand and silences them."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.errors import BackendError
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
    with pytest.raises(BackendError, match="10 finite numbers"):
        hand.set_velocity(np.zeros(3))


def test_motors_take_duties_and_stop_silences_them(backend: HandBackend) -> None:
    human = backend.human
    human.vibrate("under", 1.4)
    assert human.duty == {"under": 1.0, "over": 0.0}
    with pytest.raises(BackendError, match="unknown vibration pattern `side`; choose one of under, over"):
        human.vibrate("side", 0.5)
    backend.stop_all()
    assert human.duty == {"under": 0.0, "over": 0.0}
    raw, cues = human.calibration()
    assert raw.shape[1] == 8 and set(cues) == {"rest", "open", "close"}


def test_a_reading_is_one_per_stamp_and_extra_reads_change_nothing() -> None:
    """The skill and the run log read the same noisy tactile frame at a stamp, and a reader at stamps the skill skips
    (the log between skills) leaves the later readings as they were."""
    cell = tactree.load(TASK_SPECS / "hitl_ar10_fixed_object.yaml").cell
    quiet, busy = HandBackend(cell, seed=3), HandBackend(cell, seed=3)
    readings = []
    for k in range(6):
        for world in (quiet, busy):
            world.step(0.01)
        if k % 2:
            readings.append((quiet.hands["hand"].tactile(), busy.hands["hand"].tactile()))
        else:
            first = busy.hands["hand"].tactile()
            np.testing.assert_array_equal(first, busy.hands["hand"].tactile())
    for a, b in readings:
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(readings[0][0], readings[1][0])  # the noise is fresh at each stamp


def test_a_per_trial_subject_is_the_seed_modulo_the_subjects() -> None:
    cell = tactree.load(TASK_SPECS / "hitl_ar10_fixed_object.yaml").cell
    assert cell.hand is not None and cell.hand.subject == "per_trial"
    assert [HandBackend(cell, seed=s).human.operator.subject.index for s in (0, 3, 13)] == [0, 3, 3]


def test_the_operator_takes_a_level_and_stop_clears_it(backend: HandBackend) -> None:
    backend.human.instruct("grip MEDIUM")
    assert backend.human.operator.level == "MEDIUM"
    backend.human.stop()
    assert backend.human.operator.level is None
    backend.human.instruct("grip HIGH")
    backend.human.instruct("")
    assert backend.human.operator.level is None


@pytest.mark.parametrize(("instruction", "message"), [
    ("grip ULTRA", "unknown level `ULTRA`"), ("dance", "does not understand `dance`"),
    ("unscrew_cap bottle", "nothing to `unscrew_cap` in this cell")])
def test_an_instruction_the_operator_cannot_follow_is_refused(backend: HandBackend, instruction: str, message: str) -> None:
    with pytest.raises(BackendError, match=message):
        backend.human.instruct(instruction)


def test_the_free_hand_works_on_a_kitchen_cell_s_object_and_names_a_missing_one() -> None:
    kitchen = HandBackend(tactree.load(TASK_SPECS / "recipe_ar10.yaml").cell, seed=0)
    with pytest.raises(BackendError, match="no object `teapot`"):
        kitchen.human.instruct("pour_into teapot")
    kitchen.human.instruct("pour_into glass")
    for _ in range(100):
        kitchen.step(0.01)
    glass = kitchen.velocity_arms["wearer"].rig.model.body("object/glass").id
    assert kitchen.velocity_arms["wearer"].rig.data.xfrc_applied[glass, 2] < -0.5  # the poured contents' weight
