"""Kinesthetic demonstrations of thesis §6.3.5 in the simulation: the simulated teacher (:mod:`tactree.sim.teacher`)
guides the Panda through a pick-and-place of the block while a simulated operator (:mod:`tactree.sim.operator`)
sets the grip through the shared-autonomy loop of ch. 5 — the gripper's phase HMMs, sEMG, and the two-motor band
encoding around the grip the teacher wants (``target``). Every 10 ms the recorder keeps the sample y of Eq. 6.13:
the tool-centre point's position and velocity (the arm's encoders), the gripper's velocity command and the grip
strength of its reference pad (Eq. 5.14).

The operator keeps the gripper open until the block is between the pads; the teacher stops there until the operator has held the band for ``settle`` seconds, keeps the grip
regulated while carrying, and at the place opens the gripper on their own until the pads are free, then relaxes.
A demonstration counts if the block ends on the table within 1 cm of where it was put down, upright.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tactree.perception.intent_decoder import IntentDecoder
from tactree.perception.phase_gain import PhaseGain, ProbabilityFilter, evenly_spaced_gains
from tactree.perception.phase_model_file import load_phase_model
from tactree.perception.vibrotactile import BandEncoding, BandHold, pwm_on
from tactree.sim.hands import GRIPPER_CLOSED, GRIPPER_OPEN
from tactree.sim.operator import SimulatedOperator, Subject
from tactree.sim.panda import BLOCK_AT, BLOCKS, PLACE_AT, TABLE_TOP, PandaRig, build_panda
from tactree.sim.teacher import KinestheticTeacher, plan_demonstration
from tactree.skills.shared_autonomy import SharedAutonomyLoop

__all__ = ["Demonstration", "record_demonstration", "TICK", "grasp_point", "place_point"]

TICK = 0.01
"""Sample period of a demonstration [s] (the rate the gripper's phase HMMs run at)."""
GRASP_TIMEOUT = 20.0
"""Longest the teacher waits for the operator's grasp [s]."""
FREE = 0.05
"""Grip strength under which the pads count as free of the block [V]."""


@dataclass
class Demonstration:
    samples: np.ndarray
    """y(t) per tick, shape (T, 8): x_R [m], ẋ_R [m/s], q̇_G [closure/s, > 0 closes], f_G [V]."""
    phases: list[str]
    """The teacher's phase at each sample."""
    ok: bool
    reason: str
    block_error: float = float("nan")
    """Distance of the block from where it was put down at the end [m]."""
    grip_held: float = float("nan")
    """Mean grip strength while carrying [V]."""
    notes: dict[str, float] = field(default_factory=dict)


def grasp_point(block: str) -> np.ndarray:
    """Where the tool-centre point goes to grasp ``block`` (its centre, where it stands at the start)."""
    return np.array([*BLOCK_AT, TABLE_TOP + BLOCKS[block][2]])


def place_point(block: str) -> np.ndarray:
    return np.array([*PLACE_AT, TABLE_TOP + BLOCKS[block][2]])


def record_demonstration(subject: Subject, models: Sequence[Path], *, target: float = 1.5, block: str = "block",
                         seed: int = 0, settle: float = 1.0, k_min: float = 1.0, k_max: float = 4.0) -> Demonstration:
    """One demonstration by ``subject`` with the gripper's phase-model files ``models`` (one per pad)."""
    rig = build_panda(block, seed)
    rng = np.random.default_rng([seed, 7])
    operator = SimulatedOperator(subject, np.random.default_rng([seed, 1]))
    raw, cues = operator.calibration()
    decoder = IntentDecoder.calibrated(raw, cues)
    entries = [load_phase_model(Path(m), gains=3) for m in models]
    phase = PhaseGain([e.model for e in entries], evenly_spaced_gains(k_min, k_max, len(entries[0].model.startprob)),
                      alpha=ProbabilityFilter.with_cutoff(2.0, 1 / TICK).alpha)
    band = BandEncoding(target)
    loop = SharedAutonomyLoop(decoder, rig.gripper.synergy, rig.gripper.joint_fingers, band, phase=phase, constant_gain=k_max)
    start = rig.tcp()
    teacher = KinestheticTeacher(plan_demonstration(start, grasp_point(block), place_point(block), rng), start)
    held = BandHold(band, settle)
    span = GRIPPER_CLOSED - GRIPPER_OPEN
    samples, phases, carried = [], [], []
    pending = np.zeros((0, subject.armband.channels))
    t, waited, free_since = 0.0, 0.0, None
    while not teacher.done:
        tactile = rig.gripper.tactile()
        step = loop.tick(pending, tactile, t)
        grip_velocity = float(np.mean(step.velocity))
        samples.append([*rig.tcp(), *rig.tcp_velocity(), grip_velocity / span, step.strength])
        phases.append(teacher.phase)
        if teacher.phase in ("approach", "descend"):
            operator.intend(0.0)  # the gripper stays open until the block is between the pads
        elif teacher.phase == "grasp":
            operator.intend(None)
            waited += TICK
            if held.update(step.strength, t):
                teacher.release_hold(t)
            elif waited > GRASP_TIMEOUT:
                return Demonstration(np.array(samples), phases, False, f"no grasp in {GRASP_TIMEOUT:g} s (grip {step.strength:.2f} V)")
        elif teacher.phase in ("lift", "transport", "lower"):
            carried.append(step.strength)
        elif teacher.phase == "release":
            operator.intend(subject.speed)
            free_since = (free_since or t) if step.strength < FREE else None
            if free_since is not None and t - free_since >= 0.3:
                operator.intend(0.0)
                teacher.release_hold(t)
        rig.gripper.command_velocity(step.velocity, TICK)
        rig.command_velocity(teacher.velocity(t, rig.tcp()), TICK)
        rig.step(TICK)
        pending = operator.emg(TICK, [pwm_on(d, t) for d in step.duties])
        t += TICK
    return _judged(rig, block, np.array(samples), phases, carried)


def _judged(rig: PandaRig, block: str, samples: np.ndarray, phases: list[str], carried: list[float]) -> Demonstration:
    pos, rot = rig.block_pose()
    error = float(np.linalg.norm(pos[:2] - PLACE_AT))
    upright = rot[2, 2] > 0.98
    on_table = abs(pos[2] - (TABLE_TOP + BLOCKS[block][2])) < 0.005
    ok = error < 0.01 and upright and on_table
    reason = "placed" if ok else (f"block {error * 1000:.0f} mm from the place" if error >= 0.01 else
                                  "block not upright" if not upright else f"block not on the table (z {pos[2]:.3f} m)")
    return Demonstration(samples, phases, ok, reason, error, float(np.mean(carried)) if carried else float("nan"))
