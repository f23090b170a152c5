"""The reach-to-grasp data sets of thesis §7.4.1 made in simulation: the grasp-type tables, final postures found by
closing on the objects, human-like timing and the DTW alignment to 5 s at 100 Hz."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.experiments.grasp_types import GRASP_TYPES, SQUEEZE, grasp_type
from tactree.experiments.reach_to_grasp_data import RATE, close_on, demonstration, final_posture, generate, load_set
from tactree.sim.grasp_rig import HAND_JOINTS, joint_ranges


def test_the_tables_have_31_ub_hand_types_and_10_coffee_grasps() -> None:
    assert [g.index for g in GRASP_TYPES["ubhand"]] == list(range(1, 32))
    assert [g.index for g in GRASP_TYPES["ar10"]] == list(range(1, 11))
    assert {"moka_funnel", "jar_lid", "coffee_spoon"} <= {g.name for g in GRASP_TYPES["ar10"]}
    for hand, types in GRASP_TYPES.items():
        assert len({g.name for g in types}) == len(types)
        assert all(len(g.targets) == len(g.preshape) == len(HAND_JOINTS[hand]) for g in types)
    with pytest.raises(KeyError, match="no grasp type `teapot`"):
        grasp_type("ar10", "teapot")


def test_the_final_posture_stops_on_the_object_and_squeezes_past_contact() -> None:
    grasp = grasp_type("ubhand", "medium_wrap")
    rest, touching, ranges = close_on("ubhand", grasp, np.random.default_rng(0))
    final = final_posture("ubhand", grasp, np.random.default_rng(0))  # the same draw: the same closing
    targets = np.asarray(grasp.targets)
    joints = HAND_JOINTS["ubhand"]
    pips = [joints.index(f"{f}/pip") for f in ("index", "middle", "ring", "little")]
    assert {"index", "middle", "ring", "little", "thumb"} <= touching
    assert np.all(rest[pips] < targets[pips] - 0.1), "the cylinder stops the fingers before their set-points"
    np.testing.assert_allclose(final[pips], np.minimum(rest[pips] + SQUEEZE["ubhand"], ranges[pips, 1]))
    assert np.all((final >= ranges[:, 0]) & (final <= ranges[:, 1]))
    again = final_posture("ubhand", grasp, np.random.default_rng(1))
    assert not np.allclose(final, again), "the object stands a little differently in each trial"


def test_a_demonstration_opens_to_its_preshape_then_closes_thumb_first() -> None:
    grasp = grasp_type("ubhand", "power_sphere")
    final = np.asarray(grasp.targets)
    demo = demonstration("ubhand", grasp, final, np.random.default_rng(3))
    joints = HAND_JOINTS["ubhand"]
    assert 4.3 * RATE <= len(demo) <= 5.7 * RATE
    np.testing.assert_allclose(demo[0], 0.0, atol=0.02)  # the open hand, with the glove's noise
    np.testing.assert_allclose(demo[-1], final, atol=0.02)
    mcp = joints.index("index/mcp")
    assert demo[:, mcp].min() < -0.1, "the index opens past straight to the maximum aperture before it closes"

    plateau = int(0.42 * len(demo))  # after the opening, before the closing (TIMING)

    def half_closed(j: int) -> int:
        level = (demo[plateau - 5:plateau + 5, j].mean() + final[j]) / 2
        return plateau + int(np.argmax((demo[plateau:, j] - level) * np.sign(final[j] - level) > 0))
    order = [half_closed(joints.index(j)) for j in ("thumb/rot", "index/mcp", "middle/mcp", "ring/mcp", "little/mcp")]
    assert order == sorted(order), f"each digit closes after the one before it: {order}"
    assert half_closed(joints.index("index/mcp")) < half_closed(joints.index("index/pip")), "a digit's last joint lags its first"
    ranges = joint_ranges("ubhand")
    assert np.all(demo.min(axis=0) >= ranges[:, 0] - 0.02) and np.all(demo.max(axis=0) <= ranges[:, 1] + 0.02)


def test_a_set_is_aligned_to_5_s_at_100_hz_and_survives_its_file(tmp_path) -> None:
    data = generate("ar10", seed=0, grasps=("coffee_can", "cup"))
    assert data.trajectories.shape == (2, 5, 500, 10) and data.grasps == ("coffee_can", "cup")
    index = HAND_JOINTS["ar10"].index("index/j0")
    trials = data.trajectories[0]
    crossing = [np.argmax(t[:, index] > (t[0, index] + t[-1, index]) / 2) for t in trials]
    assert max(crossing) - min(crossing) <= 15, "after DTW the trials close at the same time (within 0.15 s)"
    data.save(tmp_path / "set.npz")
    again = load_set(tmp_path / "set.npz")
    assert again.grasps == data.grasps and again.joints == data.joints
    np.testing.assert_allclose(again.trajectories, data.trajectories, atol=1e-6)
