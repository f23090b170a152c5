"""Geometry types shared by every layer: poses and wrenches in the world frame, and roll/pitch/yaw rotations."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Pose", "rpy_matrix", "matrix_rpy", "rot_x", "TOOL_DOWN", "Wrench"]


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


def matrix_rpy(m: np.ndarray) -> tuple[float, float, float]:
    """Inverse of :func:`rpy_matrix` (pitch in [−π/2, π/2])."""
    pitch = float(np.arcsin(np.clip(-m[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(m[2, 1], m[2, 2]))
    yaw = float(np.arctan2(m[1, 0], m[0, 0]))
    return roll, pitch, yaw


def rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


TOOL_DOWN = rot_x(np.pi)
"""The tool's frame for rpy = (0, 0, 0): tool z (approach) points down, tool x along world x. A pose handed to an
arm carries roll/pitch/yaw *relative to this* orientation, so skills write ``rpy: [0, 0, 0]`` for a top-down grasp;
the tool frame's axes (z out of the tool, y the fingers' closing direction) are the pose frame's turned by it."""


@dataclass(frozen=True)
class Wrench:
    """Force [N] and torque [N·m] measured at a wrist, in the world frame."""

    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    torque: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def force_norm(self) -> float:
        return float(np.linalg.norm(self.force))
