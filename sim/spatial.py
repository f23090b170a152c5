"""Small rotation helpers shared by the scene builder, IK and sensors (``rpy_matrix``, ``matrix_rpy``, ``rot_x`` and
``TOOL_DOWN`` live with :class:`~tactree.geometry.Pose`, which skills use too)."""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from tactree.geometry import TOOL_DOWN, matrix_rpy, rot_x, rpy_matrix

__all__ = ["rot_x", "rot_z", "rpy_matrix", "matrix_rpy", "quat_from_matrix", "quat_from_rpy", "TOOL_DOWN"]


def rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def quat_from_matrix(m: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(m, dtype=float).reshape(9))
    return q


def quat_from_rpy(rpy: Sequence[float]) -> np.ndarray:
    return quat_from_matrix(rpy_matrix(rpy))

