"""PD — push wires down into their clips, from the given side of each clip (§3.3.7)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import ArmName, MotionParams, approach, retreat
from tactree.trees.refs import ClipName
from tactree.trees.units import Length, Velocity

__all__ = ["PushDown", "PushDownParams"]


class PushDownParams(MotionParams):
    clips: Annotated[list[ClipName], Field(min_length=1, description="clips to push into, in order")]
    side: list[Literal[-1, 1]] = Field(description="per clip: push on its −x (−1) or +x (+1) side")
    side_offset: Annotated[Length, Field(ge=0, le=0.05, description="distance of the push point from the clip centre")] = 0.012
    depth: Annotated[Length, Field(ge=0, le=0.05, description="how far below the clip top the finger pushes")] = 0.005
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
    hold=[("force_below", {"arm": "{arm}", "limit": 28.0})],
)
class PushDown(SkillBehaviour):
    params: PushDownParams

    def program(self) -> Program:
        p = self.params
        arm = self.ctx.backend.arms[p.arm]
        for clip, side in zip(p.clips, p.side, strict=True):
            target = self.ctx.cell.clip_pose(clip).offset((side * p.side_offset, 0.0, -p.depth))
            yield from approach(arm, target, p.approach_height, p.speed, slow=p.push_speed)
            yield from retreat(arm, p.approach_height, p.speed)
        return f"pushed down at {', '.join(p.clips)}"
