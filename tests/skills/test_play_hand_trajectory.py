"""play_hand_trajectory with plan_reach_to_grasp (thesis ch. 7) on the wearable AR10: the shipped spec plans the
coffee can's grasp in the local GP-LVM synergies, closes the hand on the can and lifts it, by the simulator's ground
truth; a plan for another hand or no plan at all fails naming the node."""

from __future__ import annotations

import numpy as np

import tactree
from tactree.backend_factory import create_backend
from tactree.planners.reach_to_grasp import PlanReachToGraspParams, plan_reach_to_grasp
from tests.conftest import TASK_SPECS


def test_the_shipped_spec_plans_closes_on_and_lifts_the_coffee_can() -> None:
    spec = tactree.load(TASK_SPECS / "reach_to_grasp_ar10.yaml")
    backend = create_backend("sim", spec, 0)
    result = tactree.run(spec, backend, seed=0, rate=100.0)
    assert result.status == "SUCCESS", result.failure
    truth = backend.truth.audit()["objects"]["coffee_can"]
    assert truth["lifted"] and not truth["slipped"], truth
    assert result.metrics["Close on the coffee_can"]["contact"] > 0.2
    plan = np.clip(plan_reach_to_grasp(PlanReachToGraspParams(hand="ar10", grasp="coffee_can"), None)["closure"], 0.0, 1.0)  # type: ignore[arg-type]
    np.testing.assert_allclose(backend.hands["hand"].rig.closure(), plan[-1], atol=0.02)  # the set-points followed the plan


def test_a_plan_for_the_ub_hand_does_not_play_on_the_ar10(write_spec) -> None:
    spec = tactree.load(write_spec("tactree: 1\nname: t\ncell: ar10_coffee\ntree:\n  sequence:\n"
                                   "    - {planner: plan_reach_to_grasp, hand: ubhand, grasp: tripod, out: plan}\n"
                                   "    - {skill: play_hand_trajectory, name: Play it, trajectory: $plan}\n"))
    result = tactree.run(spec, create_backend("sim", spec, 0), rate=100.0)
    assert result.status == "FAILURE"
    assert "Play it" in str(result.failure) and "a hand of 15 joints (the ubhand); this hand has 10" in str(result.failure)


def test_something_that_is_not_a_plan_fails_saying_what_a_plan_is(write_spec) -> None:
    spec = tactree.load(write_spec("tactree: 1\nname: t\ncell: ar10_coffee\ntree:\n"
                                   "  {skill: play_hand_trajectory, name: Play it, trajectory: [[0, 0]]}\n"))
    result = tactree.run(spec, create_backend("sim", spec, 0), rate=100.0)
    assert result.status == "FAILURE" and "a planner result with `closure` and `rate`" in str(result.failure)
