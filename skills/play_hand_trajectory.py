"""play_hand_trajectory — drive a hand along a planned joint trajectory: the reach-to-grasp of a synergy plan
(thesis ch. 7, ``plan_reach_to_grasp``) played on the hand's servos.

The plan gives each joint's closure over time (0 open, 1 closed) at the plan's rate. The hand is driven in joint
velocity, as every hand of this framework is: each tick the skill commands the velocity that brings the set-points
to the plan's closure at the next tick, from the set-points it has commanded so far; so it starts from the open hand
(``open_hand`` first, if the hand may be closed). Once the plan's end is reached the set-points are held for
``settle``, and the fingers' contact forces are reported.
"""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field

from tactree.skills.base import Program, SkillFailure, skill
from tactree.skills.common import HandSkill, SkillParams
from tactree.units import Duration

__all__ = ["PlayHandTrajectory", "PlayHandTrajectoryParams"]


class PlayHandTrajectoryParams(SkillParams):
    """The hand, the plan to play and how long to hold its end."""

    hand: str = Field("hand", description="the hand to drive")
    trajectory: Any = Field(description="a plan_reach_to_grasp result (from the blackboard): `closure` per joint over time and `rate`")
    settle: Annotated[Duration, Field(ge=0, le=10, description="how long to hold the last set-points after the plan's end")] = 0.5


def _closure(value: Any, joints: int) -> tuple[np.ndarray, float]:
    """The plan's closure (samples × joints) and rate [Hz], or the failure saying what is wrong with it."""
    if not isinstance(value, dict) or "closure" not in value or "rate" not in value:
        raise SkillFailure("a hand trajectory is a planner result with `closure` and `rate` entries (plan_reach_to_grasp's)")
    closure = np.asarray(value["closure"], dtype=float)
    if closure.ndim != 2 or len(closure) < 2 or not np.all(np.isfinite(closure)):
        raise SkillFailure(f"a hand trajectory's closure is samples × joints; got an array of shape {closure.shape}")
    if closure.shape[1] != joints:
        raise SkillFailure(f"the plan is for a hand of {closure.shape[1]} joints (the {value.get('hand', '?')}); this hand has {joints}")
    rate = float(value["rate"])
    if not rate > 0:
        raise SkillFailure(f"a hand trajectory's rate must be positive; got {value['rate']}")
    return np.clip(closure, 0.0, 1.0), rate  # the set-points stop at the joints' ranges anyway


@skill("play_hand_trajectory", params=PlayHandTrajectoryParams, resources={"hand": "{hand}"},
       summary="drive a hand along a planned joint trajectory (a reach-to-grasp synergy plan)")
class PlayHandTrajectory(HandSkill):
    params: PlayHandTrajectoryParams

    def program(self) -> Program:
        p = self.params
        hand = self.hand()
        span = -np.asarray(hand.synergy, dtype=float)  # closing moves the set-points by closed − open
        closure, rate = _closure(p.trajectory, len(span))
        times = np.arange(len(closure)) / rate
        commanded, velocity = np.zeros(len(span)), np.zeros(len(span))
        start = last = self.ctx.now()
        tick = 1.0 / rate  # until the first tick's length is known
        while (now := self.ctx.now()) - start < times[-1]:
            commanded += (now - last) * velocity  # where the set-points went since the last tick (closure)
            tick, last = (now - last) or tick, now
            ahead = min(now - start + tick, times[-1])
            target = np.array([np.interp(ahead, times, closure[:, j]) for j in range(len(span))])
            velocity = (target - commanded) / tick
            hand.set_velocity(velocity * span)
            self.feedback_message = f"at {now - start:.2f} s of {times[-1]:.2f} s"
            yield None
        commanded += (self.ctx.now() - last) * velocity
        hand.stop()
        settled = self.ctx.now()
        while self.ctx.now() - settled < p.settle:
            yield None
        forces = np.linalg.norm(np.asarray(hand.tactile(), dtype=float), axis=1)
        self.metrics = {"contact": float(forces.max()), "closure": float(commanded.mean())}
        return f"played {times[-1]:.1f} s of {len(span)} joints; strongest finger reading {forces.max():.2f}"
