"""plan_reach_to_grasp — a reach-to-grasp joint trajectory from a hand's synergy library (thesis ch. 7) as a tree
planner.

The planner decodes the grasp type's stored plan, its latent trajectory in each local synergy subspace, and blends
the local decodings by the smoothed HMM posteriors (:meth:`~tactree.planners.local_synergy.SynergyModel.plan`,
Eq. 7.6–7.9); the global and PCA baselines plan the same way with one codec. The result (``out:``) holds the joint
trajectory [rad] at the library's rate, the same as closure per joint (0 at the start of the joint's range, 1 at its
end: for the AR10, open and closed; what ``play_hand_trajectory`` drives a hand along), and how long planning took.

The shipped libraries (``task_specs/synergies/<hand>.npz``) are retrained by
``python -m tactree.experiments.synergy_models``; ``library:`` names another file.
"""

from __future__ import annotations

import time
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, model_validator

from tactree.context import RunContext
from tactree.errors import PlanningError
from tactree.modelcheck import StrictModel
from tactree.planners.local_synergy import METHODS, Method, SynergyLibrary, load_library
from tactree.registry import PlannerInfo

__all__ = ["PlanReachToGraspParams", "plan_reach_to_grasp", "library", "LIBRARY_DIR", "PLANNER"]

LIBRARY_DIR = Path(str(resources.files("tactree.task_specs") / "synergies"))
"""Where the shipped synergy libraries are, one per hand."""


@lru_cache(maxsize=8)
def library(path: Path) -> SynergyLibrary:
    """The synergy library at ``path``, loaded once."""
    if not path.is_file():
        raise PlanningError(f"no synergy library at {path} (retrain with `python -m tactree.experiments.synergy_models`)")
    return load_library(path)


class PlanReachToGraspParams(StrictModel):
    """Which hand's library, grasp type, method and latent dimension; checked against the library when the spec is
    loaded."""

    hand: Literal["ar10", "ubhand"] = Field("ar10", description="the hand whose synergy library plans: the AR10 (10 joints) "
                                            "or the UB-Hand-IV-like hand (15)")
    grasp: str = Field(description="the grasp type, by name (the AR10's coffee-preparation grasps, the UB hand's 31 types)")
    latent_dim: Literal[2, 3] = Field(3, description="q, the synergy subspaces' dimension")
    method: Method = Field("gplvm_seg", description=f"one of {', '.join(METHODS)}: local back-constrained GP-LVMs blended "
                           "by the HMM (ch. 7's method), or a baseline")
    library: str | None = Field(None, description="a synergy library file (default: the shipped one of `hand`)")

    def path(self) -> Path:
        """The library file these params read."""
        return Path(self.library) if self.library else LIBRARY_DIR / f"{self.hand}.npz"

    @model_validator(mode="after")
    def _known(self) -> PlanReachToGraspParams:
        try:
            lib = library(self.path())
        except PlanningError as e:
            raise ValueError(str(e)) from None
        if lib.hand != self.hand:
            raise ValueError(f"library {self.path()} is the {lib.hand}'s, not the {self.hand}'s")
        if self.grasp not in lib.grasps:
            raise ValueError(f"the {self.hand} has no grasp type `{self.grasp}` (it has {', '.join(lib.grasps)})")
        try:
            lib.model(self.method, self.latent_dim)
        except KeyError as e:
            raise ValueError(e.args[0]) from None
        return self


def plan_reach_to_grasp(p: PlanReachToGraspParams, ctx: RunContext) -> dict[str, Any]:
    """The grasp type's trajectory from its plan in the chosen synergy model."""
    lib = library(p.path())
    started = time.perf_counter()
    trajectory = lib.model(p.method, p.latent_dim).plan(p.grasp)
    seconds = time.perf_counter() - started
    closure = lib.closure(trajectory)
    return {"hand": p.hand, "grasp": p.grasp, "method": p.method, "latent_dim": p.latent_dim, "rate": lib.rate,
            "joints": list(lib.joints), "trajectory": trajectory.round(5).tolist(), "closure": closure.round(5).tolist(),
            "final": trajectory[-1].round(4).tolist(), "planning_ms": round(seconds * 1e3, 2)}


PLANNER = PlannerInfo("plan_reach_to_grasp", PlanReachToGraspParams, plan_reach_to_grasp,
                      "reach-to-grasp joint trajectory of a grasp type from local GP-LVM synergies blended by an HMM (ch. 7)")
