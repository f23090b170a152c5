"""A parallel composite with an "at least N of M" success policy.

All children are ticked every tick (those that already succeeded are not
ticked again). The node succeeds once ``n`` children have succeeded and
fails once more than ``M − n`` have failed; either way the children still
running are halted. ``policy: all`` is ``n = M``, ``policy: one`` is ``n = 1``.
py_trees' own parallel fails on the first failing child whatever its policy,
which cannot express "one of these may fail".
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees

__all__ = ["ParallelAtLeast"]

Status = py_trees.common.Status
Behaviour = py_trees.behaviour.Behaviour


class ParallelAtLeast(py_trees.composites.Composite):
    """Succeeds when ``n`` children succeed, fails when that becomes impossible."""

    def __init__(self, name: str, children: list[Behaviour], n: int) -> None:
        super().__init__(name=name, children=children)
        self.n = n

    def tick(self) -> Iterator[Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.current_child = None
            self.initialise()
        for child in self.children:
            if child.status in (Status.SUCCESS, Status.FAILURE):
                continue
            yield from child.tick()
        succeeded = sum(c.status == Status.SUCCESS for c in self.children)
        failed = sum(c.status == Status.FAILURE for c in self.children)
        new_status = Status.RUNNING
        if succeeded >= self.n:
            new_status = Status.SUCCESS
        elif failed > len(self.children) - self.n:
            new_status = Status.FAILURE
            self.current_child = next(c for c in reversed(self.children) if c.status == Status.FAILURE)
        if new_status != Status.RUNNING:
            for child in self.children:
                if child.status == Status.RUNNING:
                    child.stop(Status.INVALID)
            self.stop(new_status)
        self.status = new_status
        yield self
