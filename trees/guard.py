"""A compiled condition: evaluated on demand, never raising."""

from __future__ import annotations

from dataclasses import dataclass

from tactree.context import RunContext
from tactree.errors import failure_reason
from tactree.registry import ConditionInfo, GuardResult
from tactree.trees.binding import ParamsBinding, Reader

__all__ = ["Guard"]


@dataclass
class Guard:
    """One condition with its params; :meth:`check` turns any exception into a failed result."""

    name: str
    info: ConditionInfo
    binding: ParamsBinding

    def check(self, ctx: RunContext, read: Reader) -> GuardResult:
        try:
            params = self.binding.instance if self.binding.instance is not None else self.binding.resolve(read)
            return self.info.evaluate(params, ctx)
        except Exception as exc:  # a sensor error or a bad blackboard value fails the guard
            return GuardResult(False, message=failure_reason(exc))
