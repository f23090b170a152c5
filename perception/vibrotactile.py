"""The sensory-feedback encoding block of Fig. 5.1: grip strength from the fingertip sensors, mapped to the duty cycle
of a PWM vibration (thesis §5.3.4, §5.4.1; §6.2.3, Eq. 6.10–6.11).

Grip strength is the norm of one finger's tactile reading: the thumb's 3-axis force for the AR10 (Eq. 5.13), the
25 taxel voltages of one pad for the gripper (Eq. 5.14). The motors run a PWM of period 0.5 s whose duty cycle is
the feedback level. Two encodings: the level ψ of Eq. 6.11 on one motor, and the fixed-target experiment's two
motors (§5.4.2), one for the distance under the tolerance band and one for the distance over it, silent inside.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

__all__ = ["PWM_PERIOD", "grip_strength", "feedback_level", "pwm_on", "Feedback", "BandEncoding", "LevelEncoding", "SteadyHold",
           "BandHold"]

PWM_PERIOD = 0.5
"""Period of the vibration's PWM [s] (§5.4.1)."""


def grip_strength(reading: np.ndarray) -> float:
    """f_ext = ‖F‖ of one finger's tactile reading (Eq. 5.13 for a 3-axis force [N], Eq. 5.14 for 25 taxels [V])."""
    return float(np.linalg.norm(np.asarray(reading, dtype=float)))


def feedback_level(strength: float, low: float, high: float) -> float:
    """ψ = (w − w_min)/(w_max − w_min) clipped to [0, 1] (Eq. 6.11)."""
    if high <= low:
        raise ValueError(f"feedback range [{low}, {high}] is empty")
    return float(np.clip((strength - low) / (high - low), 0.0, 1.0))


def pwm_on(duty: float, t: float, period: float = PWM_PERIOD) -> bool:
    """Whether a motor driven at ``duty`` ∈ [0, 1] vibrates at time ``t`` [s]: on for the first ``duty`` of each period."""
    return duty > 0.0 and (t % period) < duty * period


@dataclass(frozen=True)
class BandEncoding:
    """The two-motor encoding of the fixed-target experiment: the duty of each motor grows with the distance from the
    band ``target ± tolerance``, one motor under it and one over it; ``span`` is the distance of full duty."""

    target: float
    tolerance: float = 0.1
    span: float = 1.0

    def __post_init__(self) -> None:
        if self.tolerance < 0 or self.span <= 0:
            raise ValueError(f"a band needs tolerance ≥ 0 and span > 0, got {self.tolerance} and {self.span}")

    def duties(self, strength: float) -> tuple[float, float]:
        """(under, over): the duty cycles of the two motors for a grip strength."""
        under = (self.target - self.tolerance - strength) / self.span
        over = (strength - self.target - self.tolerance) / self.span
        return float(np.clip(under, 0.0, 1.0)), float(np.clip(over, 0.0, 1.0))

    def inside(self, strength: float) -> bool:
        """Whether a grip strength lies in the band."""
        return abs(strength - self.target) <= self.tolerance


class Feedback(Protocol):
    """An encoding of the grip strength as the duty cycles of the two motors (under, over)."""

    def duties(self, strength: float) -> tuple[float, float]: ...


@dataclass(frozen=True)
class LevelEncoding:
    """One motor at the level ψ of Eq. 6.11 between no grip and ``full_scale`` (the recipe tasks' feedback, "duty
    cycle proportional to the estimated grip strength", §5.4); the second motor stays silent."""

    full_scale: float

    def duties(self, strength: float) -> tuple[float, float]:
        return feedback_level(strength, 0.0, self.full_scale), 0.0


class SteadyHold:
    """Whether a grip has held still — within ``tolerance`` of where it settled, above ``floor`` — for ``hold``
    seconds (a grasp at a level the operator judges, §5.4: "steadily grasp each object at the level they judged
    appropriate")."""

    def __init__(self, tolerance: float, hold: float, floor: float) -> None:
        self.tolerance, self.hold, self.floor = tolerance, hold, floor
        self.since: float | None = None
        self.settled = 0.0
        """Where the grip settled (its value when the current still spell began)."""

    def update(self, strength: float, now: float) -> bool:
        """Note the grip strength at run time ``now`` [s]; whether it has now been still for ``hold``."""
        if strength < self.floor or (self.since is not None and abs(strength - self.settled) > self.tolerance):
            self.since = None
        if self.since is None and strength >= self.floor:
            self.since, self.settled = now, strength
        return self.since is not None and now - self.since >= self.hold - 1e-9


class BandHold:
    """Whether a grip has stayed in a band for ``hold`` seconds without leaving it (the success rule of §5.4.2)."""

    def __init__(self, band: BandEncoding, hold: float) -> None:
        self.band = band
        self.hold = hold
        self.since: float | None = None
        """When the grip last entered the band, ``None`` while it is out."""

    def update(self, strength: float, now: float) -> bool:
        """Note the grip strength at run time ``now`` [s]; whether it has now been in the band for ``hold``."""
        if not self.band.inside(strength):
            self.since = None
        elif self.since is None:
            self.since = now
        return self.since is not None and now - self.since >= self.hold - 1e-9
