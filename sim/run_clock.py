"""The run clock of a backend that keeps its own time: run time [s], advanced by the backend as it steps."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RunClock"]


@dataclass
class RunClock:
    t: float = 0.0
    """Run time [s]."""

    def now(self) -> float:
        return self.t
