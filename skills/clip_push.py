"""Pushing routed wires through a clip's neck with the closed fingertips (§3.3.7): R after each clip, and PD.

The fingertips press the wires down a little way along the channel from
the clip; the bend this makes pulls the wires over the clip through its
neck, past the retention tab. The tool is turned a quarter turn from the
clip's frame for it, so the slit between the closed fingertips runs across
the wires: along them, a wire wedges into the slit, the fingers close on
it, and the retreat lifts it back out of the clip.
"""

from __future__ import annotations

import math

from tactree.backend import Arm, Pose
from tactree.skills.base import Program
from tactree.skills.wire_grasp import fingertip_pose

__all__ = ["CLEAR_TOP", "MIN_PUSH_OFFSET", "push_pose", "push_into_clip"]

CLEAR_TOP = 0.012
"""Fingertip height over a clip's channel centre where the slow push begins (the clip's top is 9 mm over it) [m]."""
PUSH_YAW = math.pi / 2
"""Turn of the tool about the vertical from the clip's frame while it pushes [rad]."""
MIN_PUSH_OFFSET = 0.016
"""Nearest a push may be to a clip's centre along its channel [m]: turned, the closed fingertips reach 11 mm along
the wires either side of the tool, and the clip is 8 mm long; nearer, they press on the clip itself."""


def push_pose(seat: Pose, along: float) -> Pose:
    """Where the fingertips push: ``along`` the clip's channel from its centre (negative: before it), tool turned."""
    return seat.offset(tuple(seat.rotation()[:, 0] * along), (0.0, 0.0, PUSH_YAW))


def push_into_clip(arm: Arm, seat: Pose, along: float, depth: float, *, speed: float, push_speed: float,
                   approach_height: float) -> Program:
    """Come down over the push point, press the wires to ``depth`` under the channel's centre at ``push_speed``,
    and go back up to ``approach_height`` over the channel. The fingers must be closed already."""
    at = push_pose(seat, along)
    z = seat.p_world[2]
    yield arm.move_to(fingertip_pose(at, z + approach_height), speed)
    yield arm.move_to(fingertip_pose(at, z + CLEAR_TOP), speed)
    yield arm.move_to(fingertip_pose(at, z - depth), push_speed)
    yield arm.move_to(fingertip_pose(at, z + approach_height), speed)
    return None
