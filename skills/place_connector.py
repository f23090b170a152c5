"""PC — pick a branch from the warehouse and lock its connector in its holder (§3.2.1, §3.4.1).

The connector is grasped at its ``grasp_height`` (cell data), at its
nominal place or, with ``locate``, where the fingertip ToF finds it hanging
(:mod:`tactree.skills.connector_locate`), carried above its holder and
pushed along the holder's insertion axis at ``vel_max`` while the tactile
indicator ‖I_c‖ (Eq. 3.1–3.2) is watched. The rest position
(x_c0, y_c0) of Eq. 3.1 is the centroid of the loaded pad once the connector
is held and before it touches the holder. Passing ``indicator_threshold``
means the snap-fit tabs gave way and the connector bottomed in its seat
(0.20 mm LU11, 0.25 mm LU10, 0.30 mm MO6 in §3.4.1), and a short pull
test then proves the tabs latched (:mod:`tactree.skills.guarded_insertion`).
Reaching ``max_travel`` first, a wrist force at the slip limit (≈ 28 N,
Fig. 3.4) or a connector that comes up freely fails the skill with the
values seen, the connector still in the gripper, so a recovery
(``insert_connector`` with a search pattern) can go on from there.

With ``vision`` the cell's stereo pair measures the lifted housing in the
gripper and the insertion is aimed to cancel its offset from the nominal
grasp (:mod:`tactree.skills.connector_vision`, thesis §4.2.2).
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from tactree.cell_refs import BranchName
from tactree.geometry import Pose
from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import ArmName, GripForce, MotionParams, approach, retreat, set_gripper
from tactree.skills.connector_locate import GRASP_OPENING, locate_connector
from tactree.skills.connector_vision import held_offset, in_mm, world_offset
from tactree.skills.guarded_insertion import RELEASE_GAP, InsertionLimits, insert_at, insertion_frames
from tactree.units import ComplianceMM, Force, Length, LengthMM, Velocity

__all__ = ["PlaceConnector", "PlaceConnectorParams", "PULL_FORCE"]

SLIDE_SPEED = 0.02
"""Speed of the open fingers sliding on around a located housing to the grasp point [m/s]."""
PULL_FORCE = 8.0
"""Default tension that proves latching [N]. On the simulated holders latched tabs hold more than 15 N within the
3 mm pull, while a housing jammed 1–2 mm short of its seat on a tab or a pocket edge gives way at 0.9–1.5 N
(holder-offset grid in docs/benchmarks.md); 8 N keeps clear of both and of the 28 N slip."""


class InsertionParams(MotionParams):
    """How one insertion is pushed and judged (shared by PC and its search recovery)."""

    connector: BranchName = Field(description="branch whose connector is placed (cell branch name)")
    vel_max: Annotated[Velocity, Field(ge=-0.1, le=0.1, description="insertion speed; the sign is ignored (Fig. 3.14 writes −0.01)")] = 0.01
    indicator_threshold: Annotated[LengthMM, Field(gt=0, le=5e-3, description="‖I_c‖ that signals locking (bare numbers in mm)")] = 0.2e-3
    max_travel: Annotated[Length, Field(gt=0, le=0.05, description="insertion travel limit")] = 0.02
    slip_force: Annotated[Force, Field(gt=0, description="wrist force that aborts the insertion (slip, Fig. 3.4)")] = 28.0
    grip_force: GripForce = 20.0
    verify: bool = Field(True, description="prove latching: stop at hard stops, fail those far short of the seat, then pull-test (false: the indicator alone, as in the thesis)")
    pull_test: Annotated[Length, Field(gt=0, le=0.01, description="lift of the pull test that proves the tabs latched")] = 3e-3
    pull_force: Annotated[Force, Field(gt=0, le=28, description="tension during the pull test that proves latching")] = PULL_FORCE
    compliance: Annotated[ComplianceMM, Field(ge=0, le=5e-3, description="sideways give of the arm per newton of side force while pushing (bare mm/N; 0: stiff, as the thesis's arm)")] = 0.0
    arm: ArmName = "left"

    def limits(self, seat_depth: float, width: float) -> InsertionLimits:
        """The limits of one insertion into a holder ``seat_depth`` deep of a connector ``width`` wide [m]."""
        return InsertionLimits(abs(self.vel_max) or 0.01, self.indicator_threshold, self.max_travel, self.slip_force, seat_depth,
                               self.verify, self.pull_test, self.pull_force, width + RELEASE_GAP, self.grip_force, self.compliance)


class PlaceConnectorParams(InsertionParams):
    locate: bool = Field(False, description="find the hung housing with the fingertip ToF and grasp it where it is "
                                            "(false: at its nominal place, as the thesis's PC)")
    wire_lead: Annotated[Length, Field(ge=0, le=0.3, description="how far on the wires' side the carried branch comes in from, so they trail out behind it")] = 0.1
    arm: ArmName = "left"
    vision: bool = Field(False, description="measure the picked housing in the gripper with the cell's stereo pair (thesis "
                         "§4.2.2) and aim the insertion to cancel its offset from the nominal grasp")
    via: list[Annotated[list[Length], Field(min_length=3, max_length=3)]] = Field(
        default_factory=list, description="a taught carry (a programming session's, thesis ch. 4): the lifted branch "
        "passes through these points [m] before it comes in to the holder")


@skill(
    "place_connector",
    params=PlaceConnectorParams,
    summary="PC: pick a branch and insert its connector into its holder until the tactile indicator rises",
    resources={"arm": "{arm}", "gripper": "{arm}"},
)
class PlaceConnector(SkillBehaviour):
    params: PlaceConnectorParams

    def program(self) -> Program:
        p = self.params
        backend = self.ctx.backend
        arm, gripper = backend.arms[p.arm], backend.grippers[p.arm]
        cell = self.ctx.cell
        branch = cell.branches[p.connector]
        conn = cell.connector(p.connector)
        holder = cell.holder_for(p.connector)
        lift = (0.0, 0.0, conn.grasp_height)

        found = ""
        if p.locate:
            grasp, offset = yield from locate_connector(self, arm, gripper, cell, p.connector, speed=p.speed,
                                                        approach_height=p.approach_height)
            yield arm.move_to(grasp, SLIDE_SPEED)
            found = f" (found {offset * 1e3:+.1f} mm off its place)"
        else:
            yield from set_gripper(gripper, conn.width + GRASP_OPENING)
            yield from approach(arm, branch.warehouse.pose().offset(lift), p.approach_height, p.speed)
        yield from set_gripper(gripper, 0.0, force=p.grip_force)
        yield from retreat(arm, p.approach_height, p.speed)
        offset, seen_held = np.zeros(3), ""
        if p.vision:
            offset, _ = held_offset(self, p.arm, p.connector, conn)
            seen_held = f"; the stereo pair saw it held {in_mm(offset)} mm off its grasp"

        axis = holder.axis()
        locked, start = insertion_frames(holder.pose.pose(), axis, conn.grasp_height, holder.seat_depth)
        start = start.offset(tuple(-world_offset(offset, start)))  # the housing, not the nominal grasp, over its seat
        above = start.offset(tuple(-axis * p.approach_height))
        # Come in from the side the wires leave by (the housing's +x), so they trail out behind the
        # connector instead of being folded under it into the holder.
        exit_side = holder.pose.pose().rotation()[:, 0]
        for point in p.via:
            yield arm.move_to(Pose(tuple(point), locked.rpy_world), p.speed)  # type: ignore[arg-type]
        yield arm.move_to(Pose(above.offset(tuple(exit_side * p.wire_lead)).p_world, locked.rpy_world), p.speed)
        yield arm.move_to(above, p.speed)
        yield arm.move_to(start, p.speed)
        seen = yield from insert_at(self, arm, p.arm, start, axis, p.limits(holder.seat_depth, conn.width))
        yield from set_gripper(gripper, 0.04)
        yield from retreat(arm, p.approach_height, p.speed)
        return f"{p.connector}{found} locked: {seen}{seen_held}"
