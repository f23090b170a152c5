"""Planners: nodes that compute in a worker and write their result to the blackboard.

:mod:`tactree.planners.stiffness_ga` is the genetic path planner of ch. 2 itself, :mod:`tactree.planners.plan_path_ga`
its tree node, :mod:`tactree.planners.elastic_cords` the analytic spring model of its force source.

:mod:`tactree.planners.timing` is motion planning of another kind, not a node: the TOPP-RA timing of the
simulated arm's ``move_to`` lines.
"""

from __future__ import annotations

from tactree.registry import Registry

__all__ = ["register"]


def register(registry: Registry) -> None:
    """Add the built-in planners to ``registry``."""
    from tactree.planners import grasp_geometry, plan_path_ga, reach_to_grasp

    registry.add(grasp_geometry.PLANNER, origin="tactree.planners")
    registry.add(plan_path_ga.PLANNER, origin="tactree.planners")
    registry.add(reach_to_grasp.PLANNER, origin="tactree.planners")
