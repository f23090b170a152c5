"""G — grasp ``wires`` wires of a placed branch near its connector (§3.3.7).

The fingers close at the coordinate P_g = −0.5·l + e + p·n of Eq. 3.5 above
the connector's holder; with ``proximity: true`` the fingertip time-of-flight
sensor must see a wire between the fingers before they close.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from tactree.planners.grasp_geometry import grasp_coordinate
from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import ArmName, GripForce, MotionParams, approach, retreat, set_gripper
from tactree.trees.refs import BranchName
from tactree.trees.units import Length, LengthMM

__all__ = ["GraspWires", "GraspWiresParams"]


class GraspWiresParams(MotionParams):
    pick_from: BranchName = Field(description="branch whose wires are grasped")
    wires: Annotated[int, Field(ge=1, le=64, description="number of wires n to grasp (Eq. 3.5)")]
    proximity: bool = Field(False, description="check with the proximity sensor that wires are between the fingers")
    max_distance: Annotated[LengthMM, Field(gt=0, description="proximity reading that counts as a wire (bare mm)")] = 10e-3
    height: Length | None = Field(None, description="grasp coordinate P_g; computed with Eq. 3.5 when not given")
    standoff: Annotated[Length, Field(ge=0, le=0.2, description="distance from the holder along the wires")] = 0.03
    grip_force: GripForce = 10.0
    arm: ArmName = "left"


@skill(
    "grasp_wires",
    params=GraspWiresParams,
    summary="G: grasp n wires next to the connector at the height of Eq. 3.5",
    resources={"arm": "{arm}", "gripper": "{arm}"},
    post=[("grasped", {"gripper": "{arm}"})],
)
class GraspWires(SkillBehaviour):
    params: GraspWiresParams

    def program(self) -> Program:
        p = self.params
        cell = self.ctx.cell
        arm, gripper = self.ctx.backend.arms[p.arm], self.ctx.backend.grippers[p.arm]
        branch = cell.branches[p.pick_from]
        if p.wires > branch.wires:
            self.fail(f"branch `{p.pick_from}` has {branch.wires} wires, cannot grasp {p.wires}")
        conn = cell.connector(p.pick_from)
        z = p.height if p.height is not None else grasp_coordinate(conn.length, conn.first_wire_offset, conn.pitch, p.wires)
        target = cell.holder_for(p.pick_from).pose.pose().offset((p.standoff, 0.0, z))
        yield from set_gripper(gripper, 0.03)
        yield from approach(arm, target, p.approach_height, p.speed)
        if p.proximity:
            distance = gripper.proximity()
            if distance is None or distance > p.max_distance:
                seen = "nothing in range" if distance is None else f"{distance * 1e3:.1f} mm"
                self.fail(f"no wire between the fingers: proximity {seen} > {p.max_distance * 1e3:.1f} mm")
        yield from set_gripper(gripper, 0.0, force=p.grip_force)
        yield from retreat(arm, 0.01, p.speed)
        return f"grasped {p.wires} wires of {p.pick_from} at P_g = {z * 1e3:.1f} mm"
