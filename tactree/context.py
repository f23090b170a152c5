"""What every compiled node can reach at run time."""

from __future__ import annotations

from dataclasses import dataclass, field

from tactree.backend import Backend
from tactree.perception.guard_state import Perception, perception_for
from tactree.sim.cell_description import Cell

__all__ = ["RunContext", "BLACKBOARD_NAMESPACE"]

BLACKBOARD_NAMESPACE = "/tactree"
"""Blackboard namespace of planner outputs (``out: key`` → ``/tactree/key``)."""


@dataclass(frozen=True)
class RunContext:
    """The backend a tree acts through, the cell it acts on, and what perception remembers over the run."""

    backend: Backend
    perception: Perception = field(init=False, repr=False, compare=False)
    """Contact indicators and guard memories (:mod:`~tactree.perception.guard_state`), shared with the run log."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "perception", perception_for(self.backend))

    @property
    def cell(self) -> Cell:
        return self.backend.cell

    def now(self) -> float:
        """Current time in the run's time base [s]."""
        return self.backend.clock.now()
