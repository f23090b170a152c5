"""The operator of a human-in-the-loop programming session (thesis ch. 4): two 8-channel sEMG bracelets, one on each
forearm. It is a model, and a simple one:

* **The control forearm** (§4.3.2). Five muscle groups lie round it (:data:`GROUPS`): the wrist extensors and
  flexors, the ulnar deviators (ECU and FCU on the ulnar side), and the finger extensors and flexors. A gesture is a
  drive of each group (:data:`GESTURE_DRIVES`): wrist flexion, extension and adduction for the discrete decoder, rest,
  open and close for the continuous one. Each subject performs a gesture at an effort of their own and in a style
  of their own (every group's share perturbed per subject), with signal-dependent motor noise and first-order
  activation dynamics (τ = 40 ms); where the groups lie and how strongly the electrodes see them is drawn per
  subject too.
* **The other forearm** (§4.2.3) has extensors and flexors only, as the grasping cells' armband
  (:func:`~tactree.sim.semg_synth.draw_armband`). The subject co-contracts on purpose (both groups at once, to ask
  for retraining) and by accident: bursts of a random length, a Poisson number per minute.
* **Reaction.** A gesture asked for starts ``delay`` later (a human reaction time), and ramps up over ``ramp``.
  No two holds are alike: each hold's effort is the gesture's times a factor drawn per hold, and wanders within it.
* **Non-stationarity**, as a real armband has it: :meth:`ProgrammingOperator.don_again` re-wears the control
  bracelet at another rotation (electrode shift, up to ``shift`` either way); fatigue makes a gesture take more
  drive the longer the muscles have worked (``fatigue`` per minute of contraction); :meth:`drop_channel` lifts an
  electrode off the skin (its channel then carries noise and hum only).

The amplitudes, groups and gestures are a model of forearm anatomy as the literature describes it, not a
recording: the thesis gives no sEMG data. :func:`draw_programming_subjects` draws reproducible subjects.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from tactree.sim.operator import CALIBRATION_CUES
from tactree.sim.semg_synth import Armband, EmgSynthesizer, Muscles, activation, draw_armband, ornstein_uhlenbeck

__all__ = ["GROUPS", "GESTURE_DRIVES", "ProgrammingSubject",
           "draw_programming_subjects", "ProgrammingOperator"]

GROUPS = ("wrist_extensors", "wrist_flexors", "ulnar_deviators", "finger_extensors", "finger_flexors")
"""The control forearm's muscle groups, in the order of a drive vector."""
GESTURE_DRIVES: dict[str, tuple[float, ...]] = {
    "rest": (0.0, 0.0, 0.0, 0.0, 0.0),
    "flexion": (0.1, 1.0, 0.25, 0.0, 0.3),
    "extension": (1.0, 0.1, 0.25, 0.3, 0.0),
    "adduction": (0.35, 0.35, 1.0, 0.0, 0.1),
    "open": (0.3, 0.0, 0.05, 1.0, 0.1),
    "close": (0.05, 0.3, 0.05, 0.1, 1.0),
}
"""Each gesture's drive of each group, as a share of the gesture's effort: the prime mover at 1, the synergists and
stabilisers below it."""
WANDER = 0.1
"""Relative RMS of the effort's wander within a hold."""
WANDER_TAU = 1.0
"""Time constant of that wander [s]."""
_CENTRES = ((0.0, 0.0), (2.6, 3.1), (1.3, 1.8), (0.35, 0.8), (3.3, 3.8))
"""Range [rad] of each group's angle round the forearm, the wrist extensors at 0: the flexors on the volar side,
the ulnar deviators between, the finger muscles beside their wrist counterparts."""


@dataclass(frozen=True)
class ProgrammingSubject:
    """One simulated programmer's parameters."""

    index: int
    muscles: Muscles
    """The control forearm's five groups (:data:`GROUPS`)."""
    rotation: float
    """Where the control bracelet sits when first donned [rad]."""
    other: Armband
    """The other forearm's bracelet (extensors, flexors)."""
    efforts: dict[str, float]
    """Each gesture's effort (its prime mover's drive, 1 = a full contraction)."""
    variability: float
    """How much the effort of one hold differs from the next: a factor in [1 − v, 1 + v/2], drawn per hold."""
    style: dict[str, tuple[float, ...]]
    """Each gesture's drive of every group as this subject performs it, per unit of effort."""
    delay: float
    """Reaction time to a cue or to what the robot does [s]."""
    ramp: float
    """Time a gesture takes to reach its effort [s]."""
    rest: float
    """Resting drive of every group."""
    motor_noise: float
    """Relative standard deviation of the drives."""
    brace: float
    """Drive of both groups of the other forearm when co-contracting on purpose."""
    calibration_effort: float
    """Drive of each group in the other bracelet's calibration (one group at a time, which takes less effort)."""
    accidents: float
    """Accidental co-contractions per minute."""
    accident_length: tuple[float, float]
    """Range of an accidental co-contraction's length [s]."""
    accident_drive: tuple[float, float]
    """Range of its drive."""
    shift: float
    """Largest rotation of the control bracelet when donned again [rad]."""
    fatigue: float
    """Extra drive a gesture takes per minute of contraction (relative)."""


def draw_programming_subjects(n: int = 10, seed: int = 0, channels: int = 8) -> list[ProgrammingSubject]:
    """``n`` subjects drawn reproducibly from ``seed``."""
    rng = np.random.default_rng([seed, 4])
    out = []
    for i in range(n):
        centres = tuple(float(rng.uniform(lo, hi)) for lo, hi in _CENTRES)
        muscles = Muscles(centres, tuple(rng.uniform(1.5, 3.0, size=5)), tuple(rng.uniform(0.25, 0.8, size=5)),
                          tuple(rng.uniform(0.03, 0.1, size=5)))
        style = {g: tuple(float(d * rng.uniform(0.75, 1.25)) if d else 0.0 for d in drives) for g, drives in GESTURE_DRIVES.items()}
        efforts = {g: (0.0 if g == "rest" else float(rng.uniform(0.3, 0.6))) for g in GESTURE_DRIVES}
        low = float(rng.uniform(0.2, 0.5))
        out.append(ProgrammingSubject(
            index=i, muscles=muscles, rotation=float(rng.uniform(0, 2 * np.pi)), other=draw_armband(rng, channels),
            efforts=efforts, variability=float(rng.uniform(0.2, 0.5)), style=style, delay=float(rng.uniform(0.25, 0.45)), ramp=float(rng.uniform(0.2, 0.5)),
            rest=float(rng.uniform(0.02, 0.05)), motor_noise=float(rng.uniform(0.05, 0.15)), brace=float(rng.uniform(0.55, 0.9)),
            calibration_effort=float(rng.uniform(0.8, 1.0)),
            accidents=float(rng.uniform(0.5, 2.0)), accident_length=(0.3, float(rng.uniform(1.5, 2.5))),
            accident_drive=(low, float(rng.uniform(low + 0.2, 0.9))), shift=float(np.deg2rad(rng.uniform(10.0, 25.0))),
            fatigue=float(rng.uniform(0.03, 0.1)),
        ))
    return out


class ProgrammingOperator:
    """One subject wearing both bracelets; :meth:`emg` advances them by a step of any length."""

    def __init__(self, subject: ProgrammingSubject, rng: np.random.Generator, rate: float = 1000.0, channels: int = 8) -> None:
        self.subject, self.rate, self.channels = subject, rate, channels
        self._rng = rng
        self.rotation = subject.rotation
        """Where the control bracelet sits now [rad]."""
        self._dropped: set[int] = set()
        self._control = EmgSynthesizer(self._control_band(), rng, rate)
        self._other = EmgSynthesizer(subject.other, rng, rate)
        self._t = 0.0
        self._asked: list[tuple[float, tuple[str, float]]] = [(-np.inf, ("rest", 1.0))]
        self._wander = 0.0
        self._other_asked: list[tuple[float, tuple[float, float]]] = [(-np.inf, (0.0, 0.0))]
        self._level = np.zeros(len(GROUPS))
        self._activation = np.full(len(GROUPS), subject.rest)
        self._other_activation = np.full(2, subject.rest)
        self._accident_end = -np.inf
        self._accident_drive = 0.0
        self.worked = 0.0
        """Seconds of contraction so far (what fatigue grows with)."""
        self.accidental = 0
        """Accidental co-contractions so far."""

    @property
    def t(self) -> float:
        """The operator's clock [s]."""
        return self._t

    @property
    def gesture(self) -> str:
        """The gesture the subject performs now (the last one asked for at least ``delay`` ago)."""
        return str(_at(self._asked, np.array([self._t]))[0][0])  # type: ignore[index]

    @property
    def bracing(self) -> bool:
        """Whether the subject co-contracts the other forearm on purpose now."""
        drive = _at(self._other_asked, np.array([self._t]))[0]
        return min(drive) > 0  # type: ignore[call-overload]

    def perform(self, gesture: str, effort: float = 1.0) -> None:
        """Be asked (by a cue, or by one's own intent) to perform ``gesture``, at ``effort`` times the subject's own
        (softer to move slowly); it starts a reaction time later."""
        if gesture not in GESTURE_DRIVES:
            raise ValueError(f"unknown gesture `{gesture}`; choose one of {', '.join(GESTURE_DRIVES)}")
        s = self.subject
        factor = effort * float(self._rng.uniform(1.0 - s.variability, 1.0 + s.variability / 2))
        self._asked.append((self._t + s.delay, (gesture, factor)))

    def co_contract(self, on: bool) -> None:
        """Start (or stop) co-contracting the other forearm on purpose, a reaction time later."""
        level = self.subject.brace if on else 0.0
        self._other_asked.append((self._t + self.subject.delay, (level, level)))

    def calibrate_other(self) -> tuple[np.ndarray, np.ndarray]:
        """The other bracelet's calibration (§4.2.3's W is estimated offline): the cues of
        :data:`~tactree.sim.operator.CALIBRATION_CUES`, ``open`` an extension and ``close`` a flexion of that forearm
        alone, each a reaction time late; its raw sEMG [mV] and the cue at each sample."""
        raw, cues = [], []
        level = self.subject.calibration_effort
        for cue, duration in CALIBRATION_CUES:
            drive = {"open": (level, 0.0), "close": (0.0, level)}.get(cue, (0.0, 0.0))
            self._other_asked.append((self._t + self.subject.delay, drive))
            raw.append(self.emg(duration)[1])
            cues.append(np.full(raw[-1].shape[0], cue))
        return np.concatenate(raw), np.concatenate(cues)

    def don_again(self, rotation: float | None = None) -> float:
        """Take the control bracelet off and put it on again, rotated by ``rotation`` either way (default: up to the
        subject's ``shift``) (electrode shift); the rotation [rad]."""
        if rotation is None:
            moved = float(self._rng.uniform(-self.subject.shift, self.subject.shift))
        else:
            moved = float(rotation * self._rng.choice((-1.0, 1.0)))
        self.rotation += moved
        self._control.armband = self._control_band()
        return moved

    def drop_channel(self, channel: int) -> None:
        """Lift electrode ``channel`` of the control bracelet off the skin: from now on it sees no muscle."""
        if not 0 <= channel < self.channels:
            raise ValueError(f"channel {channel} is not one of the bracelet's 0–{self.channels - 1}")
        self._dropped.add(channel)
        self._control.armband = self._control_band()

    def emg(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The raw sEMG [mV] of both bracelets over the next ``dt`` seconds: (control, other), each (n, channels)."""
        n = int(round((self._t + dt) * self.rate)) - int(round(self._t * self.rate))
        if n <= 0:
            self._t += dt
            empty = np.zeros((0, self.channels))
            return empty, empty
        t = self._t + np.arange(1, n + 1) / self.rate
        control = self._control.samples(self._control_drives(t))
        other = self._other.samples(self._other_drives(t))
        self._t += dt
        self._asked, self._other_asked = _since(self._asked, self._t), _since(self._other_asked, self._t)
        return control, other

    def _control_band(self) -> Armband:
        """The control bracelet as it sits now; its electrodes' noise is the other bracelet's (the same skin and make)."""
        s = self.subject
        mixing = s.muscles.mixing(self.rotation, self.channels)
        mixing[sorted(self._dropped), :] = 0.0
        return replace(s.other, mixing=mixing)

    def _control_drives(self, t: np.ndarray) -> np.ndarray:
        s = self.subject
        per_gesture = {g: np.asarray(s.style[g]) * s.efforts[g] for g in GESTURE_DRIVES}
        target = np.stack([per_gesture[g] * factor for g, factor in _at(self._asked, t)])  # type: ignore[misc]
        # the drive ramps toward each hold's target over ``ramp`` (the target is constant between changes)
        step = 1.0 / (self.rate * s.ramp)
        level = np.empty_like(target)
        changes = np.concatenate([[0], np.flatnonzero(np.any(target[1:] != target[:-1], axis=1)) + 1, [len(t)]])
        current = self._level
        for a, b in zip(changes[:-1], changes[1:], strict=True):
            reach = step * np.arange(1, b - a + 1)[:, None]
            level[a:b] = current + np.clip(target[a] - current, -reach, reach)
            current = level[b - 1]
        self._level = current
        # the effort wanders within a hold (an Ornstein–Uhlenbeck process of relative size ``WANDER``)
        wander = ornstein_uhlenbeck(self._rng, len(t), WANDER, WANDER_TAU, self.rate, np.array([self._wander]))[:, 0]
        self._wander = float(wander[-1])
        worked = self.worked + np.cumsum(level.max(axis=1) > 0) / self.rate
        self.worked = float(worked[-1])
        level = level * (np.maximum(1.0 + wander, 0.0) * (1.0 + s.fatigue * worked / 60.0))[:, None]
        # signal-dependent motor noise
        drives = s.rest + level * (1 + s.motor_noise * self._rng.standard_normal(level.shape))
        return self._activate(np.maximum(drives, 0.0), "_activation")

    def _other_drives(self, t: np.ndarray) -> np.ndarray:
        s = self.subject
        asked = np.array(_at(self._other_asked, t), dtype=float)
        accident = np.zeros(len(t))
        starts = self._rng.random(len(t)) < s.accidents / 60.0 / self.rate
        for i in np.flatnonzero(starts | (t < self._accident_end)):
            if t[i] >= self._accident_end and starts[i]:
                self._accident_end = t[i] + self._rng.uniform(*s.accident_length)
                self._accident_drive = self._rng.uniform(*s.accident_drive)
                self.accidental += 1
            if t[i] < self._accident_end:
                accident[i] = self._accident_drive
        level = np.maximum(asked, accident[:, None])
        drives = s.rest + level * (1 + s.motor_noise * self._rng.standard_normal((len(t), 2)))
        return self._activate(np.maximum(drives, 0.0), "_other_activation")

    def _activate(self, target: np.ndarray, state: str) -> np.ndarray:
        out = activation(target, self.rate, getattr(self, state))
        setattr(self, state, out[-1])
        return out


def _at(changes: Sequence[tuple[float, object]], t: np.ndarray) -> list[object]:
    """The value in force at each time of ``t``, for changes (time, value) in time order, the first one at −∞."""
    index = np.searchsorted(np.array([at for at, _ in changes]), t, side="right") - 1
    return [changes[i][1] for i in index]


def _since(changes: list[tuple[float, object]], t: float) -> list[tuple[float, object]]:
    """``changes`` less those that a later one before ``t`` has replaced, the first kept at −∞."""
    last = int(np.searchsorted(np.array([at for at, _ in changes]), t, side="right")) - 1
    kept = changes[max(last, 0):]
    return [(-np.inf, kept[0][1]), *kept[1:]]
