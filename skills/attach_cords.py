"""attach_cords — hook elastic cords of a cord cell on the arm's flange, unhooking the others (thesis §2.3: the
operator re-hooks the cords between the experiments)."""

from __future__ import annotations

from pydantic import Field

from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import SkillParams

__all__ = ["AttachCords", "AttachCordsParams"]


class AttachCordsParams(SkillParams):
    cords: list[str] = Field(description="the cell's cords to hook on the flange ([] unhooks them all)")


@skill("attach_cords", params=AttachCordsParams, summary="hook elastic cords of a cord cell on the arm's flange (ch. 2)")
class AttachCords(SkillBehaviour):
    params: AttachCordsParams

    def program(self) -> Program:
        p = self.params
        attach = getattr(self.ctx.backend, "attach", None)
        if attach is None:
            self.fail(f"cell `{self.ctx.cell.name}` has no cords to attach")
        unknown = [n for n in p.cords if n not in self.ctx.cell.cords]
        if unknown:
            self.fail(f"the cell has no cord {', '.join(f'`{n}`' for n in unknown)} (it has {', '.join(self.ctx.cell.cords)})")
        attach(p.cords)
        yield None
        return f"hooked {', '.join(p.cords) or 'no cord'}"
