"""The ``sim`` backend of a hand cell (thesis ch. 5–6): one simulated hand with its object (:mod:`tactree.sim.hands`) and
the simulated operator at the armband (:mod:`tactree.sim.operator`) behind the human interface. On a ``panda`` mount
the gripper is the Panda-like arm's end effector over a table with a block (:mod:`tactree.sim.panda`), and the arm is
the backend's one velocity arm, ``panda``; on a ``wearable`` mount the AR10 is on the wearer's forearm over a table
with objects and a wall (:mod:`tactree.sim.wearable`), the forearm its velocity arm ``wearer``.

Each :meth:`HandBackend.step` moves the hand's set-points at the velocity last set, steps the physics, and lets the
operator live through the same time: they feel the motors as they vibrate and produce the sEMG that the next
:meth:`OperatorInterface.emg` returns. The motors run their 0.5 s PWM at the duty last set by
:meth:`OperatorInterface.vibrate`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from tactree.backend import Command, CommandStatus
from tactree.cell import Cell
from tactree.errors import BackendError
from tactree.perception.vibrotactile import pwm_on
from tactree.sim.hands import HandRig, build_hand
from tactree.sim.kitchen import FREE_HAND_ACTIONS, FreeHand
from tactree.sim.operator import SimulatedOperator, draw_subjects
from tactree.sim.panda import build_panda
from tactree.sim.run_clock import RunClock
from tactree.sim.wearable import WearableTruth, build_wearable

__all__ = ["HandBackend", "SimHand", "SimVelocityArm", "OperatorInterface", "MOTORS", "checked_velocity"]

MOTORS = ("under", "over")
"""The vibration motors of the band encoding: under the band, over it (§5.4.2)."""


def checked_velocity(velocity: Sequence[float] | np.ndarray, joints: int, what: str = "a hand velocity") -> np.ndarray:
    """``velocity`` as an array of ``joints`` finite numbers, or the :class:`~tactree.errors.BackendError` saying why
    ``what`` is not one."""
    v = np.asarray(velocity, dtype=float)
    if v.shape != (joints,) or not np.all(np.isfinite(v)):
        raise BackendError(f"{what} is {joints} finite numbers, got {v.shape}")
    return v


class SimHand:
    """The :class:`~tactree.backend.Hand` of the simulation. A reading's sensor noise is drawn from a generator
    keyed by ``seed`` and the time stamp of ``clock``: whoever reads, and however often (the skill, the run log),
    the noise at a stamp is the same, so logging a run does not change it."""

    def __init__(self, name: str, rig: HandRig, clock: RunClock, seed: int = 0) -> None:
        self.name = name
        self.rig = rig
        self.clock = clock
        self.seed = seed
        self._reading: tuple[float, np.ndarray] | None = None
        self.fingers = rig.fingers
        self.features = rig.features
        self.synergy = rig.synergy
        self.joint_fingers = rig.joint_fingers
        self.pad_normals = rig.pad_normals
        self.taxel_pitch = rig.taxel_pitch
        self.velocity = np.zeros(rig.joints)

    def tactile(self) -> np.ndarray:
        now = self.clock.now()
        if self._reading is None or self._reading[0] != now:
            self._reading = (now, self.rig.tactile(np.random.default_rng([self.seed % 2**63, round(now * 1e6)])))
        return self._reading[1].copy()

    def set_velocity(self, velocity: np.ndarray) -> None:
        self.velocity = checked_velocity(velocity, self.velocity.size)

    def stop(self) -> None:
        self.velocity = np.zeros_like(self.velocity)
        self.rig.hold()


class _ArmRig(Protocol):
    """What a velocity arm drives: the Panda (:class:`~tactree.sim.panda.PandaRig`) or the wearer's forearm
    (:class:`~tactree.sim.wearable.WearableRig`)."""

    def tcp(self) -> np.ndarray: ...
    def tcp_rotation(self) -> np.ndarray: ...
    def command_velocity(self, linear: np.ndarray, dt: float) -> None: ...
    def hold_arm(self) -> None: ...


class SimVelocityArm:
    """The :class:`~tactree.backend.VelocityArm` of the simulation: the Panda-like arm of the PbD cell, or the
    wearer's forearm under the AR10 of the pick-and-place cell."""

    def __init__(self, name: str, rig: _ArmRig) -> None:
        self.name = name
        self.rig = rig
        self.velocity = np.zeros(3)
        self.angular = np.zeros(3)

    def position(self) -> np.ndarray:
        return self.rig.tcp()

    def rotation(self) -> np.ndarray:
        return self.rig.tcp_rotation()

    def set_velocity(self, linear: Sequence[float], angular: Sequence[float] | None = None) -> None:
        self.velocity = checked_velocity(linear, 3, "an arm velocity [m/s]")
        turn = np.zeros(3) if angular is None else checked_velocity(angular, 3, "an arm's turning rate [rad/s]")
        if np.any(turn) and not hasattr(self.rig, "command_rotation"):
            raise BackendError(f"`{self.name}` keeps its tool's orientation; it does not turn")
        self.angular = turn

    def stop(self) -> None:
        self.velocity = np.zeros(3)
        self.angular = np.zeros(3)
        self.rig.hold_arm()

    def apply(self, dt: float) -> None:
        """Move the arm at its velocities for ``dt`` [s]."""
        self.rig.command_velocity(self.velocity, dt)
        if np.any(self.angular):
            self.rig.command_rotation(self.angular, dt)  # type: ignore[attr-defined]


class OperatorInterface:
    """The :class:`~tactree.backend.HumanInterface` of the simulation: a simulated operator at the armband."""

    def __init__(self, operator: SimulatedOperator, dropouts: list[tuple[float, float]] | None = None,
                 free_hand: FreeHand | None = None) -> None:
        self.operator = operator
        self.free_hand = free_hand
        """What the operator's other hand can do to the cell's objects (a kitchen cell's; ``None``: nothing)."""
        self.dropouts = list(dropouts or [])
        """Run-time windows in which the stream is out: the operator lives on, their samples are lost."""
        self.duty = dict.fromkeys(MOTORS, 0.0)
        self._pending: list[np.ndarray] = []

    def emg(self) -> np.ndarray:
        samples = np.concatenate(self._pending) if self._pending else np.zeros((0, self.operator.subject.armband.channels))
        self._pending = []
        return samples

    def calibration(self) -> tuple[np.ndarray, np.ndarray]:
        return self.operator.calibration()

    def vibrate(self, pattern: str, intensity: float) -> Command:
        if pattern not in self.duty:
            raise BackendError(f"unknown vibration pattern `{pattern}`; choose one of {', '.join(MOTORS)}")
        self.duty[pattern] = float(np.clip(intensity, 0.0, 1.0))
        return Command("human", "vibrate", CommandStatus.SUCCEEDED)

    def instruct(self, instruction: str) -> None:
        words = instruction.split()
        if not words:
            self.operator.grip_at(None)
        elif words[0] == "grip" and len(words) == 2:
            try:
                self.operator.grip_at(words[1])
            except ValueError as exc:
                raise BackendError(str(exc)) from None
        elif words[0] in FREE_HAND_ACTIONS and len(words) == 2:
            if self.free_hand is None:
                raise BackendError(f"the operator's free hand has nothing to `{words[0]}` in this cell")
            self.free_hand.start(words[0], words[1])
        else:
            raise BackendError(f"the operator does not understand `{instruction}`")

    def stop(self) -> None:
        self.duty = dict.fromkeys(MOTORS, 0.0)
        self.operator.grip_at(None)

    def live(self, t: float, dt: float) -> None:
        """Let the operator live ``dt`` seconds from ``t``, feeling the motors as they run."""
        on = [pwm_on(self.duty[m], t) for m in MOTORS]
        samples = self.operator.emg(dt, on)
        if not any(start <= t < end for start, end in self.dropouts):
            self._pending.append(samples)


class HandBackend:
    """A hand cell in MuJoCo with its simulated operator."""

    name = "sim"

    def __init__(self, cell: Cell, seed: int | None = None) -> None:
        if cell.hand is None:
            raise BackendError(f"cell `{cell.name}` has no hand")
        setup = cell.hand
        self.cell = cell
        self.seed = 0 if seed is None else int(seed)
        self.clock = RunClock()
        self.velocity_arms: dict[str, SimVelocityArm] = {}
        self.truth: WearableTruth | None = None
        """What really happened to the objects of a ``wearable`` cell (for a campaign's verdict; trees never read it)."""
        free_hand, self.kitchen = None, None
        if setup.mount == "panda":
            panda = build_panda(setup.workpiece, self.seed)
            self.velocity_arms["panda"] = SimVelocityArm("panda", panda)
            rig = panda.gripper
        elif setup.mount == "wearable":
            wearable = build_wearable(setup, self.seed)
            self.velocity_arms["wearer"] = SimVelocityArm("wearer", wearable)
            self.truth = WearableTruth(wearable, None if setup.wall is None else setup.wall.x)
            free_hand, self.kitchen = wearable.free_hand, wearable.kitchen
            rig = wearable.hand
        else:
            rig = build_hand(setup.kind, self.seed)
        subjects = draw_subjects(setup.subjects, setup.subjects_seed)
        subject = setup.subject_for(self.seed)
        if subject >= len(subjects):
            raise BackendError(f"subject {subject} of {len(subjects)}")
        self.hands = {"hand": SimHand("hand", rig, self.clock, self.seed)}
        self.human = OperatorInterface(SimulatedOperator(subjects[subject], np.random.default_rng([self.seed, 1])),
                                       setup.emg_dropouts, free_hand)
        self.programmer = None
        self.stereo: dict = {}
        self.arms: dict = {}
        self.grippers: dict = {}
        self.tools: dict = {}
        self.cameras: dict = {}

    def step(self, dt: float) -> None:
        hand = self.hands["hand"]
        hand.rig.command_velocity(hand.velocity, dt)
        for arm in self.velocity_arms.values():
            arm.apply(dt)
        if self.human.free_hand is not None:
            self.human.free_hand.apply()
        hand.rig.step(dt)
        if self.kitchen is not None:
            self.kitchen.update()
        if self.truth is not None:
            self.truth.observe()
        self.human.live(self.clock.t, dt)
        self.clock.t += dt

    def active_commands(self) -> list[Command]:
        return []

    def stop_all(self) -> None:
        for hand in self.hands.values():
            hand.stop()
        for arm in self.velocity_arms.values():
            arm.stop()
        self.human.stop()

    def close(self) -> None:
        self.stop_all()
