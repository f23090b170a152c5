"""The geometry of a cell's stereo pair (thesis §4.2.2): where each camera sits on the tool, which way it looks and
how it projects, from the cell's ``stereo:`` block (in the tool frame, :class:`~tactree.cell.StereoSpec`). The simulated cell mounts its cameras from it and the pose
estimator uses it as the pair's calibration, so both read one description.

Camera frames follow OpenCV: x to the image's right, y down, z along the optical axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactree.cell import StereoSpec

__all__ = ["PinholeCamera", "stereo_cameras"]


@dataclass(frozen=True)
class PinholeCamera:
    """One calibrated camera: its intrinsics and its pose in the tool frame."""

    matrix: np.ndarray
    """K, the 3 × 3 intrinsic matrix [px]."""
    width: int
    height: int
    position: np.ndarray
    """The optical centre in the tool frame [m]."""
    rotation: np.ndarray
    """The camera's axes (columns x, y, z) in the tool frame."""

    def to_camera(self, points: np.ndarray) -> np.ndarray:
        """Tool-frame points (N, 3) in this camera's frame."""
        return (np.asarray(points, dtype=float) - self.position) @ self.rotation

    def project(self, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (N, 2) of tool-frame points (N, 3) in front of the camera."""
        local = self.to_camera(points)
        uvw = local @ self.matrix.T
        return uvw[:, :2] / uvw[:, 2:3]


def _looking(position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The rotation of a camera at ``position`` looking at ``target`` with its image's up toward the flange (the tool's −z)."""
    z = target - position
    z = z / np.linalg.norm(z)
    x = np.cross(z, np.array([0.0, 0.0, -1.0]))  # image right: across the view and the tool's axis
    if np.linalg.norm(x) < 1e-9:
        x = np.array([0.0, 1.0, 0.0])
    x = x / np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], axis=1)


def stereo_cameras(spec: StereoSpec) -> tuple[PinholeCamera, PinholeCamera]:
    """The pair's two cameras, stacked along the tool's axis: the one nearer the flange first."""
    f = 0.5 * spec.height / np.tan(0.5 * spec.fovy)
    # the principal point at the image centre, in pixel-index coordinates (a pixel's centre is its index)
    matrix = np.array([[f, 0.0, (spec.width - 1) / 2], [0.0, f, (spec.height - 1) / 2], [0.0, 0.0, 1.0]])
    centre, target = np.asarray(spec.centre, dtype=float), np.asarray(spec.look_at, dtype=float)
    cams = []
    for side in (-1.0, 1.0):
        position = centre + np.array([0.0, 0.0, side * spec.baseline / 2])
        cams.append(PinholeCamera(matrix, spec.width, spec.height, position, _looking(position, target)))
    return cams[0], cams[1]
