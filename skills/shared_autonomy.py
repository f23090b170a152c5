"""The closed loop of thesis Fig. 5.1, one tick at a time: operator sEMG → intent σ_db → per-finger gains from the
phase posteriors → synergy joint velocities → tactile → grip-strength estimate → vibrotactile command.

* Intent: :class:`~tactree.perception.intent_decoder.IntentDecoder` (Eq. 5.11–5.12), zero while the stream is out.
* Gains: λ_i from each sensorized finger's phase HMM (Eq. 5.3, filtered by Eq. 5.9), or one constant gain (the
  thesis's baseline, ``phase=None``). The HMMs observe the tactile readings (ch. 5) or the velocity–force pair
  [v, ‖T‖] of ch. 6 (``observation="velocity_force"``, Eq. 6.7–6.9). Fingers without a sensor (the AR10's ring and little) take the gain of the
  last sensorized one.
* Command: Q̇ = Λ S_G σ_db (Eq. 5.7–5.8), in the device's units per second.
* Feedback: the grip strength of the reference finger (the thumb, or one gripper pad: Eq. 5.13–5.14), encoded as the
  two motors' duty cycles of the band encoding (or the level ψ on the first motor alone, Eq. 6.11) and switched by
  their 0.5 s PWM.

It talks to no device: the caller reads the sensors, feeds them in, and applies what :meth:`tick` returns, so the
same loop runs in the simulation, in a skill, or on a real hand.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from tactree.perception.grasp_quality import RiskTracker
from tactree.perception.intent_decoder import IntentDecoder
from tactree.perception.phase_gain import PhaseGain
from tactree.perception.vibrotactile import BandEncoding, Feedback, grip_strength, pwm_on

__all__ = ["SharedAutonomyLoop", "LoopStep", "GraspFigures", "reference_intent"]


def reference_intent(band: BandEncoding, strength: float, speed: float) -> float:
    """The constant speed reference of the gain analysis (§5.5.4), in place of an operator: σ = −speed (closing)
    while the grip is under the band, +speed (opening) over it, 0 inside."""
    under, over = band.duties(strength)
    return float(np.sign(over - under)) * speed


@dataclass(frozen=True)
class LoopStep:
    """What one tick decided."""

    velocity: np.ndarray
    """Q̇ per joint [device units/s]."""
    duties: tuple[float, float]
    """Duty cycles of the under- and the over-motor (the band encoding)."""
    motors: tuple[bool, bool]
    """Whether the under- and the over-motor vibrate now (their PWM at those duties)."""
    strength: float
    """The grip-strength estimate fed back [N or V]."""
    sigma: float
    """σ before the deadband (Eq. 5.11)."""
    sigma_db: float
    gains: np.ndarray
    """λ per sensorized finger."""


class SharedAutonomyLoop:
    """One hand's shared-autonomy loop. ``synergy`` is S_G per joint and ``joint_finger`` the sensorized finger whose
    gain each joint takes; ``phase`` is ``None`` for a constant gain ``constant_gain``; ``decoder`` is ``None`` when
    the intent is given at every tick."""

    def __init__(self, decoder: IntentDecoder | None, synergy: np.ndarray, joint_finger: np.ndarray, feedback: Feedback, *,
                 phase: PhaseGain | None = None, constant_gain: float = 1.0, reference_finger: int = 0,
                 observation: Literal["tactile", "velocity_force"] = "tactile") -> None:
        self.decoder = decoder
        self.synergy = np.asarray(synergy, dtype=float)
        self.joint_finger = np.asarray(joint_finger, dtype=int)
        if self.joint_finger.shape != self.synergy.shape:
            raise ValueError("one sensorized finger per joint")
        self.feedback = feedback
        self.phase = phase
        self.constant_gain = constant_gain
        self.reference_finger = reference_finger
        self.observation = observation
        fingers = int(self.joint_finger.max()) + 1
        self._gains = np.full(fingers, constant_gain) if phase is None else np.atleast_1d(np.asarray(phase.gain, dtype=float))

    def tick(self, raw_emg: np.ndarray | None, tactile: np.ndarray, now: float, *, intent: float | None = None) -> LoopStep:
        """One tick at run time ``now`` [s]: the sEMG samples since the last tick (n, 8) and each sensorized finger's
        tactile reading (fingers, features). ``intent`` replaces the decoded σ_db (a scripted reference instead of
        an operator, as in the gain analysis of §5.5.4)."""
        if intent is None:
            if self.decoder is None or raw_emg is None:
                raise ValueError("without an intent decoder, every tick needs its intent")
            sigma_db, sigma = self.decoder.update(raw_emg, now), self.decoder.sigma
        else:
            sigma_db = sigma = float(intent)
        if self.phase is not None:
            self._gains = np.atleast_1d(np.asarray(self.phase.update(self._observe(tactile, sigma_db)), dtype=float))
        velocity = self._gains[self.joint_finger] * self.synergy * sigma_db
        strength = grip_strength(tactile[self.reference_finger])
        under, over = self.feedback.duties(strength)
        return LoopStep(velocity, (under, over), (pwm_on(under, now), pwm_on(over, now)), strength, sigma, sigma_db,
                        self._gains.copy())

    def _observe(self, tactile: np.ndarray, sigma_db: float) -> np.ndarray:
        """What the phase models observe: the raw tactile readings (ch. 5), or per finger O = [v, ‖T‖] with the
        closing intent v = −σ_db (ch. 6, §6.3.2)."""
        if self.observation == "tactile":
            return tactile
        strength = np.linalg.norm(np.asarray(tactile, dtype=float), axis=1)
        return np.stack([np.full(strength.shape, -sigma_db), strength], axis=1)


class GraspFigures:
    """The §5.5.1 metrics of one grasp as it goes — completion time T_c, overshoot f_os = peak − target, effort
    M_e = ∫|σ| dt — and each finger's RI_max (§5.5.5) where the fingertips measure 3-axis forces (``risk``); the
    grasp skill and the bench trial (:mod:`tactree.experiments.hitl_trial`) both keep them here."""

    def __init__(self, target: float, fingers: tuple[str, ...], start: float, risk: RiskTracker | None) -> None:
        self.target, self.fingers, self.start, self.risk = target, fingers, start, risk
        self.now, self.peak, self.effort = start, 0.0, 0.0

    def update(self, step: LoopStep, tactile: np.ndarray, now: float, dt: float | None = None) -> np.ndarray:
        """Fold in one tick at run time ``now`` whose intent held for ``dt`` [s] (default: since the last tick);
        returns RI per finger now (NaN where undefined)."""
        self.effort += abs(step.sigma) * (now - self.now if dt is None else dt)
        self.now, self.peak = now, max(self.peak, step.strength)
        if self.risk is None:
            return np.full(len(self.fingers), np.nan)
        return self.risk.update(tactile, step.strength, now)

    @property
    def overshoot(self) -> float:
        """f_os = max(f_ext) − target so far."""
        return self.peak - self.target

    def metrics(self, dropouts: int | None) -> dict[str, float]:
        """The figures so far (RI_max only where defined; the sEMG dropouts where an operator is read)."""
        out = {"completion_time": self.now - self.start, "overshoot": self.overshoot, "effort": self.effort}
        if self.risk is not None:
            out.update({f"risk_max.{f}": float(v) for f, v in zip(self.fingers, self.risk.maximum, strict=True) if np.isfinite(v)})
        if dropouts is not None:
            out["emg_dropouts"] = float(dropouts)
        return out

    def summary(self, overshoot: bool = True) -> str:
        """T_c, f_os (unless ``overshoot`` is false: a grasp to a level has no target), M_e and RI_max as text."""
        ri = "" if self.risk is None else ", RI_max " + " / ".join(f"{f} {v:.3f}" for f, v in zip(self.fingers, self.risk.maximum, strict=True))
        f_os = f", f_os {self.overshoot:+.2f}" if overshoot else f", peak {self.peak:.2f}"
        return f"T_c {self.now - self.start:.1f} s{f_os}, M_e {self.effort:.2f}{ri}"
