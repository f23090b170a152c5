"""The wearable pick-and-place cell of thesis §5.4 (``sim/wearable.py``): the AR10 on the wearer's forearm over a table
with the 9 objects and the wall. Objects stand where the cell file says, a stopped forearm stays, a firm tripod
carries an object without creeping while a weak one loses a heavy object, the wall knocks an object carried too low, and the ground
truth tells a put-down object from one left behind."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.cell import HandSetup
from tactree.perception.vibrotactile import grip_strength
from tactree.sim.wearable import PLACED_WITHIN, WearableRig, WearableTruth, build_wearable
from tests.conftest import TASK_SPECS

SETUP: HandSetup = tactree.load(TASK_SPECS / "pick_and_place_ar10.yaml").cell.hand  # type: ignore[assignment]
DT = 0.01


def rig_and_truth(seed: int = 0) -> tuple[WearableRig, WearableTruth]:
    rig = build_wearable(SETUP, seed)
    return rig, WearableTruth(rig, SETUP.wall.x)  # type: ignore[union-attr]


def lead(rig: WearableRig, truth: WearableTruth, goal: np.ndarray, seconds: float, speed: float = 0.3) -> None:
    """The wearer leads the hand toward ``goal`` for ``seconds``."""
    for _ in range(int(seconds / DT)):
        rig.command_velocity(np.clip(4.0 * (goal - rig.tcp()), -speed, speed), DT)
        rig.hand.step(DT)
        truth.observe()
    rig.hold_arm()


def close_to(rig: WearableRig, grip: float) -> float:
    """Close the hand slowly until the thumb reads ``grip`` [N], then hold and let it settle; the grip then."""
    for _ in range(600):
        if grip_strength(rig.hand.tactile()[0]) >= grip:
            break
        rig.hand.command_velocity(np.full(10, -0.1 * 5400), DT)
        rig.hand.step(DT)
    rig.hand.step(0.5)
    return grip_strength(rig.hand.tactile()[0])


def centre(name: str, height: float = 0.0) -> np.ndarray:
    obj = SETUP.objects[name]
    return np.array([*obj.at, obj.size / 2 + height])


def test_the_hand_starts_at_home_and_the_objects_where_the_cell_file_says() -> None:
    rig, _ = rig_and_truth()
    assert np.allclose(rig.tcp(), SETUP.home, atol=2e-3)
    assert len(rig.objects) == 9
    for name, obj in rig.objects.items():
        pos, rot = rig.object_pose(name)
        assert np.linalg.norm(pos[:2] - obj.at) < 0.012 and pos[2] == pytest.approx(obj.size / 2, abs=2e-3), name
        assert rot[2, 2] > 0.999 or obj.shape == "sphere"


def test_a_stopped_forearm_stays_where_the_hand_is() -> None:
    rig, truth = rig_and_truth()
    lead(rig, truth, np.array([-0.3, 0.05, 0.2]), 0.6)  # stopped mid-move
    here = rig.tcp()
    rig.hand.step(1.0)
    assert np.linalg.norm(rig.tcp() - here) < 1e-3


def test_a_firm_tripod_carries_an_object_without_creeping_and_a_weak_one_loses_a_heavy_one() -> None:
    rig, truth = rig_and_truth()
    lead(rig, truth, centre("cube_medium", 0.005), 3.0)
    assert close_to(rig, 1.5) > 1.4
    lead(rig, truth, centre("cube_medium", 0.15), 2.0)
    rig.hand.step(2.0)
    truth.observe()
    held = truth.audit()["objects"]["cube_medium"]
    assert held["lifted"] and held["slid_mm"] < 1.0, held
    assert rig.object_pose("cube_medium")[0][2] > 0.1
    weak, weak_truth = rig_and_truth()
    lead(weak, weak_truth, centre("cube_large", 0.005), 3.0)
    close_to(weak, 0.15)
    lead(weak, weak_truth, centre("cube_large", 0.15), 2.0)
    assert weak.object_pose("cube_large")[0][2] < 0.05, "a 90 g cube does not stay in a 0.15 N tripod"


def test_the_wall_knocks_an_object_carried_too_low_in_the_hand() -> None:
    rig, truth = rig_and_truth()
    name = "cube_medium"
    lead(rig, truth, centre(name, 0.005), 3.0)
    close_to(rig, 1.5)
    lead(rig, truth, centre(name, 0.04), 1.0)
    lead(rig, truth, np.array([0.25, -0.12, 0.065]), 3.0, speed=0.2)
    audit = truth.audit()["objects"][name]
    assert audit["slipped"] and not audit["placed"], audit


def test_the_truth_tells_an_object_put_down_at_its_place_from_one_left_behind() -> None:
    rig, truth = rig_and_truth()
    name = "cylinder_medium"
    lead(rig, truth, centre(name, 0.005), 3.0)
    close_to(rig, 1.5)
    lead(rig, truth, centre(name, 0.16), 2.0)
    place = np.array([*SETUP.objects[name].place, SETUP.objects[name].size / 2])
    lead(rig, truth, place + [0, 0, 0.16], 3.0)
    lead(rig, truth, place + [0, 0, 0.002], 2.0)
    for _ in range(100):
        rig.hand.command_velocity(np.full(10, 0.5 * 5400), DT)
        rig.hand.step(DT)
    lead(rig, truth, place + [0, 0, 0.12], 1.0)
    rig.hand.step(0.5)
    audit = truth.audit()["objects"]
    assert audit[name]["placed"] and audit[name]["off_place_mm"] < PLACED_WITHIN * 1e3 and not audit[name]["slipped"], audit[name]
    assert not audit["cube_medium"]["placed"] and not audit["cube_medium"]["lifted"]
