"""reach — move a velocity-driven arm's tool point to an object of the cell, to its place, or home, along a
minimum-jerk path: the wearer's unhurried reach with the AR10 on their forearm (thesis §5.4, Fig. 5.4a).

The goal is where the cell file says the object stands (or is to be put down), ``height`` over its resting centre:
what the participant sees, not where the simulator put it. Every tick the arm is commanded the path's velocity plus
a pull toward the path's point, ẋ = ẋ_ref + k (x_ref − x); the skill succeeds once the path has ended with the tool
point within ``tolerance`` of the goal, and fails, saying how far off it stuck, if it is not there ``settle`` seconds
later (a hand caught on the wall, an object pressed into the table).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from tactree.planners.minimum_jerk import duration_for_peak_speed, minimum_jerk
from tactree.skills.base import Program, skill
from tactree.skills.common import SkillParams, VelocityArmSkill
from tactree.units import Duration, Length, Velocity

__all__ = ["Reach", "ReachParams", "PULL"]

PULL = 4.0
"""k: how fast a lag behind the path is taken out [1/s]."""


class ReachParams(SkillParams):
    arm: str = Field("wearer", description="the velocity arm to move")
    to: Literal["object", "place", "home"] = Field(description="where: the object as it stands, where it goes, or the "
                                                   "cell's `hand.home`")
    object: str | None = Field(None, description="the cell's object (`hand.objects`) for `to: object | place`")
    height: Annotated[Length, Field(ge=0, le=0.4, description="how far over the object's resting centre")] = 0.0
    speed: Annotated[Velocity, Field(gt=0, le=1.0, description="peak speed of the move")] = 0.3
    tolerance: Annotated[Length, Field(gt=0, le=0.05, description="how close to the goal the move must end")] = 0.005
    settle: Annotated[Duration, Field(gt=0, le=10, description="how long past the path's end the tool point may take")] = 1.0

    @model_validator(mode="after")
    def _object_named(self) -> ReachParams:
        if (self.to == "home") != (self.object is None):
            raise ValueError("name the `object` for `to: object | place`, and none for `to: home`")
        return self


@skill("reach", params=ReachParams, resources={"arm": "{arm}"},
       summary="move a velocity arm (the wearer's forearm) to an object, its place or home, minimum-jerk")
class Reach(VelocityArmSkill):
    params: ReachParams

    def program(self) -> Program:
        p = self.params
        arm = self.velocity_arm()
        goal = self._goal()
        start, t0 = arm.position(), self.ctx.now()
        duration = duration_for_peak_speed(float(np.linalg.norm(goal - start)), p.speed)
        while True:
            t = self.ctx.now() - t0
            here = arm.position()
            where, speed = minimum_jerk(start, goal, duration, t)
            off = float(np.linalg.norm(goal - here))
            if t >= duration and off <= p.tolerance:
                arm.stop()
                return f"at {p.to}{'' if p.object is None else f' of {p.object}'} +{p.height * 1e3:.0f} mm in {t:.2f} s ({off * 1e3:.1f} mm off)"
            if t >= duration + p.settle:
                self.fail(f"stuck {off * 1e3:.0f} mm from {p.to}{'' if p.object is None else f' of {p.object}'} "
                          f"{p.settle:g} s after the move's end (at {', '.join(f'{v:.3f}' for v in here)} m)")
            arm.set_velocity(speed + PULL * (where - here))
            self.feedback_message = f"{off * 1e3:.0f} mm to go, {t:.1f}/{duration:.1f} s"
            yield None

    def _goal(self) -> np.ndarray:
        p = self.params
        setup = self.ctx.cell.hand
        if setup is None:
            self.fail("this cell has no hand")
        if p.to == "home":
            return np.asarray(setup.home, dtype=float)
        if p.object not in setup.objects:
            have = ", ".join(setup.objects) or "none"
            self.fail(f"the cell has no object `{p.object}` (it has {have})")
        obj = setup.objects[p.object]
        x, y = obj.at if p.to == "object" else obj.place
        return np.array([x, y, obj.grasp_height + p.height])
