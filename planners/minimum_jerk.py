"""Minimum-jerk point-to-point motion (Flash & Hogan 1985), the profile of a person's unhurried reach: the path the
simulated teacher guides the Panda along (§6.3.5) and the wearer's reach with the AR10 (§5.4)."""

from __future__ import annotations

import numpy as np

__all__ = ["minimum_jerk", "minimum_jerk_share", "duration_for_peak_speed", "PEAK_SPEED_FACTOR"]

PEAK_SPEED_FACTOR = 1.875
"""A minimum-jerk move's peak speed over its mean speed (15/8, at mid-move)."""


def minimum_jerk(start: np.ndarray, goal: np.ndarray, duration: float, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity at ``t`` [s] of the rest-to-rest minimum-jerk move from ``start`` to ``goal`` in
    ``duration`` [s]; before 0 it is at ``start``, after ``duration`` at ``goal``, at rest."""
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    s = float(np.clip(t / duration, 0.0, 1.0))
    where = start + (goal - start) * minimum_jerk_share(s)
    speed = (goal - start) * (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    return where, speed


def minimum_jerk_share(s: np.ndarray | float) -> np.ndarray:
    """How much of a minimum-jerk move is done at ``s``, its share of the duration (clipped to [0, 1]):
    10 s³ − 15 s⁴ + 6 s⁵."""
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def duration_for_peak_speed(distance: float, peak: float, shortest: float = 0.2) -> float:
    """The duration [s] of a minimum-jerk move over ``distance`` [m] whose peak speed is ``peak`` [m/s], at least
    ``shortest``."""
    return max(shortest, PEAK_SPEED_FACTOR * distance / peak)
