"""Seeing where a picked connector sits in the gripper (thesis §4.2.2: the stereo pair near the end effector
"compensates for grasp-induced misalignments"): the pair's images give the held housing's 6D pose
(:mod:`~tactree.perception.stereo_pose`), and its offset from the nominal grasp (the housing's centre ``grasp_height``
below the pads' centre, square to the tool) is how far the insertion must aim the other way.

Only the position is compensated: at the default rig (1280 × 960 px) the estimate's position came within 0.2 mm of
the simulator's truth and its rotation 0.8° off on average (up to 1.7°), no better than the pads hold a housing
square (docs/benchmarks.md, "The stereo pair").
"""

from __future__ import annotations

import numpy as np

from tactree.cell import ConnectorType
from tactree.errors import PerceptionError
from tactree.geometry import TOOL_DOWN, Pose
from tactree.perception.stereo_pose import HousingPose, estimate_housing_pose
from tactree.skills.base import SkillBehaviour

__all__ = ["nominal_grasp", "held_offset", "world_offset", "in_mm"]


def nominal_grasp(conn: ConnectorType) -> tuple[np.ndarray, np.ndarray]:
    """Where a housing of ``conn`` sits in a nominal grasp, in the tool frame: the connector frame's rotation (its z
    up the tool, its x along the tool's x) and origin (``grasp_height`` out along the tool's axis)."""
    return TOOL_DOWN.copy(), np.array([0.0, 0.0, conn.grasp_height])


def held_offset(node: SkillBehaviour, arm: str, branch: str, conn: ConnectorType) -> tuple[np.ndarray, HousingPose]:
    """The held housing of ``branch`` as ``arm``'s stereo pair sees it now: its offset from the nominal grasp in the
    tool frame [m], and the pose estimate. Fails the node when the cell has no pair there or the pair sees no housing."""
    backend, cell = node.ctx.backend, node.ctx.cell
    pair = backend.stereo.get(arm)
    if pair is None:
        if cell.stereo is not None and cell.stereo.arm == arm:
            node.fail(f"`vision` needs the stereo pair of cell `{cell.name}`, which the {backend.name} backend does not serve")
        node.fail(f"`vision` needs a stereo pair on the {arm} arm: cell `{cell.name}` has no `stereo:` block for it")
    nominal = nominal_grasp(conn)
    try:
        pose = estimate_housing_pose(pair.capture(), pair.cameras, conn.housing(), nominal)
    except PerceptionError as exc:
        node.fail(f"the stereo pair could not measure the held {branch}: {exc}")
    return pose.position - nominal[1], pose


def world_offset(offset: np.ndarray, tool: Pose) -> np.ndarray:
    """A tool-frame ``offset`` [m] in world axes, with the tool at ``tool``'s orientation."""
    return tool.rotation() @ TOOL_DOWN @ np.asarray(offset, dtype=float)


def in_mm(offset: np.ndarray) -> str:
    """An offset [m] for a message: its components in mm, signed."""
    return "(" + ", ".join(f"{x * 1e3:+.2f}" for x in offset) + ")"
