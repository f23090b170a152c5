"""``turn`` on the wearable AR10, and a short recipe step in a tree (thesis §5.4): the simulated operator, told
HIGH or LOW and feeling only the grip's vibration, grips the jar's lid, and the forearm's turn unscrews it in the
firm grip while the fingers slide round it in the light one."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.backend_factory import create_backend
from tactree.errors import BackendError
from tactree.skills.turn import turned_about
from tests.conftest import TASK_SPECS

UNSCREW = """\
tactree: 1
name: t
cell: ar10_kitchen
tree:
  sequence:
    - {skill: reach, to: object, object: jar, height: 8cm}
    - {skill: reach, to: object, object: jar, height: 5mm, speed: 0.15, tolerance: 2mm}
    - skill: grasp_hmm_gain
      name: Grip the lid
      params: {level: LEVEL, hold: 1s, full_scale: 2.5}
      timeout: 60s
    - {skill: turn, name: Unscrew, axis: z, angle: 120, speed: 60}
"""


def test_turned_about_reads_a_rotation_about_an_axis() -> None:
    c, s = np.cos(0.7), np.sin(0.7)
    about_z = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert turned_about(np.eye(3), about_z, np.array([0, 0, 1.0])) == pytest.approx(0.7)
    assert turned_about(about_z, np.eye(3), np.array([0, 0, 1.0])) == pytest.approx(-0.7)
    assert turned_about(np.eye(3), about_z, np.array([1.0, 0, 0])) == pytest.approx(0.0, abs=1e-9)


def test_turn_turns_the_hand_in_place(write_spec) -> None:
    spec = tactree.load(write_spec("tactree: 1\nname: t\ncell: ar10_kitchen\ntree:\n  skill: turn\n  axis: x\n  angle: -45\n"))
    backend = create_backend("sim", spec, 0)
    arm = backend.velocity_arms["wearer"]
    start, here = arm.rotation(), arm.position()
    result = tactree.run(spec, backend, rate=100.0)
    assert result.status == "SUCCESS", result.failure
    assert np.degrees(turned_about(start, arm.rotation(), np.array([1.0, 0, 0]))) == pytest.approx(-45, abs=5)
    assert np.linalg.norm(arm.position() - here) < 0.005


def test_the_panda_keeps_its_gripper_pointing_down() -> None:
    spec = tactree.load(TASK_SPECS / "pbd" / "reproduce.yaml")
    arm = create_backend("sim", spec, 0).velocity_arms["panda"]
    with pytest.raises(BackendError, match="does not turn"):
        arm.set_velocity([0, 0, 0], [0, 0, 1.0])


@pytest.mark.parametrize(("level", "unscrewed"), [("HIGH", True), ("LOW", False)])
def test_the_operator_unscrews_the_lid_at_high_and_slides_round_it_at_low(write_spec, level: str, unscrewed: bool) -> None:
    spec = tactree.load(write_spec(UNSCREW.replace("LEVEL", level)))
    backend = create_backend("sim", spec, 0)
    result = tactree.run(spec, backend, seed=0, rate=100.0)
    assert result.status == "SUCCESS", result.failure
    lid = backend.truth.audit()["objects"]["jar"]
    assert lid["unscrewed"] == unscrewed, lid
    grip = result.metrics["Grip the lid"]["grip"]
    assert (grip > 1.8) if level == "HIGH" else (grip < 1.0), grip
