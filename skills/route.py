"""R — route a grasped wire group through its clips (§3.3.7, Figs. 3.9–3.10).

For each clip the gripper makes two linear moves (to a pre-position shifted
by ``offset``, then over the clip entry) and a circular motion that keeps the
wires taut while they enter the clip's V-shaped mouth, with the tool rotated
by ``rotation`` and an optional sideways step given by ``lateral``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field

from tactree.backend import Pose
from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import ArmName, MotionParams
from tactree.trees.refs import BranchName, ClipName
from tactree.trees.units import AngleDeg, Length, Velocity

__all__ = ["Route", "RouteParams", "arc_waypoints"]

Vec3 = Annotated[list[Length], Field(min_length=3, max_length=3)]


class RouteParams(MotionParams):
    pick_from: BranchName = Field(description="branch whose grasped wires are routed")
    clips: Annotated[list[ClipName], Field(min_length=1, description="clips to pass through, in order")]
    up_hole: bool = Field(False, description="enter each clip from below its retention tab")
    offset: Vec3 = Field([0.0, 0.0, 0.0], description="pre-position of each entry relative to the clip")
    rotation: Annotated[list[AngleDeg], Field(min_length=3, max_length=3, description="tool rotation at the clip (bare deg)")] = [0.0, 0.0, 0.0]
    lateral: Annotated[list[Literal[-1, 0, 1]], Field(min_length=3, max_length=3, description="direction of the optional sideways step (Fig. 3.10)")] = [0, 0, 0]
    lateral_step: Annotated[Length, Field(ge=0, le=0.05, description="length of the sideways step")] = 0.01
    radius: Annotated[Length, Field(gt=0, le=0.1, description="radius of the circular entry motion")] = 0.02
    route_speed: Annotated[Velocity, Field(gt=0, le=0.3, description="speed while the wires are under tension")] = 0.05
    arm: ArmName = "left"


def arc_waypoints(center: Pose, radius: float, start_height: float, steps: int = 4) -> list[Pose]:
    """Points of a quarter circle in the clip's vertical x–z plane ending on ``center`` (Fig. 3.9)."""
    out = []
    for i in range(1, steps + 1):
        phi = 0.5 * math.pi * i / steps
        dx = -radius * math.cos(phi)
        dz = start_height * (1.0 - math.sin(phi))
        out.append(center.offset((dx, 0.0, dz)))
    return out


@skill(
    "route",
    params=RouteParams,
    summary="R: route grasped wires through clips with linear moves and a circular entry",
    resources={"arm": "{arm}", "gripper": "{arm}"},
    hold=[("force_below", {"arm": "{arm}", "limit": 28.0})],
)
class Route(SkillBehaviour):
    params: RouteParams

    def program(self) -> Program:
        p = self.params
        arm = self.ctx.backend.arms[p.arm]
        entry_height = -0.004 if p.up_hole else 0.01
        for clip in p.clips:
            seat = self.ctx.cell.clip_pose(clip)
            turned = Pose(seat.p_world, tuple(a + b for a, b in zip(seat.rpy_world, p.rotation, strict=True)))  # type: ignore[arg-type]
            yield arm.move_to(turned.offset(tuple(p.offset)).offset((0.0, 0.0, p.approach_height)), p.speed)
            yield arm.move_to(turned.offset((-p.radius, 0.0, p.radius + entry_height)), p.route_speed)
            for waypoint in arc_waypoints(turned.offset((0.0, 0.0, entry_height)), p.radius, p.radius):
                yield arm.move_to(waypoint, p.route_speed)
            if any(p.lateral):
                step = tuple(d * p.lateral_step for d in p.lateral)
                yield arm.move_to(arm.pose().offset(step), p.route_speed)
        return f"routed {p.pick_from} through {', '.join(p.clips)}"
