"""``reach`` and ``open_hand`` in trees on the wearable pick-and-place cell (thesis §5.4), and the shipped
``pick_and_place_ar10.yaml`` end to end: one operator carries the medium cube over the wall with shared autonomy,
and the simulator's ground truth has it put down at its place."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.backend_factory import create_backend
from tactree.errors import SpecError
from tests.conftest import TASK_SPECS


def run(write_spec, tree: str):
    spec = tactree.load(write_spec(f"tactree: 1\nname: t\ncell: ar10_pick_and_place\ntree:\n{tree}"))
    backend = create_backend("sim", spec, 0)
    return tactree.run(spec, backend, rate=100.0), backend


def test_reach_ends_at_the_object_and_at_home(write_spec) -> None:
    result, backend = run(write_spec, "  sequence:\n"
                          "    - {skill: reach, name: To the ball, to: object, object: sphere_large, height: 2cm}\n")
    assert result.status == "SUCCESS", result.failure
    ball = backend.cell.hand.objects["sphere_large"]
    assert np.linalg.norm(backend.velocity_arms["wearer"].position() - [*ball.at, ball.size / 2 + 0.02]) < 0.006
    result, backend = run(write_spec, "  sequence:\n"
                          "    - {skill: reach, to: place, object: cube_small, height: 10cm}\n    - {skill: reach, to: home}\n")
    assert result.status == "SUCCESS", result.failure
    assert np.linalg.norm(backend.velocity_arms["wearer"].position() - backend.cell.hand.home) < 0.006


def test_reach_fails_naming_what_the_cell_has_or_how_far_off_it_stuck(write_spec) -> None:
    result, _ = run(write_spec, "  skill: reach\n  name: To the mug\n  to: object\n  object: mug\n")
    assert result.status == "FAILURE" and "no object `mug` (it has cube_small, cube_medium" in str(result.failure)
    result, _ = run(write_spec, "  skill: reach\n  name: Too precise\n  to: object\n  object: cube_small\n  tolerance: 0.0001\n  settle: 0.01\n")
    assert result.status == "FAILURE" and "stuck" in str(result.failure) and "Too precise" in str(result.failure)


def test_reach_wants_an_object_for_an_object_and_none_for_home(write_spec) -> None:
    with pytest.raises(SpecError, match=r"spec.yaml:\d+:\d+: .*name the `object`"):
        tactree.load(write_spec("tactree: 1\nname: t\ncell: ar10_pick_and_place\ntree:\n  skill: reach\n  to: place\n"))


def test_open_hand_lets_go_of_a_grasped_object(write_spec) -> None:
    result, backend = run(write_spec, "  sequence:\n"
                          "    - {skill: reach, to: object, object: cylinder_medium, height: 5mm}\n"
                          "    - {skill: grasp_hmm_gain, params: {controller: constant_gain, target: 1.0, hold: 0.5s, reference_speed: 0.2}}\n"
                          "    - {skill: open_hand, rate: 1.0}\n")
    assert result.status == "SUCCESS", result.failure
    rig = backend.hands["hand"].rig
    assert np.all(rig.closure() == 0.0)
    assert np.linalg.norm(rig.tactile(), axis=1).max() < 0.1


def test_the_shipped_spec_carries_the_cube_over_the_wall_to_its_place() -> None:
    spec = tactree.load(TASK_SPECS / "pick_and_place_ar10.yaml")
    backend = create_backend("sim", spec, 2)
    result = tactree.run(spec, backend, seed=2, rate=100.0)
    assert result.status == "SUCCESS", result.failure
    cube = backend.truth.audit()["objects"]["cube_medium"]
    assert cube["placed"] and not cube["slipped"], cube


def test_the_shipped_spec_fails_on_an_overshoot_naming_the_object() -> None:
    spec = tactree.load(TASK_SPECS / "pick_and_place_ar10.yaml", overrides={"controller": "constant_gain"})
    result = tactree.run(spec, create_backend("sim", spec, 2), seed=2, rate=100.0)
    assert result.status == "FAILURE" and "Grasp cube_medium" in result.failure.node and "over max_force 1.6" in result.failure.reason
