"""The UB-Hand-IV-like hand and the grasp rig of thesis ch. 7: the hand's joints and tendon couplings, a closing that
stops where the fingers meet the object, and the hold test that judges a grasp by physics."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.sim.grasp_rig import HAND_JOINTS, GraspObject, build_grasp_rig
from tactree.sim.ubhand import DIP_COUPLING, JOINTS

ACROSS = (0.7071, 0.7071, 0.0, 0.0)


def wrap_targets() -> np.ndarray:
    """Every finger closed, the thumb opposed: a power wrap."""
    q = {"thumb/rot": 1.2, "thumb/abd": 0.4, "thumb/mcp": 1.2}
    q |= {f"{f}/{j}": 1.5 if j != "abd" else 0.0 for f in ("index", "middle", "ring", "little") for j in ("abd", "mcp", "pip")}
    return np.array([q[j] for j in JOINTS])


def test_the_ubhand_has_fifteen_actuated_joints_three_per_digit() -> None:
    rig = build_grasp_rig("ubhand", GraspObject("sphere", (0.01,), (0.0, 0.0, 0.3)))
    assert len(JOINTS) == 15 and rig.model.nu == 15
    assert [j.split("/")[0] for j in JOINTS] == [d for d in ("thumb", "index", "middle", "ring", "little") for _ in range(3)]
    ar10 = build_grasp_rig("ar10", GraspObject("sphere", (0.01,), (0.0, 0.3, 0.0)))
    assert ar10.model.nu == len(HAND_JOINTS["ar10"]) == 10
    np.testing.assert_allclose(ar10.ranges, np.tile([[0.0, 1.4], [0.0, 1.2]], (5, 1)))


def test_the_distal_joint_follows_the_middle_one_through_the_tendon_coupling() -> None:
    rig = build_grasp_rig("ubhand", GraspObject("sphere", (0.01,), (0.0, 0.0, 0.3)))  # out of the fingers' way
    targets = np.zeros(15)
    targets[JOINTS.index("index/pip")] = 1.0
    rig.close(targets)
    pip, dip = rig.data.joint("index/pip").qpos[0], rig.data.joint("index/dip").qpos[0]
    assert pip == pytest.approx(1.0, abs=0.05)
    assert dip == pytest.approx(DIP_COUPLING * pip, abs=0.02)


def test_fingers_stop_where_they_meet_the_object_and_the_wrap_holds_its_weight() -> None:
    rig = build_grasp_rig("ubhand", GraspObject("cylinder", (0.02, 0.06), (0.07, 0.0, 0.03), quat=ACROSS, mass=0.15))
    targets = wrap_targets()
    rest = rig.close(targets)
    flexion = [JOINTS.index(f"{f}/pip") for f in ("index", "middle", "ring", "little")]
    assert np.all(rest[flexion] < targets[flexion] - 0.2), "the cylinder stops the fingers short of their set-points"
    force, digits = rig.contact()
    assert force > 1.0 and len(digits) >= 4
    outcome = rig.hold_test()
    assert outcome.held and outcome.drift_mm < 5


def test_an_open_hand_drops_the_object_once_its_weight_comes_on() -> None:
    rig = build_grasp_rig("ubhand", GraspObject("cylinder", (0.02, 0.06), (0.07, 0.0, 0.03), quat=ACROSS, mass=0.15))
    outcome = rig.hold_test()
    assert not outcome.held and outcome.drift_mm > 50 and outcome.digits == 0


def test_a_rig_used_again_starts_with_its_object_waiting_again() -> None:
    rig = build_grasp_rig("ubhand", GraspObject("cylinder", (0.02, 0.06), (0.07, 0.0, 0.03), quat=ACROSS, mass=0.15))
    wrap = np.linspace(np.zeros(15), wrap_targets(), 150)
    first = rig.execute(wrap, rate=100.0)
    dropped = rig.hold_test()  # already held: the object stays released until the rig is placed again
    second = rig.execute(wrap, rate=100.0)
    assert first.held and dropped.held and second.held
    assert second.drift_mm == pytest.approx(first.drift_mm, abs=0.5)
    assert rig.execute(np.zeros((50, 15)), rate=100.0).drift_mm > 50, "an open hand drops it again, from where it waited"


def test_a_played_trajectory_ends_at_its_last_posture() -> None:
    rig = build_grasp_rig("ar10", GraspObject("sphere", (0.01,), (0.0, 0.3, 0.0)))  # nowhere near the fingers
    goal = np.tile([0.6, 0.4], 5)
    rig.execute(np.linspace(np.zeros(10), goal, 100), rate=100.0)
    np.testing.assert_allclose(rig.angles(), goal, atol=0.1)  # the AR10's soft servos lag their set-points (sim/hands.py)
