"""Where a programming session's operative states take their commands from: the intent decoders on the control
bracelet (thesis §4.3.2), or the teach pendant of the baseline interface the thesis lacks (§4.4).

Each reader is called once per tick with the run time and whether the state can take a command now (the arm has
finished showing an option); it returns the command given, if any.
"""

from __future__ import annotations

from typing import Literal

from tactree.backend import ProgrammerInterface
from tactree.perception.gesture_decoder import DISCRETE_COMMANDS, ContinuousDecoder, DiscreteDecoder
from tactree.perception.muscle_synergy import deadband
from tactree.perception.programmer_signals import ProgrammerSignals

__all__ = ["Input", "DecodedCommands", "PendantCommands", "decoded_sigma", "pendant_sigma"]

Input = Literal["semg", "keypad"]
"""A session's input: ``semg`` (the bracelets and the decoders) or ``keypad`` (the teach pendant)."""


class DecodedCommands:
    """State 1's commands from the discrete decoder: a gesture other than rest, decoded for ``dwell`` after a rest of
    ``dwell``, is one command (left, right or confirm)."""

    def __init__(self, signals: ProgrammerSignals, decoder: DiscreteDecoder, dwell: float, now: float) -> None:
        self._signals, self._decoder, self._dwell = signals, decoder, dwell
        self._held, self._since, self._armed = "rest", now, False  # a command needs a rest before it
        self.seen = "rest"
        """The gesture decoded at the last call."""

    def __call__(self, now: float, ready: bool) -> str | None:
        gesture = self.seen = str(self._decoder.classify(self._signals.rms))
        if gesture != self._held:
            self._held, self._since = gesture, now
        if self._held == "rest" and now - self._since >= self._dwell:
            self._armed = True
        if self._armed and self._held != "rest" and now - self._since >= self._dwell and ready:
            self._armed = False
            return DISCRETE_COMMANDS[self._held]
        return None


class PendantCommands:
    """Commands from the teach pendant: a key that went down since the last tick is one command, taken when the state
    is ready for it (a key pressed while the arm still moves is ignored)."""

    def __init__(self, programmer: ProgrammerInterface, keys: tuple[str, ...] = ("left", "right", "confirm")) -> None:
        self._programmer, self._keys = programmer, keys
        self.down = programmer.keys()
        """The keys held at the last call."""

    @property
    def seen(self) -> str:
        """The keys held at the last call, as one word (``left``, ``forward+back``)."""
        return "+".join(sorted(self.down))

    def __call__(self, now: float, ready: bool) -> str | None:
        down = self._programmer.keys()
        pressed, self.down = down - self.down, down
        return next((k for k in self._keys if k in pressed), None) if ready else None


def decoded_sigma(signals: ProgrammerSignals, decoder: ContinuousDecoder, band: float) -> float:
    """State 3's σ from the continuous decoder, 0 within the rest band ±``band`` and rescaled to reach ±1 outside it."""
    return float(deadband(decoder.sigma(signals.rms), -band, band)) / (1 - band)


def pendant_sigma(keys: frozenset[str]) -> float:
    """State 3's σ from the pendant's jog ``keys`` held: +1 while *forward* is held, −1 while *back* is, 0 otherwise."""
    return float(("forward" in keys) - ("back" in keys))
