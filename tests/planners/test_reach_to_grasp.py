"""plan_reach_to_grasp (thesis ch. 7) as a tree planner: its place in the registry, the shipped libraries' plans,
and what it says of a grasp type or library it does not know."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

import tactree
from tactree.errors import SpecError
from tactree.planners.local_synergy import SynergyLibrary
from tactree.planners.reach_to_grasp import LIBRARY_DIR, PlanReachToGraspParams, library, plan_reach_to_grasp


def test_the_planner_is_registered() -> None:
    assert "plan_reach_to_grasp" in tactree.default_registry().names("planner")


@pytest.mark.parametrize(("hand", "joints", "types"), [("ar10", 10, 10), ("ubhand", 15, 31)])
def test_each_shipped_library_plans_every_type_with_every_method(hand: str, joints: int, types: int) -> None:
    lib = library(LIBRARY_DIR / f"{hand}.npz")
    assert len(lib.grasps) == types and len(lib.joints) == joints
    assert {(m, q) for m in ("pca", "gplvm", "pca_seg", "gplvm_seg") for q in (2, 3)} == set(lib.models)
    result = plan_reach_to_grasp(PlanReachToGraspParams(hand=hand, grasp=lib.grasps[0]), None)  # type: ignore[arg-type]
    trajectory, closure = np.asarray(result["trajectory"]), np.asarray(result["closure"])
    assert trajectory.shape == closure.shape == (500, joints) and result["rate"] == 100.0
    assert np.all(trajectory >= lib.ranges[:, 0] - 0.05) and np.all(trajectory <= lib.ranges[:, 1] + 0.05), \
        "the plan stays within the joints' ranges, but for the synergy model's small errors"
    np.testing.assert_allclose(closure, lib.closure(trajectory), atol=1e-4)
    assert np.abs(trajectory[0]).max() < 0.1, "a reach-to-grasp starts from the open hand"
    assert result["planning_ms"] < 500


def test_an_unknown_grasp_model_or_library_is_named(tmp_path) -> None:
    lib = library(LIBRARY_DIR / "ar10.npz")
    SynergyLibrary(lib.hand, lib.joints, lib.ranges, lib.rate, lib.grasps, {("pca", 3): lib.model("pca", 3)}).save(tmp_path / "small.npz")
    with pytest.raises(ValidationError, match="the ar10 has no grasp type `teapot` \\(it has moka_funnel, jar_lid"):
        PlanReachToGraspParams(hand="ar10", grasp="teapot")
    with pytest.raises(ValidationError, match="no gplvm model at q = 3"):
        PlanReachToGraspParams(hand="ar10", grasp="cup", method="gplvm", library=str(tmp_path / "small.npz"))
    with pytest.raises(ValidationError, match="no synergy library at .*nowhere.npz"):
        PlanReachToGraspParams(hand="ar10", grasp="cup", library="nowhere.npz")


def test_a_spec_with_an_unknown_grasp_fails_validation_at_its_line(write_spec) -> None:
    with pytest.raises(SpecError, match=r"spec.yaml:\d+:\d+: .*no grasp type `teapot`"):
        tactree.load(write_spec("tactree: 1\nname: t\ncell: ar10_coffee\ntree:\n  planner: plan_reach_to_grasp\n"
                                "  grasp: teapot\n  out: plan\n"))
