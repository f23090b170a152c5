"""The held housing's 6D pose from the stereo pair (thesis §4.2.2), on images drawn from the rig's own calibration:
a dark box on a bright background, as the simulated cell shows a housing against the pads and the board."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from tactree.cell import ConnectorType, StereoSpec
from tactree.errors import PerceptionError
from tactree.geometry import TOOL_DOWN
from tactree.perception.stereo_pose import box_corners, estimate_housing_pose, rotation_angle, rotation_vector
from tactree.stereo_rig import stereo_cameras

LU10 = ConnectorType(poles=2, length=0.022, first_wire_offset=0.004, pitch=0.005, width=0.011, depth=0.012, grasp_height=0.016)
CAMERAS = stereo_cameras(StereoSpec())
NOMINAL = (TOOL_DOWN.copy(), np.array([0.0, 0.0, LU10.grasp_height]))


def _draw(rotation: np.ndarray, position: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Both cameras' images of the housing at ``rotation``, ``position`` (tool frame), with 2 grey levels of noise."""
    corners = box_corners(*LU10.housing()) @ rotation.T + position
    images = []
    for cam in CAMERAS:
        image = np.full((cam.height, cam.width, 3), 150, np.uint8)
        hull = cv2.convexHull(cam.project(corners).astype(np.float32))
        cv2.fillConvexPoly(image, np.rint(hull.reshape(-1, 2) * 16).astype(np.int32), (12, 12, 12), cv2.LINE_AA, shift=4)
        noisy = image + rng.normal(0.0, 2.0, image.shape)
        images.append(np.clip(np.rint(noisy), 0, 255).astype(np.uint8))
    return images[0], images[1]


@pytest.mark.parametrize("seed", range(4))
def test_the_pose_of_a_housing_off_its_grasp_is_recovered(seed: int) -> None:
    rng = np.random.default_rng(seed)
    offset = rng.uniform(-0.003, 0.003, 3)  # a hand-hung branch grasped up to 3 mm off (thesis-cell faults: σ 2 mm)
    turn = rng.uniform(-1.0, 1.0, 3) * np.radians(1.5)
    rotation, position = NOMINAL[0] @ rotation_vector(turn), NOMINAL[1] + offset
    pose = estimate_housing_pose(_draw(rotation, position, rng), CAMERAS, LU10.housing(), NOMINAL)
    assert np.abs(pose.position - position).max() < 1e-4  # 0.1 mm
    assert np.degrees(rotation_angle(pose.rotation, rotation)) < 0.5
    assert pose.residual < 1.5 and min(pose.pixels) > 10000


def test_no_housing_in_view_is_a_perception_error() -> None:
    rng = np.random.default_rng(0)
    empty = tuple(np.clip(150 + rng.normal(0, 2, (c.height, c.width, 3)), 0, 255).astype(np.uint8) for c in CAMERAS)
    with pytest.raises(PerceptionError, match="no housing"):
        estimate_housing_pose(empty, CAMERAS, LU10.housing(), NOMINAL)  # type: ignore[arg-type]


def test_the_pair_converges_on_its_aim_point() -> None:
    spec = StereoSpec()
    for cam in CAMERAS:
        u, v = cam.project(np.array([spec.look_at]))[0]
        assert u == pytest.approx((cam.width - 1) / 2, abs=1e-6) and v == pytest.approx((cam.height - 1) / 2, abs=1e-6)
    assert np.linalg.norm(CAMERAS[0].position - CAMERAS[1].position) == pytest.approx(spec.baseline)
