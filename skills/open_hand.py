"""open_hand — open a hand along its synergy at a steady rate until it is fully open: letting go of an object put
down (thesis §5.4, the pick-and-place's step iv).

The thesis's participants opened the hand by sEMG once the object stood on the table; here the tree opens it, at
``rate`` (share of the open–closed span per second), so that a pick-and-place trial is scored on what the shared
autonomy governs, the grasp and the carry, not on how a simulated operator decides to let go.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from tactree.skills.base import Program, skill
from tactree.skills.common import HandSkill, SkillParams

__all__ = ["OpenHand", "OpenHandParams"]


class OpenHandParams(SkillParams):
    hand: str = Field("hand", description="the hand to open")
    rate: Annotated[float, Field(gt=0, le=5, description="opening speed, in spans of the open–closed synergy per second")] = 0.5


@skill("open_hand", params=OpenHandParams, resources={"hand": "{hand}"}, summary="open a hand fully along its synergy")
class OpenHand(HandSkill):
    params: OpenHandParams

    def program(self) -> Program:
        p = self.params
        hand = self.hand()
        start = self.ctx.now()
        # a whole span at ``rate`` opens any hand from fully closed; the set-points stop at the open pose
        duration = 1.0 / p.rate
        hand.set_velocity(np.asarray(hand.synergy, dtype=float) * p.rate)
        while self.ctx.now() - start < duration:
            yield None
        hand.stop()
        return f"opened in {duration:.1f} s"
