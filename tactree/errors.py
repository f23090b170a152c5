"""The one exception root of tactree, with one subclass per subsystem.

User errors (a wrong spec, a missing file, an unknown skill) are
:class:`SpecError`, which carries every diagnostic found, each with its
``file:line:col``; the CLI prints them and exits with code 2.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from tactree.diagnostics import Diagnostic

__all__ = ["TactreeError", "SpecError", "RegistryError", "BackendError", "WorldLost", "MotionError", "PlanningError", "PerceptionError",
           "SkillFailure", "failure_reason"]


class TactreeError(Exception):
    """Root of every error tactree raises on purpose."""


class SpecError(TactreeError):
    """A task spec or cell description is invalid; holds all diagnostics found."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join(d.format() for d in self.diagnostics))

    def __reduce__(self) -> tuple[type[SpecError], tuple[list[Diagnostic]]]:
        """Pickle with the diagnostics (a campaign's worker process sends the error back to the driver)."""
        return (SpecError, (self.diagnostics,))


class RegistryError(TactreeError):
    """A skill, condition or planner registration is malformed or clashes."""


class BackendError(TactreeError):
    """A backend cannot be created or cannot serve a request."""


class WorldLost(BackendError):
    """The world a run acts in stopped answering (a ROS 2 bridge or driver went away): the run ends as a FAILURE with
    this reason, its actuators stopped."""


class MotionError(TactreeError):
    """A motion that cannot be carried out as asked: a point out of the arm's reach, a path no timing fits."""


class PlanningError(TactreeError):
    """A planner found no answer for its params: more wires than a branch has, no cords to plan against, a search
    halted before it measured anything."""


class PerceptionError(TactreeError):
    """Signals that cannot be turned into meaning: a calibration whose cues do not separate, sEMG samples that are
    not finite numbers."""


class SkillFailure(TactreeError):
    """Raised inside a skill program to end the skill in FAILURE with a reason."""


def failure_reason(exc: BaseException) -> str:
    """The reason a node failed because of ``exc``: the message, prefixed by the type unless it is a :class:`SkillFailure`."""
    if isinstance(exc, SkillFailure):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"
