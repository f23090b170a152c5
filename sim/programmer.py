"""The simulated operator of a programming session (thesis ch. 4) behind the backend's ``programmer``: a drawn subject
(:mod:`tactree.sim.programming_operator`) who was asked to program one branch (the cell's ``programmer.goal``),
feels the vibrotactile motor, watches the arm, and answers with both bracelets' sEMG. A model, and a simple one:

* **What they feel.** The motor's pulses at full intensity, classified by length: short (under 0.3 s) and long;
  and the recording's half-intensity vibration (over 2 s); the tactile feedback of State 3 is not a cue to them.
  Two short pulses and a long one are a training state's confirmation; three short pulses announce a recording:
  they perform the next gesture of the training's order (State 2: flexion, extension, adduction; State 4: rest,
  open, close) until the recording's vibration stops. A lone long pulse ends an operative state.
* **What they see.** The arm's tool position. In State 1 the arm hovers over the selected option: they compare it
  with the branch they were asked for and command *left* (wrist flexion) or *right* (extension) toward it, or
  *confirm* (adduction) over it, holding each gesture about a second and resting between. In State 3 the arm
  moves along a line toward the holder: they command *close* (forward) or *open* (backward), softer as the
  gripper nears where they want it (over the holder, at the height they judge right), and rest there.
* **When they ask for retraining.** When the robot answers two commands in a row wrongly (it moved the wrong way,
  or not at all within 3 s), or in State 3 moves against them for 2 s, they co-contract the other forearm for 4 s.
* **The teach pendant** (the baseline interface, §4.4): once the session reads the pendant's keys, the subject uses
  it instead of the bracelets, with the same intent, reaction time and pacing. A command is a keystroke: the key
  goes down a reaction time after they decide and comes up a reaction time after it has been down ``_KEY_PRESS``
  (the Keystroke-Level Model's K, Card, Moran and Newell 1980), as a gesture's hold ends; in State 3 they hold
  *forward* or *back* to jog and let go a braking distance early, and press *confirm* once the connector stands
  where they want it. The pendant needs no training, so the subject waits for no training state.
* **Non-stationarity.** ``programmer.don_again`` and ``programmer.drop_channel`` in the cell file schedule an
  electrode shift or a lifted electrode at given run times; accidental co-contractions come as the subject has them.
  ``programmer.retrain_in`` makes the subject ask for retraining once in the named operative states, as each
  begins and before any command there, whatever the decoders do (a scripted request: for tests, demonstrations,
  and a subject who knows the bracelet moved).

The subject reads the arm's position from the simulated world as a person would see it, and nothing else.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tactree.backend import PENDANT_KEYS
from tactree.cell import Cell, ProgrammerSetup
from tactree.perception.gesture_decoder import CONTINUOUS_GESTURES, DISCRETE_GESTURES
from tactree.perception.training_cues import INTERMEDIATE
from tactree.sim.programming_operator import ProgrammingOperator, draw_programming_subjects

__all__ = ["SimProgrammer", "STOP_HEIGHT"]

STOP_HEIGHT = 0.06
"""Where the simulated operators want the carried connector in State 3: this high over its holder [m], each within
``_STOP_ERROR`` of it (their judgement)."""
_STOP_ERROR = 0.006
_SCRIPTED_REQUEST = 0.5
"""When a subject told to (``programmer.retrain_in``) asks for retraining: this long into the operative state, before
their first command there [s]."""
_STOP_TOLERANCE = 0.01
"""How near where they want it a subject lets the carried connector stop [m]."""
_CARRY_PERIOD = 0.3
"""How often a subject re-judges the carry in State 3 [s]."""
_ENVELOPE_LAG = 0.2
"""What a subject allows for the decoder's lag behind their muscles [s] (the RMS window)."""
_HOLD = (0.8, 1.4)
"""How long a subject holds a discrete command [s] (drawn per subject)."""
_RETRAIN_HOLD = 4.0
"""How long they co-contract to ask for retraining [s] (over the guard's 3 s)."""
_NO_ANSWER = 3.0
"""How long they wait for the robot to answer a command [s]."""
_PULSE_SPLIT = 0.3
"""A pulse shorter than this [s] is short."""
_RECORDING = 2.0
"""A vibration longer than this [s] is a recording's."""
_CHAIN = 0.4
"""Pulses closer than this [s] belong to one pattern."""
_CUE_INTENSITY = 0.9
"""A cue's pulses run at full intensity; anything under this is not one."""
_KEY_PRESS = 0.28
"""How long a subject means to hold a pendant key for one command [s]: the Keystroke-Level Model's K for an average
typist."""
_KEYS = {"flexion": "left", "extension": "right", "adduction": "confirm", "close": "forward", "open": "back"}
"""The pendant key that stands for each command gesture."""


@dataclass
class _Pulse:
    start: float
    end: float
    intensity: float


def _kind(p: _Pulse) -> str:
    """``short`` or ``long`` (a cue's pulse, at full intensity), ``rec`` (a recording's long vibration), or ``felt``."""
    length = p.end - p.start
    if p.intensity >= _CUE_INTENSITY:
        return "short" if length < _PULSE_SPLIT else ("long" if length <= _RECORDING else "felt")
    return "rec" if length > _RECORDING and abs(p.intensity - INTERMEDIATE) < 0.1 else "felt"


class SimProgrammer:
    """The backend's ``programmer`` in simulation; :meth:`update` advances the subject with the physics."""

    def __init__(self, cell: Cell, setup: ProgrammerSetup, seed: int, tool_position: Callable[[], np.ndarray]) -> None:
        subjects = draw_programming_subjects(setup.subjects, setup.subjects_seed)
        self.subject = subjects[setup.subject_for(seed)]
        self.operator = ProgrammingOperator(self.subject, np.random.default_rng([seed, 21]))
        self._rng = np.random.default_rng([seed, 22])
        self._tool = tool_position
        self.options = cell.warehouse_order()
        self.goal = self.options.index(setup.goal)
        holder = np.array(cell.holder_for(setup.goal).pose.xyz)
        self.stop_at = holder + np.array([0.0, 0.0, STOP_HEIGHT]) + self._rng.normal(0.0, _STOP_ERROR, 3)
        """Where this subject wants the connector at the end of State 3 [m]."""
        self._warehouse = np.array([cell.branches[b].warehouse.xyz for b in self.options])
        self._hold = float(self._rng.uniform(*_HOLD))
        self._events = sorted([(t, "don_again", 0) for t in setup.don_again] + [(t, "drop", c) for t, c in setup.drop_channel])
        self._donning = setup.don_again_rotation
        self._retrain_in = set(setup.retrain_in)
        self._operative_since: float | None = None
        self._trained = False  # each phase opens with its training state: they wait for it to end
        self._pending: dict[str, list[np.ndarray]] = {"control": [], "other": []}
        self._t = 0.0
        self._start: float | None = None
        self.intensity = 0.0
        self._pulses: list[_Pulse] = []
        self._on: _Pulse | None = None
        self.phase = "picking"
        """What the subject is programming: ``picking``, ``trajectory`` or ``done``."""
        self.training: tuple[str, ...] | None = None
        """The gestures of the training state they are in (``None``: an operative state)."""
        self._recorded = 0
        self._next_decision = 0.0
        self._waiting: tuple[str, float, np.ndarray] | None = None
        self._wrong = 0
        self._retrain_until = -np.inf
        self._against_since: float | None = None
        self._last_tool: np.ndarray | None = None
        self._released = False
        self._carry_from: np.ndarray | None = None
        self._along_before: float | None = None
        self.requests = 0
        """How many times the subject asked for retraining."""
        self.pendant = False
        """Whether the subject uses the teach pendant (the session has read its keys)."""
        self._keys: list[tuple[float, str | None]] = [(-np.inf, None)]
        self._now = 0.0

    # -- the ProgrammerInterface ----------------------------------------------------
    def emg(self, bracelet: str) -> np.ndarray:
        if bracelet not in self._pending:
            raise ValueError(f"unknown bracelet `{bracelet}`; choose `control` or `other`")
        out = np.concatenate(self._pending[bracelet]) if self._pending[bracelet] else np.zeros((0, self.operator.channels))
        self._pending[bracelet] = []
        return out

    def calibration(self) -> tuple[np.ndarray, np.ndarray]:
        """The other bracelet's calibration, recorded before the session (it takes no run time)."""
        return ProgrammingOperator(self.subject, np.random.default_rng([int(self._rng.integers(2**31)), 23])).calibrate_other()

    def vibrate(self, intensity: float) -> None:
        self.intensity = float(np.clip(intensity, 0.0, 1.0))

    def stop(self) -> None:
        self.intensity = 0.0

    def keys(self) -> frozenset[str]:
        self.pendant = True
        held = next((key for at, key in reversed(self._keys) if at <= self._now), None)
        return frozenset((held,)) if held is not None else frozenset()

    # -- the world ---------------------------------------------------------------------
    def update(self, t: float) -> None:
        """Advance the subject to physics time ``t`` [s]: feel, look, decide, and add both bracelets' samples."""
        if self._start is None:
            self._start = self._t = t
        dt = t - self._t
        if dt <= 0:
            return
        now = self._now = t - self._start
        while self._events and self._events[0][0] <= now:
            _, what, channel = self._events.pop(0)
            if what == "don_again":
                self.operator.don_again(self._donning)
            else:
                self.operator.drop_channel(channel)
        self._feel(now)
        if now >= self._next_decision:
            self._decide(now)
        control, other = self.operator.emg(dt)
        if not self.pendant:  # on the pendant nobody reads the bracelets
            self._pending["control"].append(control)
            self._pending["other"].append(other)
        self._t = t

    def _feel(self, now: float) -> None:
        """Follow the motor: a stretch at one intensity is one pulse (a cue's pulses run at full intensity, a
        recording's at half; the tactile feedback of an operative state varies and is not a cue)."""
        level = self.intensity if self.intensity > 0.05 else 0.0
        if self._on is not None and abs(level - self._on.intensity) > 0.2:
            self._on.end = now
            self._pulses.append(self._on)
            self._on = None
            self._felt(now)
        if level > 0 and self._on is None:
            self._on = _Pulse(now, now, level)
        if self._pulses and now - self._pulses[-1].end > 5.0:
            self._pulses.clear()

    def _felt(self, now: float) -> None:
        """A pulse just ended: read the pattern the last pulses make."""
        chain = [self._pulses[-1]]
        for p in reversed(self._pulses[:-1]):
            if chain[0].start - p.end > _CHAIN:
                break
            chain.insert(0, p)
        kinds = [_kind(p) for p in chain]
        if kinds[-3:] == ["short", "short", "long"]:  # a training state's confirmation
            if self.training is None:
                self.training = DISCRETE_GESTURES[1:] if self.phase == "picking" else CONTINUOUS_GESTURES
                self._recorded = 0
                self._retrain_until = -np.inf
                self.operator.co_contract(False)
            self.operator.perform("rest")
        elif kinds[-3:] == ["short", "short", "short"] and self.training is not None:  # the recording starts
            self.operator.perform(self.training[min(self._recorded, len(self.training) - 1)])
        elif kinds[-1] == "rec" and self.training is not None:  # the recording ended
            self.operator.perform("rest")
            self._recorded += 1
            if self._recorded >= len(self.training):
                self.training = None
                self._trained = True
                self._wrong, self._waiting, self._carry_from = 0, None, None
                self._next_decision = now + 1.0
        elif kinds == ["long"] and self.training is None:  # an operative state is over
            self.phase = {"picking": "trajectory", "trajectory": "done"}.get(self.phase, "done")
            self._trained = False
            self._waiting, self._carry_from = None, None
            self.operator.perform("rest")

    def _decide(self, now: float) -> None:
        tool = np.asarray(self._tool(), dtype=float)
        moving = self._last_tool is not None and float(np.linalg.norm(tool - self._last_tool)) > 0.001
        self._last_tool = tool
        self._next_decision = now + 0.1
        if now >= self._retrain_until > -np.inf:
            self.operator.co_contract(False)
            self._retrain_until = -np.inf
        if not (self._trained or self.pendant) or self.training is not None or now < self._retrain_until or self.phase == "done":
            self._operative_since = None
            return
        self._operative_since = now if self._operative_since is None else self._operative_since
        if self.phase in self._retrain_in:  # told to ask for retraining here, they ask before any command
            if now - self._operative_since >= _SCRIPTED_REQUEST:
                self._retrain_in.discard(self.phase)
                self._ask_retraining(now)
            return
        if self.phase == "picking":
            self._pick(now, tool, moving)
        else:
            self._carry(now, tool)

    def _ask_retraining(self, now: float) -> None:
        """Co-contract the other forearm for a while: the decoder has gone wrong."""
        self.operator.perform("rest")
        self.operator.co_contract(True)
        self._retrain_until = now + _RETRAIN_HOLD
        self._wrong, self._waiting, self._carry_from, self._against_since = 0, None, None, None
        self.requests += 1

    def _over(self, tool: np.ndarray) -> int:
        """The option the tool hovers over."""
        return int(np.argmin(np.linalg.norm(self._warehouse[:, :2] - tool[:2], axis=1)))

    def _pick(self, now: float, tool: np.ndarray, moving: bool) -> None:
        """State 1: step toward the goal, confirm over it, and judge each answer of the robot."""
        over = self._over(tool)
        if self._waiting is not None:
            gesture, since, before = self._waiting
            hold = _KEY_PRESS if self.pendant else self._hold
            if not self._released and now >= since + hold:
                self._command("rest", now)
                self._released = True
            if now < since + hold or moving:
                return
            wanted = {"flexion": -1, "extension": +1, "adduction": 0}[gesture]
            answered = over - before
            if gesture != "adduction" and answered == wanted:
                self._wrong = 0
            elif answered != 0 or now > since + self._hold + _NO_ANSWER:
                self._wrong += 1
            else:
                return  # not answered yet
            self._waiting = None
            self._next_decision = now + 1.0  # rest a moment before the next command
            if self._wrong >= 2:
                self._ask_retraining(now)
            return
        if moving:
            return
        gesture = "adduction" if over == self.goal else ("extension" if over < self.goal else "flexion")
        self._command(gesture, now)
        self._waiting, self._released = (gesture, now + self.subject.delay, over), False

    def _carry(self, now: float, tool: np.ndarray) -> None:
        """State 3: drive the connector along the line to where they want it, softer near it, and rest there."""
        if self._carry_from is None:
            self._carry_from = tool
            self._along_before = None
        direction = self.stop_at - self._carry_from
        direction = direction / max(float(np.linalg.norm(direction)), 1e-9)
        along = float((self.stop_at - tool) @ direction)  # > 0: the connector has yet to come forward
        # they stop commanding a braking distance early: what the arm covers in their reaction time and the envelope's lag
        closing = 0.0 if self._along_before is None else (self._along_before - along) / _CARRY_PERIOD * np.sign(along)
        early = _STOP_TOLERANCE + max(closing, 0.0) * (self.subject.delay + _ENVELOPE_LAG)
        want = "close" if along > early else ("open" if along < -early else "rest")
        if self._along_before is not None and want != "rest" and (self._along_before - along) * np.sign(along) < -0.0005:
            self._against_since = now if self._against_since is None else self._against_since
            if now - self._against_since > 2.0:
                self._ask_retraining(now)
                return
        else:
            self._against_since = None
        if self.pendant and want == "rest" and self._along_before is not None and abs(self._along_before - along) < 5e-4:
            self._command("adduction", now)  # it stands where they want it: confirm, and let go
            self._command("rest", now + _KEY_PRESS)
            self._next_decision = now + _NO_ANSWER
            return
        self._along_before = along
        if want != self._gesture():
            self._command(want, now, effort=min(1.0, max(0.4, abs(along) / 0.1)))
        self._next_decision = now + _CARRY_PERIOD

    def _gesture(self) -> str:
        """The command the subject gives now: the gesture they perform, or the gesture the pendant key held stands for."""
        if not self.pendant:
            return self.operator.gesture
        key = self._keys[-1][1]
        return next((g for g, k in _KEYS.items() if k == key), "rest")

    def _command(self, gesture: str, now: float, effort: float | None = None) -> None:
        """Give ``gesture``'s command: perform it, or on the pendant hold its key from a reaction time on (``rest``:
        let go)."""
        if not self.pendant:
            self.operator.perform(gesture, effort=1.0 if effort is None else effort)
            return
        key = _KEYS.get(gesture)
        assert key is None or key in PENDANT_KEYS
        self._keys.append((max(now + self.subject.delay, self._keys[-1][0]), key))
        self._keys = self._keys[-8:]
