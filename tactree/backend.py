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

from tactree.geometry import Pose, Wrench

if TYPE_CHECKING:
    from tactree.cell import Cell
    from tactree.stereo_rig import PinholeCamera

__all__ = [
    "CommandStatus",
    "Command",
    "Clock",
    "Arm",
    "VelocityArm",
    "FINGERTIP_DEPTH",
    "TOF_HEIGHT",
    "TAXEL_ROWS",
    "TAXEL_COLS",
    "TAXEL_PITCH",
    "Gripper",
    "Tool",
    "Camera",
    "StereoPair",
    "Hand",
    "HumanInterface",
    "ProgrammerInterface",
    "PENDANT_KEYS",
    "ForceProbe",
    "CordHooks",
    "ForceProbing",
    "Backend",
]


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
TAXEL_ROWS = 6
TAXEL_COLS = 2
"""The sensorized finger's taxels: 12 photo-reflectors in a 6×2 array (§3.3.2), as :meth:`Gripper.tactile` gives them."""
TAXEL_PITCH = 3.55e-3
"""Distance between neighbouring taxels [m] (§3.3.2)."""


class VelocityArm(Protocol):
    """An arm driven in Cartesian velocity, as a learned motion drives it (the PbD cell's Panda, thesis §6.3.5). A
    backend lists its own in ``velocity_arms`` (most have none)."""

    name: str

    def position(self) -> np.ndarray:
        """The tool-centre point's position [m], from the joint encoders."""
        ...

    def rotation(self) -> np.ndarray:
        """The tool's orientation in the world (3 × 3)."""
        ...

    def set_velocity(self, linear: Sequence[float], angular: Sequence[float] | None = None) -> None:
        """Move the tool-centre point at ``linear`` [m/s] and turn the tool about it at ``angular`` [rad/s, world axes]
        until told otherwise; without ``angular`` its orientation is held. An arm that keeps its tool's orientation
        (the Panda's gripper held pointing down) refuses a turn with a :class:`~tactree.errors.BackendError`."""
        ...

    def stop(self) -> None: ...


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
    on_demand: bool
    """Captured only when a node asks (an inspection capture, §3.3.8), never sampled by the log."""

    def point_cloud(self) -> np.ndarray:
        """The latest point cloud in the world frame, shape (N, 3) [m]."""
        ...


class StereoPair(Protocol):
    """Two calibrated cameras near a gripper (thesis §4.2.2), captured when a node asks."""

    arm: str
    cameras: tuple[PinholeCamera, PinholeCamera]
    """Each camera's intrinsics and pose in the tool frame, in :meth:`capture`'s order."""

    def capture(self) -> tuple[np.ndarray, np.ndarray]:
        """Both cameras' images taken now, each (height, width, 3) RGB ``uint8``."""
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
    def instruct(self, instruction: str) -> None:
        """Tell the operator what to do now, in words: ``grip LOW | MEDIUM | HIGH`` (judge the level from the vibration),
        ``unscrew_cap OBJECT`` or ``pour_into OBJECT`` (with the free hand, while the robot hand holds OBJECT), or
        ``""`` (nothing asked)."""
        ...
    def stop(self) -> None:
        """Silence the motors; nothing is asked of the operator any more."""
        ...


class ProgrammerInterface(Protocol):
    """The operator of a programming session (thesis ch. 4): an sEMG bracelet on each forearm and a vibrotactile motor,
    and a teach pendant for the baseline interface the thesis lacks (§4.4)."""

    def emg(self, bracelet: str) -> np.ndarray:
        """The samples of bracelet ``control`` (the intent decoders') or ``other`` (co-contraction) that arrived since the
        last call for it, shape (samples, channels)."""
        ...
    def calibration(self) -> tuple[np.ndarray, np.ndarray]:
        """The ``other`` bracelet's cued calibration (extend and flex that forearm on cue, §4.2.3's offline estimate of
        W): raw sEMG (samples, channels) and the cue at each sample (``rest``, ``open``, ``close``)."""
        ...
    def vibrate(self, intensity: float) -> None:
        """Run the vibration motor at ``intensity`` ∈ [0, 1] until changed (§4.2.3's φ)."""
        ...
    def stop(self) -> None:
        """Silence the motor."""
        ...
    def keys(self) -> frozenset[str]:
        """The teach pendant's keys held down now, of ``PENDANT_KEYS`` (left, right, confirm, forward, back)."""
        ...


PENDANT_KEYS = ("left", "right", "confirm", "forward", "back")
"""The keys of the baseline interface's teach pendant: step through the options, choose one or end the jog, jog the
carry forward or back."""


class ForceProbe(Protocol):
    """Executes paths and reads the wrist force at each of their key points, as the ch. 2 planner's online experiments
    do (§2.3)."""

    def __call__(self, paths: np.ndarray) -> np.ndarray:
        """The wrist forces (..., T, 3) [N] at the key points of ``paths`` (..., T, 3) [m], each path visited in order."""
        ...


@runtime_checkable
class CordHooks(Protocol):
    """A backend whose arm elastic cords can be hooked on (a cord cell, thesis §2.3)."""

    def attach(self, cords: Sequence[str]) -> None:
        """Hook the named cords of the cell on the flange and unhook the others."""
        ...


@runtime_checkable
class ForceProbing(Protocol):
    """A backend that can execute a planner's candidate paths with elastic cords attached and measure them."""

    def force_probe(self, cords: Sequence[str], noise: float = 0.0, seed: int = 0) -> ForceProbe:
        """A probe for paths against the cell's ``cords`` (by name); ``noise`` [N] and ``seed`` are a simulated probe's
        wrist sensor noise and its draw."""
        ...


class Backend(Protocol):
    """A world tactree can act in: simulation (``sim``), ``dryrun`` or ``ros2``."""

    name: str
    clock: Clock
    cell: Cell
    arms: Mapping[str, Arm]
    grippers: Mapping[str, Gripper]
    tools: Mapping[str, Tool]
    cameras: Mapping[str, Camera]
    stereo: Mapping[str, StereoPair]
    """The stereo pairs by the arm that carries them."""
    hands: Mapping[str, Hand]
    velocity_arms: Mapping[str, VelocityArm]
    human: HumanInterface | None
    programmer: ProgrammerInterface | None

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
