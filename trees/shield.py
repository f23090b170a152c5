"""Make a third-party behaviour safe to tick: its exceptions become FAILURE.

Built-in skill, condition and planner nodes catch their own exceptions; a
plugin's behaviour may not, so the compiler shields it: an exception in
``initialise`` or ``update`` fails the node with the exception as its reason,
and one in ``terminate`` is recorded in its feedback message instead of
breaking the halt of the rest of the tree.
"""

from __future__ import annotations

import py_trees

from tactree.errors import failure_reason

__all__ = ["shield"]

Status = py_trees.common.Status


def shield(behaviour: py_trees.behaviour.Behaviour) -> py_trees.behaviour.Behaviour:
    """Wrap ``behaviour``'s lifecycle methods in place and return it."""
    initialise, update, terminate = behaviour.initialise, behaviour.update, behaviour.terminate
    failure: list[str] = []

    def safe_initialise() -> None:
        failure.clear()
        try:
            initialise()
        except Exception as exc:
            failure.append(failure_reason(exc))

    def safe_update() -> Status:
        if failure:
            behaviour.feedback_message = failure[0]
            return Status.FAILURE
        try:
            return update()
        except Exception as exc:
            behaviour.feedback_message = failure_reason(exc)
            return Status.FAILURE

    def safe_terminate(new_status: Status) -> None:
        try:
            terminate(new_status)
        except Exception as exc:
            behaviour.feedback_message = f"terminate raised {failure_reason(exc)}"

    behaviour.initialise = safe_initialise  # type: ignore[method-assign]
    behaviour.update = safe_update  # type: ignore[method-assign]
    behaviour.terminate = safe_terminate  # type: ignore[method-assign]
    return behaviour
