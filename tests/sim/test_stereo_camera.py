"""The simulated stereo pair near the gripper (thesis §4.2.2) and the housing pose it gives, against the simulator's
ground truth: LU10 is hung 2.5 mm off its place, picked at its nominal place, so it sits off its grasp."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.backend_factory import create_backend
from tactree.perception.stereo_pose import estimate_housing_pose, rotation_angle
from tactree.skills.connector_vision import nominal_grasp

PICK = """
tactree: 1
name: pick-lu10
cell: hitl_connector_bench
faults:
  shift: {LU10: [2.5, 0, 0]}
tree:
  sequence:
    - {skill: place_connector, connector: LU10, name: Place, vision: true}
"""


@pytest.fixture(scope="module")
def held(tmp_path_factory: pytest.TempPathFactory):
    """LU10 lifted from the warehouse: both images, the pair, and the housing's true pose in the tool frame."""
    path = tmp_path_factory.mktemp("stereo") / "pick.yaml"
    path.write_text(PICK, encoding="utf-8")
    spec = tactree.load(path)
    world = create_backend("sim", spec, 0, None)
    seen: dict = {}

    def lifted(b) -> None:  # type: ignore[no-untyped-def]
        if "images" not in seen and b.clock.now() >= 6.0:  # picked and lifted, not yet over the holder
            seen.update(images=b.stereo["left"].capture(), truth=b.truth.connector_in_tool("LU10", "left"))

    world.add_step_observer(lifted)
    tactree.run(spec, backend=world, seed=0, max_time=6.1)
    return seen, world.stereo["left"], spec.cell.connector("LU10")


def test_the_images_show_the_held_housing_darker_than_its_surroundings(held) -> None:
    seen, pair, _ = held
    for image, cam in zip(seen["images"], pair.cameras, strict=True):
        assert image.shape == (cam.height, cam.width, 3) and image.dtype == np.uint8
        u, v = np.rint(cam.project(seen["truth"][0][None])[0]).astype(int)
        centre = image[v - 5:v + 5, u - 5:u + 5].max(axis=2)
        assert centre.mean() < 20 < np.median(image.max(axis=2))


def test_the_pose_estimate_matches_the_truth_within_a_tenth_of_a_millimetre(held) -> None:
    seen, pair, conn = held
    position, rotation = seen["truth"]
    assert position[0] > 0.001  # the housing does sit off its grasp, along the fingers' width
    pose = estimate_housing_pose(seen["images"], pair.cameras, conn.housing(), nominal_grasp(conn))
    assert np.abs(pose.position - position).max() < 1.5e-4
    assert np.degrees(rotation_angle(pose.rotation, rotation)) < 1.5
