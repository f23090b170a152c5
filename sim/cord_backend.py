"""The ``sim`` backend of a cord cell (thesis §2.3): one UR5e with elastic cords that hook on its flange.

The arm (``arm``) is the one of :class:`~tactree.sim.cord_probe.CordWorld`, tool down. Its commands:

* ``move_to(pose, speed)``: a straight line to the pose's position, timed by TOPP-RA under the UR5e's joint speed
  and acceleration limits and the tool speed (:func:`~tactree.planners.timing.time_parameterise`);
* ``follow(points, speed)``: one rest-to-rest trajectory through the points in order, the joint waypoints from IK
  at every ``WAYPOINT_STEP`` along the polyline and the timing from TOPP-RA over the whole of it;
* ``stop()``: hold where the arm is.

The wrist force is the tared F/T reading: the pull of the attached cords. ``attach(names)`` hooks the named cords on
the flange and unhooks the others (as the thesis's operator re-hooked cords between its experiments).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tactree.backend import Command, CommandStatus
from tactree.cell import Cell
from tactree.errors import BackendError
from tactree.geometry import Pose, Wrench
from tactree.planners.elastic_cords import cell_cords
from tactree.planners.timing import TimingError, Trajectory, time_parameterise
from tactree.sim.arm import CARTESIAN_ACCEL, JOINT_ACCEL_MAX
from tactree.sim.cord_probe import TIMESTEP, CordProbe, CordWorld
from tactree.sim.ik import Unreachable
from tactree.sim.run_clock import RunClock
from tactree.sim.ur5e import UR5E

__all__ = ["CordBackend", "CordArm", "WAYPOINT_STEP", "ARRIVAL_TOLERANCE"]

WAYPOINT_STEP = 0.005
"""Spacing of the IK waypoints along a path [m]."""
ARRIVAL_TOLERANCE = 0.003
"""How close the flange must end to the goal for a motion to succeed [m]."""


class CordArm:
    """The :class:`~tactree.backend.Arm` of a cord cell, with ``follow`` for whole paths."""

    def __init__(self, name: str, world: CordWorld, clock: RunClock) -> None:
        self.name = name
        self.world = world
        self.clock = clock
        self._motion: tuple[Command, Trajectory, float, np.ndarray] | None = None

    def pose(self) -> Pose:
        p = self.world.flange_position()
        return Pose((float(p[0]), float(p[1]), float(p[2])))

    def wrench(self) -> Wrench:
        f = self.world.wrench_force()
        return Wrench((float(f[0]), float(f[1]), float(f[2])))

    def move_to(self, target: Pose, speed: float) -> Command:
        return self.follow([target], speed, kind="move_to")

    def move_linear(self, direction: Sequence[float], speed: float, max_travel: float) -> Command:
        d = np.asarray(direction, dtype=float)
        goal = self.world.flange_position() + max_travel * d / np.linalg.norm(d)
        return self.follow([Pose(tuple(goal))], speed, kind="move_linear")  # type: ignore[arg-type]

    def follow(self, points: Sequence[Pose], speed: float, kind: str = "follow") -> Command:
        """Move through ``points`` in order on one TOPP-RA-timed trajectory at most ``speed`` [m/s] along it."""
        self.stop()
        corners = np.array([self.world.flange_position(), *[p.p_world for p in points]], dtype=float)
        cmd = Command(self.name, kind, details={"points": len(points)})
        try:
            q, s = self._waypoints(corners)
            timing = time_parameterise(q, s, np.asarray(UR5E.qd_max), np.asarray(JOINT_ACCEL_MAX), max(float(speed), 1e-4),
                                       CARTESIAN_ACCEL, TIMESTEP)
        except (Unreachable, TimingError) as exc:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"{self.name} arm: {exc}"
            return cmd
        self._motion = (cmd, timing, self.clock.now(), corners[-1])
        return cmd

    def _waypoints(self, corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """IK every ``WAYPOINT_STEP`` along the polyline through ``corners``, and the arc length at each."""
        qs, lengths, q, travelled = [self.world.q.copy()], [0.0], self.world.q.copy(), 0.0
        for a, b in zip(corners[:-1], corners[1:], strict=True):
            span = float(np.linalg.norm(b - a))
            steps = max(1, int(np.ceil(span / WAYPOINT_STEP)))
            for k in range(1, steps + 1):
                frac = k / steps
                q = self.world.solve(a + frac * (b - a), q)
                qs.append(q)
                lengths.append(travelled + frac * span)
            travelled += span
        keep = np.concatenate([[True], np.diff(lengths) > 1e-9])
        return np.array(qs)[keep], np.array(lengths)[keep]

    def stop(self) -> None:
        if self._motion is not None and not self._motion[0].done:
            self._motion[0].cancel()
        self._motion = None
        self.world.command(self.world.data.qpos[:6].copy())

    def running(self) -> Command | None:
        """The motion command in progress, if any."""
        return self._motion[0] if self._motion is not None and not self._motion[0].done else None

    def control(self, t: float) -> None:
        """The set-points for run time ``t`` (every physics step)."""
        if self._motion is not None and not self._motion[0].done:
            cmd, timing, start, _ = self._motion
            self.world.command(timing.at(t - start))

    def update(self, t: float) -> None:
        """End the motion once its trajectory has run (once per tick, after the physics)."""
        if self._motion is None:
            return
        cmd, timing, start, goal = self._motion
        if cmd.done:
            self._motion = None
            return
        if t - start < timing.duration - 1e-9:
            return
        error = float(np.linalg.norm(self.world.flange_position() - goal))
        if error <= ARRIVAL_TOLERANCE:
            cmd.status = CommandStatus.SUCCEEDED
        else:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"{self.name} arm ended {error * 1e3:.1f} mm from its goal"
        self._motion = None


class CordBackend:
    """A cord cell in MuJoCo: the arm, its cords (none attached at the start) and the run clock."""

    name = "sim"

    def __init__(self, cell: Cell, seed: int | None = None) -> None:
        if not cell.cords:
            raise BackendError(f"cell `{cell.name}` has no cords")
        self.cell = cell
        self.seed = 0 if seed is None else int(seed)
        self.clock = RunClock()
        self.cord_names = tuple(cell.cords)
        self.world = CordWorld(list(cell_cords(cell).values()), seed=self.seed)
        self.world.attached[:] = False
        self.arm = CordArm("arm", self.world, self.clock)
        self.arms = {"arm": self.arm}
        self.grippers: dict = {}
        self.tools: dict = {}
        self.cameras: dict = {}
        self.hands: dict = {}
        self.velocity_arms: dict = {}
        self.human = None
        self.programmer = None
        self.stereo: dict = {}

    def force_probe(self, cords: Sequence[str], noise: float = 0.0, seed: int = 0) -> CordProbe:
        """The planner's force source (:class:`~tactree.backend.ForceProbing`): a simulated twin of the arm with the
        named cords attached, in a MuJoCo world of its own, so the run's arm stays free while the planner measures."""
        known = cell_cords(self.cell)
        return CordProbe([known[n] for n in cords], noise=noise, seed=seed)

    def attach(self, names: Sequence[str]) -> None:
        """Hook the named cords on the flange, unhook the others."""
        unknown = [n for n in names if n not in self.cord_names]
        if unknown:
            raise BackendError(f"the cell has no cord {', '.join(f'`{n}`' for n in unknown)} (it has {', '.join(self.cord_names)})")
        self.world.attached[:] = [n in names for n in self.cord_names]

    def step(self, dt: float) -> None:
        for _ in range(max(1, round(dt / TIMESTEP))):
            self.arm.control(self.clock.t)
            self.world.step()
            self.clock.t += TIMESTEP
        self.arm.update(self.clock.t)

    def active_commands(self) -> list[Command]:
        running = self.arm.running()
        return [] if running is None else [running]

    def stop_all(self) -> None:
        self.arm.stop()

    def close(self) -> None:
        self.stop_all()
