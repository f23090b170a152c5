"""The ``dryrun`` backend: a light kinematic world for tree-logic tests.

Commands complete after their nominal duration (distance / speed), sensors
return nominal values, and faults can be scripted. The wires lie where the
cell says: a bundle at its connector's exit heights just past each holder,
and one in each clip's channel next to the clip; the fingertip ToF reads
``NOMINAL_PROXIMITY`` while its ray crosses one. Closing fingers stop at
``HELD_WIDTH`` on whatever they reach (a connector, wires). One contact model is kept
so insertion logic can be exercised: while the tool point is inside a
holder's seat (within ``capture_radius`` of its axis), the sensorized
finger's pressure pattern shifts in proportion to the depth reached in the
seat's last ``TAB_ZONE`` (where the tabs push back), the seat's floor
pushes back on the wrist like a stiff spring, and a connector pushed deep
enough latches: lifting it pulls on the wrist like a spring (the pull test
of PC). This is
**not** evidence that a skill works on a real or simulated cell; the MuJoCo
backend is.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tactree.backend import FINGERTIP_DEPTH, TAXEL_COLS, TAXEL_ROWS, TOF_HEIGHT, Command, CommandStatus
from tactree.cell import Cell, Holder
from tactree.faults import DryrunFaults, SignalFault
from tactree.geometry import Pose, Wrench
from tactree.perception.tactile_indicator import taxel_coordinates
from tactree.sim.command_ledger import CommandLedger
from tactree.sim.run_clock import RunClock

__all__ = ["DryrunBackend"]


@dataclass
class _Motion:
    command: Command
    target: np.ndarray
    rpy: tuple[float, float, float]
    speed: float


class _Device:
    def __init__(self, world: DryrunBackend, name: str) -> None:
        self.world = world
        self.name = name

    def _start(self, kind: str, **details: object) -> Command:
        return self.world._issue(Command(self.name, kind, details=dict(details)))


class DryrunArm(_Device):
    def __init__(self, world: DryrunBackend, name: str, home: Pose) -> None:
        super().__init__(world, name)
        self._p = np.asarray(home.p_world, dtype=float)
        self._rpy = home.rpy_world
        self._motion: _Motion | None = None

    def pose(self) -> Pose:
        return Pose(tuple(float(v) for v in self._p), self._rpy)  # type: ignore[arg-type]

    def wrench(self) -> Wrench:
        overrides = self.world._active_signals("force", self.name)
        force = overrides[0].value if overrides and overrides[0].value is not None else self.world.faults.wrist_force.get(self.name, 0.0)
        contact = self.world._latch_tension(self) + self.world._floor_push(self)
        return Wrench(tuple(np.array([0.0, 0.0, -force]) + contact))  # type: ignore[arg-type]

    def move_to(self, target: Pose, speed: float) -> Command:
        cmd = self._start("move_to", target=target.p_world)
        self._begin(cmd, np.asarray(target.p_world, dtype=float), target.rpy_world, speed)
        return cmd

    def move_linear(self, direction: tuple[float, float, float], speed: float, max_travel: float) -> Command:
        d = np.asarray(direction, dtype=float)
        d /= np.linalg.norm(d)
        cmd = self._start("move_linear", direction=tuple(d), max_travel=max_travel)
        self._begin(cmd, self._p + d * max_travel, self._rpy, speed)
        return cmd

    def _begin(self, cmd: Command, target: np.ndarray, rpy: tuple[float, float, float], speed: float) -> None:
        if self._motion is not None:
            self._motion.command.cancel()
        self._motion = _Motion(cmd, target, rpy, max(speed, 1e-6)) if cmd.status is CommandStatus.RUNNING else None

    def step(self, dt: float) -> None:
        m = self._motion
        if m is None:
            return
        if m.command.done:
            self._motion = None
            return
        delta = m.target - self._p
        dist = float(np.linalg.norm(delta))
        reach = m.speed * dt
        if dist <= reach + 1e-12:
            self._p = m.target.copy()
            self._rpy = m.rpy
            m.command.status = CommandStatus.SUCCEEDED
            self._motion = None
        else:
            self._p = self._p + delta * (reach / dist)

    def stop(self) -> None:
        if self._motion is not None:
            self._motion.command.cancel()
            self._motion = None


class DryrunGripper(_Device):
    REST_VOLTAGE = 0.2
    """Voltage of an unloaded taxel [V]."""
    HELD_WIDTH = 0.002
    """Where closing fingers stop on something between them [m]."""

    def __init__(self, world: DryrunBackend, name: str, arm: DryrunArm) -> None:
        super().__init__(world, name)
        self.arm = arm
        self._width = 0.04
        self._target = 0.04
        self._speed = 0.05
        self._command: Command | None = None

    def width(self) -> float:
        return self._width

    def move(self, width: float, speed: float, max_force: float) -> Command:
        if self._command is not None:
            self._command.cancel()
        cmd = self._start("move", width=width, max_force=max_force)
        self._command = cmd if cmd.status is CommandStatus.RUNNING else None
        holding = width < self.HELD_WIDTH and self._closes_on_something()
        self._target = self.HELD_WIDTH if holding else float(width)
        self._speed = max(float(speed), 1e-6)
        return cmd

    def step(self, dt: float) -> None:
        cmd = self._command
        if cmd is None or cmd.done:
            self._command = None
            return
        delta = self._target - self._width
        if abs(delta) <= self._speed * dt:
            self._width = self._target
            cmd.status = CommandStatus.SUCCEEDED
            self._command = None
        else:
            self._width += np.sign(delta) * self._speed * dt

    def tactile(self) -> np.ndarray:
        v = np.full((TAXEL_ROWS, TAXEL_COLS), self.REST_VOLTAGE)
        depth, seat = self.world._seat_depth_reached(self.arm)
        if depth > 0.0:
            # A pressure tilt along the pad: v_i ∝ 1 + k·x_i puts the centroid of
            # Eq. 3.2 at k·mean(x²), so k = shift / mean(x²) gives the shift exactly.
            x = taxel_coordinates()[..., 0]
            shift = max(0.0, depth - (seat - self.world.TAB_ZONE)) * self.world.TACTILE_GAIN
            v = v * (1.0 + depth / 0.004) * (1.0 + shift / float(np.mean(x**2)) * x)
        if self.world._active_signals("tactile_dead", self.name):
            v[:] = 0.0
        return v

    def proximity(self) -> float | None:
        overrides = self.world._active_signals("proximity", self.name)
        if overrides:
            return overrides[0].value
        band = self.world.wire_band(self.arm._p)
        ray = self._fingertip() + TOF_HEIGHT
        r = self.world.cell.wire.radius
        return self.world.NOMINAL_PROXIMITY if band is not None and band[0] - r <= ray <= band[1] + r else None

    def _fingertip(self) -> float:
        return float(self.arm._p[2]) - FINGERTIP_DEPTH

    def _closes_on_something(self) -> bool:
        """Do closing fingers meet something? Yes, unless a scripted proximity signal says nothing is between them."""
        overrides = self.world._active_signals("proximity", self.name)
        return overrides[0].value is not None if overrides else True

    def stop(self) -> None:
        if self._command is not None:
            self._command.cancel()
            self._command = None


class DryrunTool(_Device):
    CYCLE_TIME = 1.5
    """Duration of one taping cycle [s] (the C-shaped holder turns twice, §3.3.6)."""

    def __init__(self, world: DryrunBackend, name: str) -> None:
        super().__init__(world, name)
        self._command: Command | None = None
        self._left = 0.0

    def trigger(self, at: str) -> Command:
        cmd = self._start("trigger", at=at)
        self._command, self._left = cmd, self.CYCLE_TIME
        return cmd

    def step(self, dt: float) -> None:
        cmd = self._command
        if cmd is None or cmd.done:
            self._command = None
            return
        self._left -= dt
        if self._left <= 1e-12:
            cmd.status = CommandStatus.SUCCEEDED
            self._command = None

    def stop(self) -> None:
        if self._command is not None:
            self._command.cancel()
            self._command = None


class DryrunCamera:
    def __init__(self, name: str, cell: Cell, on_demand: bool = False) -> None:
        self.name, self.on_demand = name, on_demand
        self._cloud = np.array([c.pose.xyz for c in cell.clips.values()], dtype=float).reshape(-1, 3)

    def point_cloud(self) -> np.ndarray:
        return self._cloud.copy()


@dataclass
class DryrunBackend(CommandLedger):
    """The kinematic world; see the module docstring."""

    cell: Cell
    faults: DryrunFaults = field(default_factory=DryrunFaults)
    name: str = "dryrun"

    TACTILE_GAIN = 0.1
    """Centroid shift per metre pushed into a holder's tab zone (0.2 mm at 2 mm)."""
    TAB_ZONE = 0.004
    """The last stretch of a seat, before the lock, where the tabs push back [m]."""
    NOMINAL_PROXIMITY = 0.006
    """Fingertip proximity reading with a wire between the fingers [m]."""
    WIRE_REACH = 0.05
    """How far along the wires from a holder's back face or a clip's centre they lie where the cell says [m]."""
    WIRE_SPREAD = 0.01
    """and how far across them [m]."""
    CAPTURE_RADIUS = 0.002
    """Lateral distance from a holder axis within which insertion engages [m]."""
    LATCH_MARGIN = 0.003
    """A connector within this of the locked pose is held by the tabs [m]."""
    GRIP_SLACK = 0.001
    """A gripper opened at most this much wider than a connector still holds it [m]."""
    LATCH_STIFFNESS = 5000.0
    """Tension per metre a latched connector is lifted (the pull test's spring) [N/m]."""
    FLOOR_STIFFNESS = 20000.0
    """Push back per metre a connector is driven past the bottom of its seat [N/m] (a rigid floor: 5 N in 0.25 mm)."""

    def __post_init__(self) -> None:
        self.clock = RunClock()
        self._issued: list[Command] = []
        self._counts: dict[tuple[str, str], int] = {}
        self._latched: dict[str, float] = {}
        left = DryrunArm(self, "left", Pose((-0.3, 0.0, 0.3)))
        right = DryrunArm(self, "right", Pose((0.3, 0.0, 0.3)))
        self.arms = {"left": left, "right": right}
        self.grippers = {"left": DryrunGripper(self, "left", left)}
        self.tools = {"taping_gun": DryrunTool(self, "taping_gun")}
        self.cameras = {"board": DryrunCamera("board", self.cell), "inspection": DryrunCamera("inspection", self.cell, on_demand=True)}
        self.hands: dict = {}
        self.velocity_arms: dict = {}
        self.human = None
        self.programmer = None
        self.stereo: dict = {}

    def _issue(self, cmd: Command) -> Command:
        key = (cmd.device, cmd.kind)
        self._counts[key] = self._counts.get(key, 0) + 1
        for fault in self.faults.commands:
            if (fault.device, fault.kind) == key and fault.nth == self._counts[key]:
                cmd.status, cmd.reason = CommandStatus.FAILED, fault.reason
        self._issued.append(cmd)
        return cmd

    def _active_signals(self, signal: str, device: str) -> list[SignalFault]:
        t = self.clock.t
        return [f for f in self.faults.signals if f.signal == signal and f.device == device and f.start <= t < f.end]

    def _seat_depth_reached(self, arm: DryrunArm) -> tuple[float, float]:
        """(depth the held connector reached inside a holder's seat, that seat's depth) [m], (0, 0) outside every seat.

        A connector pushed deep enough latches."""
        for name, along, lateral, holder in self._holder_frames(arm):
            if 0.0 < along and lateral <= self.CAPTURE_RADIUS:
                depth = min(along, holder.seat_depth)
                if depth >= holder.seat_depth - self.LATCH_MARGIN:
                    self._latched[name] = max(self._latched.get(name, 0.0), depth)
                return depth, holder.seat_depth
        return 0.0, 0.0

    def _latch_tension(self, arm: DryrunArm) -> np.ndarray:
        """Force on the arm's wrist from a latched connector its gripper still holds, lifted above the depth it latched at [N]."""
        gripper = self.grippers.get(arm.name)
        for name, along, lateral, holder in self._holder_frames(arm):
            holding = gripper is not None and gripper.width() <= self.cell.connector(holder.branch).width + self.GRIP_SLACK
            if name in self._latched and holding and lateral <= self.CAPTURE_RADIUS:
                lift = self._latched[name] - along
                if lift > 0.0:
                    return holder.axis() * self.LATCH_STIFFNESS * lift
        return np.zeros(3)

    def _floor_push(self, arm: DryrunArm) -> np.ndarray:
        """Force on the arm's wrist from a connector it drives past the bottom of a holder's seat: the floor pushing back [N]."""
        for _, along, lateral, holder in self._holder_frames(arm):
            if along > holder.seat_depth and lateral <= self.CAPTURE_RADIUS:
                return -holder.axis() * self.FLOOR_STIFFNESS * (along - holder.seat_depth)
        return np.zeros(3)

    def wire_band(self, p: np.ndarray) -> tuple[float, float] | None:
        """Heights of the lowest and highest wire centres of the bundle under the point ``p`` [m], ``None`` where none
        lies: just past a holder (along world +x, the way the wires leave it) at its connector's exits, or along a
        clip's channel on the channel's floor, up to two layers."""
        r = self.cell.wire.radius
        for holder in self.cell.holders.values():
            conn = self.cell.connector(holder.branch)
            back = np.asarray(self.cell.past_connector(holder.branch).p_world)
            if 0.0 <= p[0] - back[0] <= self.WIRE_REACH and abs(p[1] - back[1]) <= self.WIRE_SPREAD:
                exits = back[2] + np.asarray(conn.exit_heights(self.cell.branches[holder.branch].wires))
                return float(exits.min()), float(exits.max())
        for name in self.cell.clips:
            seat = self.cell.clip_pose(name)
            local = seat.rotation().T @ (np.asarray(p) - np.asarray(seat.p_world))
            if abs(local[0]) <= self.WIRE_REACH and abs(local[1]) <= self.WIRE_SPREAD:
                return seat.p_world[2], seat.p_world[2] + 2 * r
        return None

    def _holder_frames(self, arm: DryrunArm) -> list[tuple[str, float, float, Holder]]:
        """Per holder: the held connector's distance past the seat entry along the axis, and across it [m]."""
        out = []
        for name, holder in self.cell.holders.items():
            p = arm._p - np.array([0.0, 0.0, self.cell.connector(holder.branch).grasp_height])
            seat = np.asarray(holder.pose.xyz) + np.asarray(self.faults.holder_offsets.get(holder.branch, (0, 0, 0)))
            axis = holder.axis()
            entry = seat - axis * holder.seat_depth
            along = float(np.dot(p - entry, axis))
            out.append((name, along, float(np.linalg.norm((p - entry) - along * axis)), holder))
        return out

    def step(self, dt: float) -> None:
        self.clock.t += dt
        for device in self._devices():
            device.step(dt)

    def _devices(self) -> tuple[DryrunArm | DryrunGripper | DryrunTool, ...]:
        return (*self.arms.values(), *self.grippers.values(), *self.tools.values())

    def close(self) -> None:
        self.stop_all()
