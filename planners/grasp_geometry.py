"""Grasp geometry of the harness task (thesis §3.3.7, Eq. 3.5)."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from tactree.context import RunContext
from tactree.registry import PlannerInfo
from tactree.sim.cell_description import ConnectorType
from tactree.trees.refs import BranchName

__all__ = ["grasp_coordinate", "exit_heights", "GraspHeight", "PLANNER"]


def grasp_coordinate(length: float, first_offset: float, pitch: float, wires: int) -> float:
    """P_g = −0.5·l + e + p·n [m] (Eq. 3.5): where the fingers close to hold ``wires`` wires.

    ``length`` is the connector length l, ``first_offset`` the offset e to the
    first wire, ``pitch`` the wire pitch p, ``wires`` the number n to grasp.
    """
    return -0.5 * length + first_offset + pitch * wires


def exit_heights(conn: ConnectorType, wires: int) -> np.ndarray:
    """Heights of a connector's wire exits above the housing centre, counted from its top face (the gripper's
    side): l/2 − e − p·k, so the n top wires lie above the depth P_g = −0.5·l + e + p·n of Eq. 3.5 below the centre."""
    return 0.5 * conn.length - conn.first_wire_offset - conn.pitch * np.arange(wires)


class GraspHeight(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    branch: BranchName = Field(description="branch (connector) whose wires are grasped")
    wires: Annotated[int, Field(ge=1, description="number of wires n to grasp")]


def grasp_height(p: GraspHeight, ctx: RunContext) -> float:
    """Eq. 3.5 for a branch of the cell; refuses more wires than the branch has."""
    branch = ctx.cell.branches[p.branch]
    if p.wires > branch.wires:
        raise ValueError(f"branch `{p.branch}` has {branch.wires} wires, cannot grasp {p.wires}")
    conn = ctx.cell.connector(p.branch)
    return grasp_coordinate(conn.length, conn.first_wire_offset, conn.pitch, p.wires)


PLANNER = PlannerInfo("grasp_height", GraspHeight, grasp_height,  # type: ignore[arg-type]
                      "grasp coordinate P_g = −0.5·l + e + p·n of Eq. 3.5 [m] for `wires` wires of `branch`")
