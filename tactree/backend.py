"""The backend interface: the only way a skill touches the world.

A backend offers arms, grippers (with tactile and proximity sensing), tools,
cameras, hands driven in joint velocity (thesis ch. 5), an optional human
interface and a clock, as typed protocols. Every
motion or actuation is a non-blocking *command*: the call returns a
:class:`Command` at once, the skill polls it on later ticks, and cancels it
when halted. In simulation :meth:`Backend.step` advances the world by one
tick; on a real cell it is a no-op and the clock is wall time.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from tactree.sim.cell_description import Cell

__all__ = [
    "Pose",
    "rpy_matrix",
    "Wrench",
    "CommandStatus",
    "Command",
    "Clock",
    "Arm",
    "FINGERTIP_DEPTH",
    "TOF_HEIGHT",
    "Gripper",
    "Tool",
    "Camera",
    "Hand",
    "HumanInterface",
    "Backend",
]


@dataclass(frozen=True)
class Pose:
    """A pose in the world frame: position [m] and orientation as roll/pitch/yaw [rad]."""

    p_world: tuple[float, float, float]
    rpy_world: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def offset(self, dp: Sequence[float], drpy: Sequence[float] = (0.0, 0.0, 0.0)) -> Pose:
        """This pose translated by ``dp`` [m] and rotated by ``drpy`` [rad], both in world axes."""
        p = tuple(float(a + b) for a, b in zip(self.p_world, dp, strict=True))
        r = tuple(float(a + b) for a, b in zip(self.rpy_world, drpy, strict=True))
        return Pose(p, r)  # type: ignore[arg-type]

    def distance(self, other: Pose) -> float:
        """Euclidean distance between the two positions [m]."""
        return float(np.linalg.norm(np.subtract(self.p_world, other.p_world)))

    def rotation(self) -> np.ndarray:
        """The orientation as a rotation matrix (see :func:`rpy_matrix`)."""
        return rpy_matrix(self.rpy_world)


def rpy_matrix(rpy: Sequence[float]) -> np.ndarray:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll) for roll/pitch/yaw [rad] about fixed world axes."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


@dataclass(frozen=True)
class Wrench:
    """Force [N] and torque [N·m] measured at a wrist, in the world frame."""

    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    torque: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def force_norm(self) -> float:
        return float(np.linalg.norm(self.force))


class CommandStatus(enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"


@dataclass
class Command:
    """A command sent to a device; the backend updates ``status`` as it executes."""

    device: str
    kind: str
    status: CommandStatus = CommandStatus.RUNNING
    reason: str = ""
    details: dict[str, object] = field(default_factory=dict)

    @property
    def done(self) -> bool:
        return self.status is not CommandStatus.RUNNING

    def cancel(self) -> None:
        """Stop the command if it is still running (idempotent)."""
        if self.status is CommandStatus.RUNNING:
            self.status = CommandStatus.CANCELLED


@runtime_checkable
class Clock(Protocol):
    def now(self) -> float:
        """Current time [s] in the run's time base (simulated or wall)."""
        ...


class Arm(Protocol):
    name: str

    def pose(self) -> Pose: ...
    def wrench(self) -> Wrench: ...
    def move_to(self, target: Pose, speed: float) -> Command:
        """Move the tool frame to ``target`` at ``speed`` [m/s]."""
        ...
    def move_linear(self, direction: Sequence[float], speed: float, max_travel: float) -> Command:
        """Move along unit ``direction`` at ``speed`` [m/s] for at most ``max_travel`` [m]."""
        ...
    def stop(self) -> None: ...


FINGERTIP_DEPTH = 0.014
"""How far the routing gripper's fingertips reach past its tool frame (the pad centre, §3.3.2) [m]; skills that
place the fingertips (grasping wires, pushing them into clips) use it, and the simulated gripper is built with it."""
TOF_HEIGHT = 0.0014
"""Height of the fingertip ToF sensor's ray above the fingertips [m] (it looks across the gap, §3.3.2)."""


class Gripper(Protocol):
    name: str

    def width(self) -> float: ...
    def move(self, width: float, speed: float, max_force: float) -> Command:
        """Open/close to ``width`` [m] at ``speed`` [m/s], squeezing with at most ``max_force`` [N]."""
        ...
    def tactile(self) -> np.ndarray:
        """Taxel voltages [V] of the sensorized finger, shape (6, 2) (§3.3.2)."""
        ...
    def proximity(self) -> float | None:
        """Time-of-flight distance at the fingertip [m], ``None`` when nothing is in range."""
        ...
    def stop(self) -> None: ...


class Tool(Protocol):
    name: str

    def trigger(self, at: str) -> Command:
        """Run one tool cycle (e.g. a taping cycle) at the named cell frame."""
        ...
    def stop(self) -> None: ...


class Camera(Protocol):
    name: str

    def point_cloud(self) -> np.ndarray:
        """The latest point cloud in the world frame, shape (N, 3) [m]."""
        ...


class Hand(Protocol):
    """A robotic hand or gripper driven in joint velocity through the synergy law (thesis §5.3.2)."""

    name: str
    fingers: tuple[str, ...]
    """The sensorized fingers, in the order :meth:`tactile` returns them."""
    features: int
    """Tactile channels per sensorized finger (3 forces, or 25 taxels)."""
    synergy: np.ndarray
    """S_G: open minus closed pose per joint [device units] (Eq. 5.7)."""
    joint_fingers: np.ndarray
    """For each joint, the sensorized finger whose gain drives it."""
    pad_normals: np.ndarray | None
    """Each sensorized finger's sensor normal in its frame (fingers, 3), for the risk of instability (§5.5.5);
    ``None`` where the sensors read pressure only (taxels)."""
    taxel_pitch: float | None
    """Centre distance of a square pad's taxels [m]; ``None`` for 3-axis force sensors."""

    def tactile(self) -> np.ndarray:
        """Each sensorized finger's reading, shape (fingers, features) [N or V]."""
        ...
    def set_velocity(self, velocity: np.ndarray) -> None:
        """Drive every joint at ``velocity`` [device units/s] until told otherwise."""
        ...
    def stop(self) -> None:
        """Hold every joint where it is (velocity zero)."""
        ...


class HumanInterface(Protocol):
    def emg(self) -> np.ndarray:
        """The sEMG samples that arrived since the last call, shape (samples, channels); none while the stream is out."""
        ...
    def calibration(self) -> tuple[np.ndarray, np.ndarray]:
        """A cued calibration recording (the user opens and closes on cue, §5.4.1): raw sEMG (samples, channels) and
        the cue shown at each sample (``rest``, ``open``, ``close``)."""
        ...
    def vibrate(self, pattern: str, intensity: float) -> Command:
        """Run vibration motor ``pattern`` at duty ``intensity`` ∈ [0, 1] of its 0.5 s PWM until changed."""
        ...
    def stop(self) -> None: ...


class Backend(Protocol):
    """A world tactree can act in: simulation (``sim``), ``dryrun`` or ``ros2``."""

    name: str
    clock: Clock
    cell: Cell
    arms: Mapping[str, Arm]
    grippers: Mapping[str, Gripper]
    tools: Mapping[str, Tool]
    cameras: Mapping[str, Camera]
    hands: Mapping[str, Hand]
    human: HumanInterface | None

    def step(self, dt: float) -> None:
        """Advance the world by ``dt`` [s] (simulation) or do nothing (real cell)."""
        ...
    def active_commands(self) -> list[Command]:
        """Commands still running; empty once everything started has been stopped."""
        ...
    def stop_all(self) -> None:
        """Stop every actuator and cancel every running command."""
        ...
    def close(self) -> None: ...
