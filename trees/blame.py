"""Failure reports ("blame"): which node failed, why, with which guard values, when.

When a run fails, :func:`blame` follows the chain of failures from the root
down: a composite keeps the child that decided its outcome as
``current_child`` and a decorator has one child, so the walk needs no
per-tick bookkeeping (nothing is added to the tick loop). The deepest failed
node's feedback message is the reason.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import py_trees

from tactree.trees.jsonable import jsonable

__all__ = ["GuardValue", "Blame", "blame", "node_path"]

Status = py_trees.common.Status
Behaviour = py_trees.behaviour.Behaviour


@dataclass(frozen=True)
class GuardValue:
    """One guard evaluation shown in a blame: what it read against what it needed, and how it was
    allowed to settle (``debounce`` [s], ``hysteresis`` in the threshold's unit; the message says both)."""

    name: str
    ok: bool
    value: float | str | None
    threshold: float | str | None
    message: str
    debounce: float = 0.0
    hysteresis: float = 0.0


@dataclass(frozen=True)
class Blame:
    """The deepest failing node of a failed run."""

    node: str
    path: list[str]
    reason: str
    time: float
    kind: str = ""
    location: str = ""
    guards: list[GuardValue] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        out = jsonable(asdict(self))
        out["path"] = " › ".join(self.path)
        return out

    def format(self) -> str:
        lines = [f"FAILURE at t = {self.time:.3f} s", "  " + " › ".join(self.path), f"  reason: {self.reason}"]
        if self.location:
            lines.append(f"  defined at {self.location} ({self.kind})")
        for g in self.guards:
            lines.append(f"  guard {g.name}: {'ok' if g.ok else 'FAILED'}: {g.message or g.value}")
        return "\n".join(lines)


def node_path(root: Behaviour, target: Behaviour) -> list[str]:
    """Names from ``root`` down to ``target``."""
    chain = []
    node: Behaviour | None = target
    while node is not None:
        chain.append(node.name)
        if node is root:
            break
        node = node.parent
    return list(reversed(chain))


def _guard_values(behaviour: Behaviour) -> list[GuardValue]:
    last = getattr(behaviour, "last", None)
    if last is None:
        return []
    pairs = last if isinstance(last, list) else [(behaviour.guard.name, last)]
    return [GuardValue(name, r.ok, r.value, r.threshold, r.message, r.debounce, r.hysteresis) for name, r in pairs]


def _failed_child(node: Behaviour) -> Behaviour | None:
    if isinstance(node, py_trees.decorators.Decorator):
        child = node.decorated
    else:
        child = getattr(node, "current_child", None)
    return child if child is not None and child.status == Status.FAILURE else None


def blame(root: Behaviour, time: float) -> Blame:
    """Walk down from a failed ``root`` along the children that decided each failure."""
    node = root
    while (child := _failed_child(node)) is not None:
        node = child
    spec = getattr(node, "tactree_spec", None)
    guards: list[GuardValue] = []
    for candidate in (node, *node.children):
        guards.extend(_guard_values(candidate))
    return Blame(
        node=node.name,
        path=node_path(root, node),
        reason=node.feedback_message or "failed",
        time=time,
        kind=f"{spec.kind} {spec.target}".strip() if spec is not None else type(node).__name__,
        location=str(spec.loc) if spec is not None else "",
        guards=guards,
    )
