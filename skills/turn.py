"""turn — turn a velocity arm's tool about a world axis through its tool point, minimum-jerk: the wearer's forearm
unscrewing a lid (a turn about the vertical) or tilting a bottle to pour (about a horizontal axis), thesis §5.4.

The tool point is held where it was (ẋ = k (x₀ − x)) while the turn follows the profile (ω = θ̇_ref + k (θ_ref − θ)
about the axis); the skill succeeds once the
profile has ended and fails if the tool has not turned to within ``tolerance`` of ``angle`` ``settle`` seconds later
(a lid that will not go, a hand blocked).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from tactree.planners.minimum_jerk import duration_for_peak_speed, minimum_jerk
from tactree.skills.base import Program, skill
from tactree.skills.common import SkillParams, VelocityArmSkill
from tactree.skills.reach import PULL
from tactree.units import AngleDeg, Duration

__all__ = ["Turn", "TurnParams", "turned_about"]

AXES = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def turned_about(start: np.ndarray, now: np.ndarray, axis: np.ndarray) -> float:
    """The signed angle [rad] the rotation from ``start`` to ``now`` (3 × 3, world) turns about the unit ``axis``."""
    delta = now @ start.T
    angle = np.arccos(np.clip((np.trace(delta) - 1) / 2, -1.0, 1.0))
    if angle < 1e-9:
        return 0.0
    w = np.array([delta[2, 1] - delta[1, 2], delta[0, 2] - delta[2, 0], delta[1, 0] - delta[0, 1]]) / (2 * np.sin(angle))
    return float(angle * np.dot(w, axis))


class TurnParams(SkillParams):
    arm: str = Field("wearer", description="the velocity arm to turn")
    axis: Literal["x", "y", "z"] = Field("z", description="the world axis to turn about (through the tool point)")
    angle: Annotated[AngleDeg, Field(ge=-180, le=180, description="how far, right-handed about the axis (bare degrees)")]
    speed: Annotated[AngleDeg, Field(gt=0, le=360, description="peak turning speed (bare degrees per second)")] = 60.0
    tolerance: Annotated[AngleDeg, Field(gt=0, le=45, description="how close to `angle` the turn must end (bare degrees)")] = 5.0
    settle: Annotated[Duration, Field(gt=0, le=10, description="how long past the profile's end the turn may take")] = 1.0


@skill("turn", params=TurnParams, resources={"arm": "{arm}"},
       summary="turn a velocity arm's tool about a world axis (unscrew, tilt to pour), minimum-jerk")
class Turn(VelocityArmSkill):
    params: TurnParams

    def program(self) -> Program:
        p = self.params
        arm, axis = self.velocity_arm(), AXES[p.axis]
        here, start, t0 = arm.position(), arm.rotation(), self.ctx.now()
        duration = duration_for_peak_speed(abs(p.angle), p.speed)
        while True:
            t = self.ctx.now() - t0
            done = turned_about(start, arm.rotation(), axis)
            where, rate = minimum_jerk(np.zeros(1), np.array([p.angle]), duration, t)
            off = abs(p.angle - done)
            if t >= duration and off <= p.tolerance:
                arm.stop()
                return f"turned {np.degrees(done):+.0f}° about {p.axis} in {t:.1f} s"
            if t >= duration + p.settle:
                self.fail(f"turned only {np.degrees(done):+.0f}° of {np.degrees(p.angle):+.0f}° about {p.axis} "
                          f"{p.settle:g} s after the turn's end")
            arm.set_velocity(PULL * (here - arm.position()), axis * (float(rate[0]) + PULL * (float(where[0]) - done)))
            self.feedback_message = f"{np.degrees(done):+.0f}° of {np.degrees(p.angle):+.0f}° about {p.axis}"
            yield None
