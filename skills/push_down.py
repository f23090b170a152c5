"""PD — push wires down into their clips, from the given side of each clip (§3.3.7).

The closed fingertips press the wires ``side_offset`` before (−1) or past (+1)
each clip, along its channel, down to ``depth`` under the channel's centre:
the bend this makes pulls the wires over the clip through its neck, past the
retention tab.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import SNAG_DEBOUNCE, ArmName, MotionParams, retreat
from tactree.skills.wire_grasp import fingertip_pose
from tactree.trees.refs import ClipName
from tactree.trees.units import Length, Velocity

__all__ = ["PushDown", "PushDownParams"]

CLEAR_TOP = 0.012
"""Fingertip height over a clip's channel centre where the slow push begins (the clip's top is 9 mm over it) [m]."""


class PushDownParams(MotionParams):
    clips: Annotated[list[ClipName], Field(min_length=1, description="clips to push into, in order")]
    side: list[Literal[-1, 1]] = Field(description="per clip: push on its −x (−1) or +x (+1) side")
    side_offset: Annotated[Length, Field(ge=0, le=0.05, description="distance of the push point from the clip centre")] = 0.012
    depth: Annotated[Length, Field(ge=-0.01, le=0.01, description="how far under the clip's channel centre the fingertips push")] = 0.005
    push_speed: Annotated[Velocity, Field(gt=0, le=0.1, description="pushing speed")] = 0.02
    arm: ArmName = "left"

    @model_validator(mode="after")
    def _one_side_per_clip(self) -> PushDownParams:
        if len(self.side) != len(self.clips):
            raise ValueError(f"`side` has {len(self.side)} entries but `clips` has {len(self.clips)}")
        return self


@skill(
    "push_down",
    params=PushDownParams,
    summary="PD: push the routed wires down into each clip",
    resources={"arm": "{arm}", "gripper": "{arm}"},
    hold=[("force_below", {"arm": "{arm}", "limit": 28.0, "debounce": SNAG_DEBOUNCE})],
)
class PushDown(SkillBehaviour):
    params: PushDownParams

    def program(self) -> Program:
        p = self.params
        arm = self.ctx.backend.arms[p.arm]
        for k, (clip, side) in enumerate(zip(p.clips, p.side, strict=True)):
            seat = self.ctx.cell.clip_pose(clip)
            at = seat.offset(tuple(seat.rotation()[:, 0] * side * p.side_offset))
            yield arm.move_to(fingertip_pose(at, seat.p_world[2] + p.approach_height), p.speed)
            if k == 0:  # closed, the fingertips are one pusher (closed over the clip, not over what the arm left behind)
                yield self.ctx.backend.grippers[p.arm].move(0.0, 0.05, 20.0)
            yield arm.move_to(fingertip_pose(at, seat.p_world[2] + CLEAR_TOP), p.speed)
            yield arm.move_to(fingertip_pose(at, seat.p_world[2] - p.depth), p.push_speed)
            yield from retreat(arm, p.approach_height, p.speed)
        return f"pushed down at {', '.join(p.clips)}"
