"""What a human-in-the-loop programming session (thesis ch. 4) has learnt and chosen so far, kept in the run's memory
so its states (:mod:`~tactree.skills.hitl_programming`) share it, and the base of those states."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from tactree.backend import ProgrammerInterface
from tactree.perception.gesture_decoder import ContinuousDecoder, DiscreteDecoder
from tactree.perception.programmer_signals import ProgrammerSignals, programmer_signals
from tactree.perception.training_cues import Vibration
from tactree.skills.base import Program, SkillBehaviour
from tactree.topics import PROGRAMMING_TOPIC

__all__ = ["ProgrammingSession", "session_of", "ProgrammerSkill"]


@dataclass
class ProgrammingSession:
    """What a programming session has learnt and chosen so far."""

    options: list[str]
    discrete: DiscreteDecoder = field(default_factory=DiscreteDecoder)
    continuous: ContinuousDecoder = field(default_factory=ContinuousDecoder)
    selection: int = 0
    """The option the arm shows in State 1."""
    chosen: str | None = None
    """The branch confirmed in State 1."""
    grasped: bool = False
    """Whether State 3 has taken the chosen branch."""
    path: list[tuple[float, float, float]] = field(default_factory=list)
    """The taught carry, from the lifted pick to where State 3 ended [m]."""
    trainings: dict[str, int] = field(default_factory=lambda: {"discrete": 0, "continuous": 0})
    commands: list[tuple[float, str]] = field(default_factory=list)
    """State 1's decoded commands (run time, command)."""
    started: float = 0.0


def session_of(skill_: SkillBehaviour) -> ProgrammingSession:
    """The run's programming session, made on first use with the cell's branches as options (left to right)."""
    return skill_.ctx.memory.kept(("programming_session",),
                                  lambda: ProgrammingSession(skill_.ctx.cell.warehouse_order(), started=skill_.ctx.now()))


def _intensity(vibrations: list[Vibration], t: float) -> float:
    return max((v.intensity for v in vibrations if v.start <= t < v.start + v.duration), default=0.0)


class ProgrammerSkill(SkillBehaviour):
    """A state of the session: it needs the cell's programmer, and halting silences the motor."""

    def fsm_state(self) -> int:
        """This state's number in Fig. 4.5 (1–4)."""
        raise NotImplementedError

    def feel(self, intensity: float, signals: ProgrammerSignals | None, gesture: str = "", sigma: float = math.nan) -> None:
        """Run the motor at ``intensity`` and report the tick (state, γ, the decoded ``gesture`` and ``sigma``, the
        vibration, the option shown) for the run log, so a replay plots Fig. 4.7–4.10's signals."""
        programmer = self.ctx.backend.programmer
        assert programmer is not None
        programmer.vibrate(intensity)
        self.ctx.memory.report(PROGRAMMING_TOPIC, "tactree_msgs/ProgrammingTick", "programmer", {
            "state": self.fsm_state(), "gamma": signals.gamma if signals is not None else math.nan, "gesture": gesture,
            "sigma": sigma, "vibration": float(intensity), "selection": session_of(self).selection})

    def programmer(self) -> ProgrammerInterface:
        """The cell's programmer; the state fails without one."""
        backend, cell = self.ctx.backend, self.ctx.cell
        if backend.programmer is None:
            if cell.programmer is not None:
                self.fail(f"the {backend.name} backend does not serve the programmer of cell `{cell.name}`")
            self.fail(f"cell `{cell.name}` has no programmer: a programming session needs a `programmer:` block")
        return backend.programmer

    def signals(self) -> ProgrammerSignals:
        self.programmer()
        return programmer_signals(self.ctx)

    def operative(self, decoder: str, input_: str = "semg") -> tuple[ProgrammerSignals | None, ProgrammingSession, ProgrammerInterface]:
        """The signals, the session and the programmer of an operative state, whose ``decoder`` (``discrete`` or
        ``continuous``) must have been trained; on ``input_`` ``keypad`` (the teach pendant) no signals and no
        decoder."""
        programmer = self.programmer()
        session = session_of(self)
        if input_ == "keypad":
            return None, session, programmer
        if (session.discrete if decoder == "discrete" else session.continuous).scale is None:
            self.fail(f"the {decoder} decoder has not been trained: run `hitl_train` with `decoder: {decoder}` first")
        return programmer_signals(self.ctx), session, programmer

    def stop_devices(self) -> None:
        super().stop_devices()
        if self.ctx.backend.programmer is not None:
            self.ctx.backend.programmer.stop()

    def play(self, vibrations: list[Vibration], end: float, signals: ProgrammerSignals | None) -> Program:
        """Run the motor through ``vibrations`` until run time ``end``, the bracelets (if read) read every tick."""
        while self.ctx.now() < end:
            if signals is not None:
                signals.update(self.ctx.now())
            self.feel(_intensity(vibrations, self.ctx.now()), signals)
            yield None
        self.feel(0.0, signals)
