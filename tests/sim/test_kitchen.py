"""The recipe objects of thesis §5.4 / §6.3.4 (``sim/kitchen.py``) in the kitchen cell: the lid turns only in a grip
and comes free after a quarter turn, a bottle's wall keeps a dent only when pressed past its ``crumple`` force, a
tilted bottle pours into the jar or onto the table, and the free hand's unscrewing turns a bottle nobody holds."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import tactree
from tactree.cell import HandSetup
from tactree.perception.vibrotactile import grip_strength
from tactree.sim.kitchen import CRUMPLED, LID_TURN
from tactree.sim.wearable import WearableRig, WearableTruth, build_wearable
from tests.conftest import TASK_SPECS

SETUP: HandSetup = tactree.load(TASK_SPECS / "recipe_ar10.yaml").cell.hand  # type: ignore[assignment]
DT = 0.01


def cell() -> tuple[WearableRig, WearableTruth]:
    rig = build_wearable(SETUP, 0)
    return rig, WearableTruth(rig, None)


def step(rig: WearableRig, truth: WearableTruth, seconds: float) -> None:
    for _ in range(int(round(seconds / DT))):
        if rig.free_hand is not None:
            rig.free_hand.apply()
        rig.hand.step(DT)
        rig.kitchen.update()  # type: ignore[union-attr]
        truth.observe()


def hand_round_the_lid(rig: WearableRig, truth: WearableTruth, grip: float) -> None:
    """Lead the hand round the lid and close it until the thumb reads ``grip`` (0: leave it open)."""
    lid = SETUP.objects["jar"]
    goal = np.array([*lid.at, lid.grasp_height + 0.005])
    for target in (goal + [0, 0, 0.08], goal):
        for _ in range(200):
            rig.command_velocity(np.clip(4 * (target - rig.tcp()), -0.3, 0.3), DT)
            step(rig, truth, DT)
    rig.hold_arm()
    while grip and grip_strength(rig.hand.tactile()[0]) < grip:
        rig.hand.command_velocity(np.full(10, -0.1 * 5400), DT)
        step(rig, truth, DT)
    step(rig, truth, 0.5)


def turn_forearm(rig: WearableRig, truth: WearableTruth, degrees: float) -> None:
    for _ in range(int(round(abs(degrees) / 60 / DT))):
        rig.command_rotation(np.array([0, 0, np.sign(degrees) * np.radians(60)]), DT)
        step(rig, truth, DT)


def lid_angle(rig: WearableRig) -> float:
    return float(rig.data.joint("object/jar/turn").qpos[0])


def test_the_lid_does_not_turn_without_a_grip() -> None:
    rig, truth = cell()
    hand_round_the_lid(rig, truth, 0.0)
    turn_forearm(rig, truth, 90)
    assert abs(lid_angle(rig)) < np.radians(3)
    assert not truth.audit()["objects"]["jar"]["unscrewed"]


def test_a_firm_grip_turns_the_lid_and_a_quarter_turn_frees_it() -> None:
    rig, truth = cell()
    hand_round_the_lid(rig, truth, 2.2)
    turn_forearm(rig, truth, 120)
    assert lid_angle(rig) >= LID_TURN - 1e-3
    lid = SETUP.objects["jar"]
    for _ in range(150):
        rig.command_velocity(np.array([0, 0, 0.1]), DT)
        step(rig, truth, DT)
    audit = truth.audit()["objects"]["jar"]
    assert audit["unscrewed"] and audit["opened"], audit
    assert rig.object_pose("jar")[0][2] > lid.grasp_height + 0.05


def squeeze(force: float) -> float:
    """Press the bottle's two dent panels toward each other with ``force`` [N] each for 1 s, let go; the kept dent [m]."""
    rig, truth = cell()
    minus, plus = (rig.model.body(f"object/bottle/panel{s}").id for s in "-+")
    for _ in range(100):
        rig.data.xfrc_applied[minus, :3] = [0, force, 0]
        rig.data.xfrc_applied[plus, :3] = [0, -force, 0]
        step(rig, truth, DT)
    rig.data.xfrc_applied[:] = 0
    step(rig, truth, 0.5)
    return rig.kitchen.dent("bottle")  # type: ignore[union-attr]


def test_the_bottle_crumples_above_its_force_and_not_below() -> None:
    crumple = SETUP.objects["bottle"].crumple
    assert squeeze(0.8 * crumple) < 1e-4
    assert squeeze(1.3 * crumple) >= CRUMPLED


def tilted_bottle_over(rig: WearableRig, xy: tuple[float, float]) -> None:
    """Put the bottle in the air at 80° of tilt, its mouth over ``xy``, gravity off so it stays."""
    bottle = SETUP.objects["bottle"]
    tilt = np.radians(80)
    axis = np.array([0, -np.sin(tilt), np.cos(tilt)])
    centre = np.array([*xy, 0.25]) - axis * bottle.height / 2  # type: ignore[operator]
    joint = rig.model.joint("object/bottle")
    rig.data.qpos[joint.qposadr[0]:joint.qposadr[0] + 7] = [*centre, np.cos(tilt / 2), np.sin(tilt / 2), 0, 0]
    rig.model.opt.gravity[:] = 0.0
    mujoco.mj_forward(rig.model, rig.data)


@pytest.mark.parametrize(("where", "into"), [("jar", True), ("table", False)])
def test_a_tilted_bottle_pours_into_the_jar_only_over_its_opening(where: str, into: bool) -> None:
    rig, truth = cell()
    jar = SETUP.objects["jar"]
    tilted_bottle_over(rig, tuple(jar.at) if where == "jar" else (0.2, -0.2))
    step(rig, truth, 4.0)
    poured = truth.audit()["objects"]["bottle"]
    assert (poured["poured"] > 0.9) == into and (poured["spilled"] > 0.9) != into, poured


def test_the_free_hand_unscrewing_the_cap_turns_a_bottle_nobody_holds() -> None:
    rig, truth = cell()
    start = rig.object_pose("bottle")[1]
    rig.free_hand.start("unscrew_cap", "bottle")  # type: ignore[union-attr]
    step(rig, truth, 1.5)
    now = rig.object_pose("bottle")[1]
    assert np.degrees(np.arccos(np.clip((np.trace(now @ start.T) - 1) / 2, -1, 1))) > 20
