"""The base of every built-in skill: a non-blocking program of backend commands.

A skill writes :meth:`SkillBehaviour.program` as a generator. It *yields* a
:class:`~tactree.backend.Command` to wait until that command completes (a
failed command fails the skill), yields :meth:`SkillBehaviour.sleep` to wait
for a while of run time, yields ``None`` to wait one tick, returns a
short message to succeed, and raises :class:`~tactree.errors.SkillFailure` to
fail with a reason. The py_trees lifecycle maps onto it (py_trees'
``demos/action.py`` contract): ``initialise`` binds params and starts the
program, ``update`` advances it by at most one command per tick and never
blocks, ``terminate`` (on success, failure or halt) cancels every command
the skill started and stops the devices it holds as resources. Any exception
in a program becomes this node's FAILURE.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Generator, Mapping, Sequence
from typing import Any, ClassVar, NoReturn

import py_trees
from pydantic import BaseModel

from tactree.backend import Command, CommandStatus
from tactree.context import RunContext
from tactree.errors import SkillFailure, failure_reason
from tactree.params_binding import ParamsBinding, blackboard_reader
from tactree.registry import GuardRef, SkillInfo

__all__ = ["Program", "SkillBehaviour", "Until", "skill"]

Program = Generator["Command | Until | None", None, "str | None"]
Status = py_trees.common.Status


class Until:
    """Yielded by a program to sleep until run time ``deadline`` [s] without being resumed each tick."""

    __slots__ = ("deadline",)

    def __init__(self, deadline: float) -> None:
        self.deadline = deadline


class SkillBehaviour(py_trees.behaviour.Behaviour):
    """A skill node; subclasses implement :meth:`program`."""

    INFO: ClassVar[SkillInfo]

    def __init__(self, name: str, binding: ParamsBinding, ctx: RunContext) -> None:
        super().__init__(name)
        self.binding = binding
        self.ctx = ctx
        self.params: Any = binding.instance
        self._program: Program | None = None
        self._waiting: Command | None = None
        self._until: float | None = None
        self._started: list[Command] = []
        self._pending_failure: str | None = None
        self._read = blackboard_reader(self, binding.refs.values())
        self.metrics: dict[str, float] = {}
        """Figures the last run of the skill measured (a grasp's completion time, overshoot …): they go into the
        run's result and a campaign's statistics."""

    # -- what subclasses write -------------------------------------------------
    @abc.abstractmethod
    def program(self) -> Program:
        """The skill's steps; see the module docstring."""

    def stop_devices(self) -> None:
        """Stop the devices this skill holds as resources (whenever it ends or is halted).

        Cancelling the skill's commands already stops their motions; this also
        stops whatever the program drove without a tracked command.
        """
        if self.params is None:
            return
        backend = self.ctx.backend
        tables = {"arm": backend.arms, "gripper": backend.grippers, "tool": backend.tools}
        for kind, name in self.INFO.resources_for(self.params.model_dump()).items():
            device = tables.get(kind, {}).get(name)
            if device is not None:
                device.stop()

    # -- py_trees lifecycle ----------------------------------------------------
    def initialise(self) -> None:
        self._waiting = None
        self._until = None
        self._started = []
        self._pending_failure = None
        self.metrics = {}
        try:
            self.params = self.binding.resolve(self._read)
            self._program = self.program()
        except Exception as exc:  # a bad blackboard value or a broken program
            self._program = None
            self._pending_failure = failure_reason(exc)

    def update(self) -> Status:
        if self._pending_failure is not None or self._program is None:
            self.feedback_message = self._pending_failure or "skill did not start"
            return Status.FAILURE
        try:
            return self._advance()
        except Exception as exc:  # every exception becomes this node's FAILURE
            self.feedback_message = failure_reason(exc)
            return Status.FAILURE

    def _advance(self) -> Status:
        program = self._program
        if self._until is not None:
            if self.ctx.now() < self._until - 1e-9:
                return Status.RUNNING
            self._until = None
        waiting = self._waiting
        if waiting is not None:
            if waiting.status is CommandStatus.RUNNING:
                return Status.RUNNING
            if waiting.status is not CommandStatus.SUCCEEDED:
                raise SkillFailure(f"{waiting.device} {waiting.kind} {waiting.status.value}: {waiting.reason}")
            self._waiting = None
        try:
            step = next(program)  # type: ignore[arg-type]
        except StopIteration as done:
            self.feedback_message = done.value or "done"
            return Status.SUCCESS
        if isinstance(step, Command):
            self._started.append(step)
            self._waiting = step
            self.feedback_message = f"{step.device}: {step.kind}"
        elif isinstance(step, Until):
            self._until = step.deadline
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.status != Status.RUNNING:
            # A late reset of a skill that already ended (a parent invalidating its finished children): it stopped
            # its devices when it ended, and stopping them again would cancel whatever a later skill now runs on them.
            return
        for command in self._started:
            command.cancel()
        self._started = []
        self._waiting = None
        if self._program is not None:
            self._program.close()
            self._program = None
        self.stop_devices()

    # -- helpers for programs --------------------------------------------------
    def send(self, command: Command) -> Command:
        """Track a command the program polls itself (instead of yielding it), so halting stops it.

        Finished commands need no stopping and are dropped here, so a program that re-plans a motion every
        tick (a compliant push) does not pile them up."""
        self._started = [c for c in self._started if not c.done]
        self._started.append(command)
        return command

    def fail(self, reason: str) -> NoReturn:
        """End the skill in FAILURE with ``reason``."""
        raise SkillFailure(reason)

    def sleep(self, seconds: float) -> Until:
        """A step to yield: wait ``seconds`` of run time without blocking."""
        return Until(self.ctx.now() + seconds)


def _guards(items: Sequence[str | tuple[str, Mapping[str, Any]]]) -> tuple[GuardRef, ...]:
    return tuple(GuardRef(i) if isinstance(i, str) else GuardRef(i[0], dict(i[1])) for i in items)


def skill(
    name: str,
    params: type[BaseModel],
    summary: str,
    resources: Mapping[str, str] | None = None,
    pre: Sequence[str | tuple[str, Mapping[str, Any]]] = (),
    hold: Sequence[str | tuple[str, Mapping[str, Any]]] = (),
    post: Sequence[str | tuple[str, Mapping[str, Any]]] = (),
) -> Callable[[type[SkillBehaviour]], type[SkillBehaviour]]:
    """Class decorator declaring a :class:`SkillBehaviour` subclass as skill ``name``."""

    def wrap(cls: type[SkillBehaviour]) -> type[SkillBehaviour]:
        cls.INFO = SkillInfo(
            name=name,
            params=params,
            factory=cls,  # type: ignore[arg-type]
            summary=summary,
            resources=dict(resources or {}),
            pre=_guards(pre),
            hold=_guards(hold),
            post=_guards(post),
            shielded=True,
        )
        return cls

    return wrap
