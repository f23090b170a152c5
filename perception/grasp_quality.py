"""Grasp quality from fingertip forces: the risk-of-instability index of thesis §5.5.5.

RI(t) = ‖f_T(t)‖ / ‖f_N(t)‖, the ratio of the tangential to the normal force a fingertip sensor measures: how close
the resultant contact force is to the friction cone's boundary (lower is more stable). The normal is the sensor's
normal axis, given per finger in the sensor frame; the tangential part is what is left of the force.
"""

from __future__ import annotations

from collections import deque

import numpy as np

__all__ = ["risk_of_instability", "RiskTracker", "MIN_NORMAL", "FINAL_WINDOW"]

FINAL_WINDOW = 0.5
"""Span over which a grasp's final RI is averaged [s] (the thesis does not say; one reading is one noise sample)."""
MIN_NORMAL = 0.05
"""Normal force under which RI is undefined (no contact: the ratio of two noise readings) [N]."""


def risk_of_instability(forces: np.ndarray, normals: np.ndarray, min_normal: float = MIN_NORMAL) -> np.ndarray:
    """RI per finger from ``forces`` (fingers, 3) and the sensors' unit ``normals`` (fingers, 3), both in each sensor's
    frame; NaN where the normal force is under ``min_normal`` (§5.5.5)."""
    f = np.atleast_2d(np.asarray(forces, dtype=float))
    n = np.atleast_2d(np.asarray(normals, dtype=float))
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    normal = np.sum(f * n, axis=1)
    tangential = np.linalg.norm(f - normal[:, None] * n, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(normal) >= min_normal, tangential / np.abs(normal), np.nan)


class RiskTracker:
    """The two RI figures of §5.5.5 over one grasp, per finger: RI_max from the instant the grip strength first
    reaches ``lower`` (the band's lower bound) on, and the final RI (its mean over the last ``FINAL_WINDOW`` s)."""

    def __init__(self, normals: np.ndarray, lower: float) -> None:
        self.normals = np.atleast_2d(np.asarray(normals, dtype=float))
        self.lower = lower
        self.reached = False
        self.maximum = np.full(len(self.normals), np.nan)
        self.current = np.full(len(self.normals), np.nan)
        self._recent: deque[tuple[float, np.ndarray]] = deque()

    def update(self, forces: np.ndarray, strength: float, now: float) -> np.ndarray:
        """Take one reading at run time ``now`` [s]; returns RI per finger now."""
        self.current = risk_of_instability(forces, self.normals)
        self.reached = self.reached or strength >= self.lower
        if self.reached:
            self.maximum = np.fmax(self.maximum, self.current)
        self._recent.append((now, self.current))
        while self._recent and self._recent[0][0] < now - FINAL_WINDOW:
            self._recent.popleft()
        return self.current

    @property
    def final(self) -> np.ndarray:
        """Mean RI per finger over the last ``FINAL_WINDOW`` s (NaN where it was never defined)."""
        stack = np.array([r for _, r in self._recent]) if self._recent else np.full((1, len(self.normals)), np.nan)
        seen = np.isfinite(stack)
        count = seen.sum(axis=0)
        total = np.where(seen, stack, 0.0).sum(axis=0)
        return np.where(count > 0, total / np.maximum(count, 1), np.nan)
