"""The PbD cell's arm (Franka Emika's DH table): its ready pose points the gripper down over the table, a Cartesian
velocity command moves the tool-centre point that way with the orientation held, the joint limits bound it, and the
blocks are the two sizes the cell names."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.sim.panda import BLOCK_AT, BLOCKS, PANDA_LIMITS, TABLE_TOP, build_panda


def test_ready_pose_points_the_gripper_down_above_the_table() -> None:
    rig = build_panda()
    assert rig.tcp()[2] > TABLE_TOP + 0.3
    np.testing.assert_allclose(rig.tcp_rotation()[:, 2], [0, 0, -1], atol=1e-3)
    left, right = rig.data.site("left/pad").xpos, rig.data.site("right/pad").xpos
    assert abs(left[1] - right[1]) > 0.08 and abs(left[0] - right[0]) < 1e-3, "the jaws open across world y"


@pytest.mark.parametrize("direction", [(1, 0, 0), (0, 1, 0), (0, 0, -1)])
def test_a_velocity_command_moves_the_tool_that_way(direction: tuple[int, int, int]) -> None:
    rig = build_panda()
    start = rig.tcp()
    for _ in range(100):
        rig.command_velocity(0.1 * np.array(direction, dtype=float), 0.01)
        rig.step(0.01)
    moved = rig.tcp() - start
    assert np.dot(moved, direction) == pytest.approx(0.1, abs=0.01)
    assert np.linalg.norm(moved - np.dot(moved, direction) * np.array(direction)) < 0.003
    np.testing.assert_allclose(rig.tcp_rotation()[:, 2], [0, 0, -1], atol=5e-3)


def test_the_set_points_stay_inside_the_joint_limits() -> None:
    rig = build_panda()
    for _ in range(300):
        rig.command_velocity(np.array([1.0, 0.0, 0.0]), 0.01)  # far out of reach
        rig.step(0.01)
    assert np.all(rig.arm_setpoint >= PANDA_LIMITS[:, 0]) and np.all(rig.arm_setpoint <= PANDA_LIMITS[:, 1])


@pytest.mark.parametrize("block", sorted(BLOCKS))
def test_the_block_rests_on_the_table_where_the_cell_puts_it(block: str) -> None:
    rig = build_panda(block)
    pos, rot = rig.block_pose()
    np.testing.assert_allclose(pos, [*BLOCK_AT, TABLE_TOP + BLOCKS[block][2]], atol=1e-3)
    assert rot[2, 2] > 0.999


def test_an_unknown_block_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown block"):
        build_panda("brick")
