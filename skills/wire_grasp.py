"""Taking a bundle of wires between the fingers where it leaves an anchor (§3.3.2, §3.3.7).

The anchor is a connector locked in its holder or a clip the wires were
pushed into; next to it the bundle's height is known from the cell (the
exits of Eq. 3.5, a clip's channel) up to its sag. The fingers come down
open on both sides of the bundle and close to the *slide gap*, a little
wider than one wire, with the fingertips under the lowest wire: there the
passive finger's hook closes the channel under the bundle, so the wires can
slide through the fingers (routing pays them out that way) but cannot drop
out past the fingertips. Closing harder (``clamp``) then holds them.

With ``proximity`` the fingertip time-of-flight sensor finds the bundle
instead of the cell data: the open fingers sweep down through it, every
reading closer than ``max_distance`` marks a wire at that height, and the
fingertips close ``FINGER_CLEARANCE`` under the lowest one seen. A sweep
that sees nothing fails, with the readings, before the fingers close.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactree.backend import FINGERTIP_DEPTH, Arm, Gripper, Pose
from tactree.errors import SkillFailure
from tactree.planners.grasp_geometry import exit_heights, grasp_coordinate
from tactree.sim.cell_description import Cell
from tactree.skills.base import Program, SkillBehaviour

__all__ = ["OPEN_WIDTH", "SLIDE_GAP", "Bundle", "take_wires", "fingertip_pose", "board_floor", "connector_bundle", "connector_exit",
           "clip_bundle"]

OPEN_WIDTH = 0.016
"""Finger opening while coming down around a bundle [m]: clear of a sagging wire, and a wire between the fingers
is within the ToF's reach of the sensorized finger."""
SLIDE_GAP = 0.003
"""Finger gap the wires slide through [m]: one wire wide plus play, so the bundle stands in a column."""
FINGER_CLEARANCE = 0.002
"""How far under the lowest wire the ToF saw the fingertips close [m] (the ray is 1.4 mm above the tips)."""
GEOMETRIC_CLEARANCE = 0.004
"""Without the ToF: how far under the lowest wire's expected centre the fingertips close [m]."""
SWEEP_ABOVE = 0.008
"""The sweep starts this far above the expected top wire [m]."""
SWEEP_BELOW = 0.02
"""and ends this far under the expected bottom wire (or at the floor) [m]: room for sag."""
SWEEP_SPEED = 0.02
"""Speed of the sweep [m/s]; at 50 Hz a reading every 0.4 mm, a third of a wire's radius."""
CLIP_EXIT = 0.02
"""Where the wires are taken again after a clip: this far past its centre along its channel [m]."""
BOARD_CLEARANCE = 0.004
"""Lowest the fingertips go above the board [m]."""
SQUEEZE = 4.0
"""Force limit of the fingers closing to the slide gap [N]: wires that land side by side push them apart instead of being
clamped (2·0.7·4 ≈ 6 N of friction at most), and the column they then settle into slides freely."""


@dataclass(frozen=True)
class Bundle:
    """Where a bundle is expected next to its anchor: ``at`` (x, y and the tool's orientation; its z is ignored), the
    heights of its top and bottom wire centres and the lowest the fingertips may go (world z) [m]."""

    at: Pose
    top: float
    bottom: float
    floor: float

    def facing(self, frame: Pose) -> Bundle:
        """The same bundle taken with the tool turned like ``frame`` (so the wires run through the fingers along its x)."""
        return Bundle(Pose(self.at.p_world, frame.rpy_world), self.top, self.bottom, self.floor)


def fingertip_pose(at: Pose, fingertip_z: float) -> Pose:
    """The tool pose that puts the fingertips at height ``fingertip_z`` above ``at``'s x, y (tool pointing down)."""
    x, y, _ = at.p_world
    return Pose((x, y, fingertip_z + FINGERTIP_DEPTH), at.rpy_world)


def board_floor(cell: Cell) -> float:
    """The lowest the fingertips go: BOARD_CLEARANCE over the board [m]."""
    return cell.board.height + BOARD_CLEARANCE


def connector_bundle(cell: Cell, branch: str, standoff: float, wires: int | None = None, depth: float | None = None) -> Bundle:
    """The top ``wires`` wires (all by default) of ``branch`` just past its locked connector's back face: the
    exits l/2 − e − p·k counted from the housing's top, so the lowest taken lies one pitch above the depth
    ``depth`` below the centre (P_g of Eq. 3.5 when not given)."""
    conn = cell.connector(branch)
    holder = cell.holder_for(branch).pose.pose()
    n = cell.branches[branch].wires if wires is None else wires
    below = grasp_coordinate(conn.length, conn.first_wire_offset, conn.pitch, n) if depth is None else depth
    top = holder.p_world[2] + exit_heights(conn, 1)[0]
    bottom = holder.p_world[2] - below + conn.pitch
    return Bundle(holder.offset((conn.depth / 2 + standoff, 0.0, 0.0)), top, bottom, board_floor(cell))


def connector_exit(cell: Cell, branch: str) -> np.ndarray:
    """Where ``branch``'s wires leave its locked connector: the back face, at the middle exit's height [m]."""
    conn = cell.connector(branch)
    holder = cell.holder_for(branch).pose.pose()
    middle = float(np.mean(exit_heights(conn, cell.branches[branch].wires)))
    return np.asarray(holder.offset((conn.depth / 2, 0.0, middle)).p_world)


def clip_bundle(cell: Cell, clip: str) -> Bundle:
    """The wires leaving ``clip`` along its channel: up to two layers on the channel's floor."""
    seat = cell.clip_pose(clip)
    z = seat.p_world[2]
    return Bundle(seat.offset(tuple(seat.rotation()[:, 0] * CLIP_EXIT)), z + 2 * cell.wire.radius, z, board_floor(cell))


def take_wires(node: SkillBehaviour, arm: Arm, gripper: Gripper, bundle: Bundle, *, proximity: bool, max_distance: float,
               speed: float, approach_height: float) -> Program:
    """Come down open around ``bundle`` and close to the slide gap with the fingertips under its lowest wire.

    Returns the fingertips' height [m]; fails (fingers still open) when the ToF sweep sees no wire.
    """
    start = bundle.top + SWEEP_ABOVE
    end = max(bundle.floor, bundle.bottom - SWEEP_BELOW)
    yield gripper.move(OPEN_WIDTH, 0.05, SQUEEZE)
    yield arm.move_to(fingertip_pose(bundle.at, start + approach_height), speed)
    yield arm.move_to(fingertip_pose(bundle.at, start), speed)
    if proximity:
        lowest, closest = yield from _sweep(node, arm, gripper, start, end, max_distance)
        if lowest is None:
            seen = "nothing in range" if closest is None else f"nearest {closest * 1e3:.1f} mm"
            raise SkillFailure(f"no wire between the fingers: proximity {seen} > {max_distance * 1e3:.1f} mm "
                               f"sweeping {start * 1e3:.0f}…{end * 1e3:.0f} mm")
        tip = max(bundle.floor, lowest - FINGER_CLEARANCE)
    else:
        tip = max(bundle.floor, bundle.bottom - GEOMETRIC_CLEARANCE)
    yield arm.move_to(fingertip_pose(bundle.at, tip), SWEEP_SPEED)
    yield gripper.move(SLIDE_GAP, 0.05, SQUEEZE)
    return tip


def _sweep(node: SkillBehaviour, arm: Arm, gripper: Gripper, start: float, end: float,
           max_distance: float) -> Program:
    """Move the fingertips down from ``start`` to ``end``; return (lowest height a wire was seen at, closest reading)."""
    down = node.send(arm.move_linear((0.0, 0.0, -1.0), SWEEP_SPEED, start - end))
    lowest: float | None = None
    closest: float | None = None
    while True:
        reading = gripper.proximity()
        tip = float(np.asarray(arm.pose().p_world)[2]) - FINGERTIP_DEPTH
        if reading is not None:
            closest = reading if closest is None else min(closest, reading)
            if reading <= max_distance:
                lowest = tip if lowest is None else min(lowest, tip)
        if down.done:
            return lowest, closest
        yield None
