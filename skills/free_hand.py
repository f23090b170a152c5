"""free_hand — the operator does something with their own free hand while the robot hand holds an object: unscrews
the held bottle's cap, or pours the jar into the held glass (thesis §5.4's recipe, steps iii and v).

The skill tells the operator what to do (:meth:`~tactree.backend.HumanInterface.instruct`) and waits ``duration``;
the robot hand holds its pose meanwhile, so what the free hand does (the cap's torque, the poured contents' weight)
is resisted by the grip alone. Guard it with ``hold:`` grip conditions to fail on a grip lost or crushed.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import SkillParams
from tactree.units import Duration

__all__ = ["FreeHand", "FreeHandParams"]


class FreeHandParams(SkillParams):
    action: Literal["unscrew_cap", "pour_into"] = Field(description="what the free hand does: unscrew the held object's cap, "
                                                         "or pour into the held object")
    object: str = Field(description="the held object (the cell's `hand.objects`)")
    duration: Annotated[Duration, Field(gt=0, le=60, description="how long it takes")] = 2.0


@skill("free_hand", params=FreeHandParams, summary="the operator's free hand unscrews a held bottle's cap or pours into a held glass")
class FreeHand(SkillBehaviour):
    params: FreeHandParams

    def program(self) -> Program:
        p = self.params
        human = self.ctx.backend.human
        if human is None:
            self.fail("this cell has no operator to ask")
        setup = self.ctx.cell.hand
        if setup is None or p.object not in setup.objects:
            self.fail(f"the cell has no object `{p.object}`")
        human.instruct(f"{p.action} {p.object}")
        start = self.ctx.now()
        while self.ctx.now() - start < p.duration:
            yield None
        return f"{p.action.replace('_', ' ')} {p.object}: {p.duration:g} s"
