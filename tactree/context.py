"""What every compiled node can reach at run time."""

from __future__ import annotations

from dataclasses import dataclass

from tactree.backend import Backend
from tactree.sim.cell_description import Cell

__all__ = ["RunContext", "BLACKBOARD_NAMESPACE"]

BLACKBOARD_NAMESPACE = "/tactree"
"""Blackboard namespace of planner outputs (``out: key`` → ``/tactree/key``)."""


@dataclass(frozen=True)
class RunContext:
    """The backend a tree acts through and the cell it acts on."""

    backend: Backend

    @property
    def cell(self) -> Cell:
        return self.backend.cell

    def now(self) -> float:
        """Current time in the run's time base [s]."""
        return self.backend.clock.now()
