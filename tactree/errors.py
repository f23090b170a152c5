"""The one exception root of tactree, with one subclass per subsystem.

User errors (a wrong spec, a missing file, an unknown skill) are
:class:`SpecError`, which carries every diagnostic found, each with its
``file:line:col``; the CLI prints them and exits with code 2.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from tactree.trees.diagnostics import Diagnostic

__all__ = ["TactreeError", "SpecError", "RegistryError", "BackendError", "SkillFailure", "failure_reason"]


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


class SkillFailure(TactreeError):
    """Raised inside a skill program to end the skill in FAILURE with a reason."""


def failure_reason(exc: BaseException) -> str:
    """The reason a node failed because of ``exc``: the message, prefixed by the type unless it is a :class:`SkillFailure`."""
    if isinstance(exc, SkillFailure):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"
