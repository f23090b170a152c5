"""The states of a human-in-the-loop programming session (thesis §4.2.5, §4.3.2), as skills a tree sequences:

* ``hitl_train`` — States 2 and 4: play the training script (:mod:`~tactree.perception.training_cues`) on the
  vibration motor, record the control bracelet in each recording window, and update the discrete or the
  continuous decoder incrementally (§4.2.4).
* ``hitl_pick_sequence`` — State 1: the arm hovers over one picking option (the cell's branches in warehouse order);
  the discrete decoder's *left* and *right* step through them, *confirm* chooses one. A command is a gesture other
  than rest decoded for ``dwell`` after rest; each is acknowledged with a short pulse, the choice with a long one.
* ``hitl_perform_trajectory`` — State 3: the arm carries the chosen connector along the line from where it is to
  just over its holder; σ of the continuous decoder moves it forward (close) or backward (open), a rest stops it,
  and a rest of ``settle`` after it moved ends the state there. The vibration follows the gripper's tactile
  signal (its largest taxel over its full scale).
* ``write_program`` — the session's result as a task spec (:mod:`~tactree.skills.program_writer`).

With ``input: keypad`` States 1 and 3 take their commands from a teach pendant instead (the baseline interface,
:mod:`~tactree.skills.programming_input`): its keys step and choose, its jog keys carry the connector at ``speed``,
and *confirm* ends State 3; no decoder is trained.

The session (decoders, choice, taught path) lives in the run's memory
(:class:`~tactree.skills.programming_session.ProgrammingSession`), so an operative state the co-contraction guard
interrupts resumes where it was after its training state.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from tactree.backend import CommandStatus
from tactree.geometry import Pose
from tactree.perception.gesture_decoder import CONTINUOUS_GESTURES, DISCRETE_GESTURES
from tactree.perception.training_cues import (
    LONG_PULSE,
    PREPARATION,
    RECORDING,
    SHORT_PULSE,
    Vibration,
    training_labels,
    training_script,
)
from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import ArmName, SkillParams, set_gripper
from tactree.skills.program_writer import cell_reference, program_text
from tactree.skills.programming_input import DecodedCommands, Input, PendantCommands, decoded_sigma, pendant_sigma
from tactree.skills.programming_session import ProgrammerSkill, session_of
from tactree.units import Duration, Length, Velocity

__all__ = ["HitlTrain", "HitlPickSequence", "HitlPerformTrajectory", "WriteProgram"]

LOOKAHEAD = 5.0
"""How far ahead on the line State 3 aims a motion [s of travel at the commanded speed]; σ re-aims it as it changes."""
END_PULSE_GAP = 0.6
"""Silence [s] before and after the long pulse that ends an operative state, so it is felt apart from the next cues."""
TACTILE_FULL_SCALE = 1.0
"""The taxel voltage [V] the vibration's full intensity stands for in State 3."""


class HitlTrainParams(SkillParams):
    decoder: Literal["discrete", "continuous"] = Field(description="State 2 trains the discrete decoder, State 4 the continuous one")
    preparation: Annotated[Duration, Field(ge=1, le=60, description="from a gesture's confirmation to its recording (§4.2.4: 8 s)")] = PREPARATION
    recording: Annotated[Duration, Field(ge=3, le=60, description="how long each gesture is recorded (§4.2.4: 10 s)")] = RECORDING


@skill("hitl_train", params=HitlTrainParams, summary="States 2 / 4 (§4.2.4): guide the operator through the training script and "
       "update the intent decoder incrementally with the recorded gestures")
class HitlTrain(ProgrammerSkill):
    params: HitlTrainParams

    def fsm_state(self) -> int:
        return 2 if self.params.decoder == "discrete" else 4

    def program(self) -> Program:
        signals = self.signals()
        session = session_of(self)
        discrete = self.params.decoder == "discrete"
        gestures = DISCRETE_GESTURES[1:] if discrete else CONTINUOUS_GESTURES
        start = self.ctx.now()
        vibrations, windows, end = training_script(gestures, start, self.params.preparation, self.params.recording)
        signals.update(start)
        signals.record()
        try:
            yield from self.play(vibrations, end, signals)
            signals.update(self.ctx.now())
        finally:  # halted or not, the bracelet is no longer recorded
            raw = signals.recorded()
        decoder = session.discrete if discrete else session.continuous
        labels = training_labels(windows, start, raw.shape[0], decoder.chain.rate, rest_from_preparation=discrete)
        learnt = decoder.train(raw, labels)
        session.trainings[self.params.decoder] += 1
        self.metrics = {"samples": float(learnt), "trainings": float(session.trainings[self.params.decoder])}
        return f"{self.params.decoder} decoder trained on {', '.join(gestures)} ({learnt} envelopes, training {session.trainings[self.params.decoder]})"


class HitlPickSequenceParams(SkillParams):
    arm: ArmName = "left"
    input: Input = Field("semg", description="`semg`: the discrete decoder's gestures; `keypad`: the teach pendant (the baseline)")
    hover: Annotated[Length, Field(gt=0.02, le=0.3, description="how high over an option's pick the arm shows it")] = 0.08
    dwell: Annotated[Duration, Field(gt=0, le=3, description="how long a gesture must be decoded to count as a command")] = 0.3
    speed: Annotated[Velocity, Field(gt=0, le=0.5)] = 0.15


@skill("hitl_pick_sequence", params=HitlPickSequenceParams, resources={"arm": "{arm}"},
       summary="State 1 (§4.3.2): the operator steps through the picking options with left / right and confirms one")
class HitlPickSequence(ProgrammerSkill):
    params: HitlPickSequenceParams

    def fsm_state(self) -> int:
        return 1

    def program(self) -> Program:
        p = self.params
        signals, session, programmer = self.operative("discrete", p.input)
        arm = self.ctx.backend.arms[p.arm]
        cell = self.ctx.cell

        def show(index: int):  # type: ignore[no-untyped-def]
            at = cell.branches[session.options[index]].warehouse.pose().offset((0.0, 0.0, p.hover))
            return self.send(arm.move_to(Pose(at.p_world, (0.0, 0.0, 0.0)), p.speed))

        moving = show(session.selection)
        given = (PendantCommands(programmer) if signals is None
                 else DecodedCommands(signals, session.discrete, p.dwell, self.ctx.now()))
        pulse_end = -1.0
        while True:
            now = self.ctx.now()
            if signals is not None:
                signals.update(now)
            if moving.done and moving.status is not CommandStatus.SUCCEEDED:
                self.fail(f"the arm could not show option {session.options[session.selection]}: {moving.reason}")
            command = given(now, moving.done)
            self.feel(1.0 if now < pulse_end else 0.0, signals, given.seen)
            if command is not None:
                session.commands.append((now, command))
                pulse_end = now + SHORT_PULSE
                if command == "confirm":
                    session.chosen = session.options[session.selection]
                    break
                step = -1 if command == "left" else 1
                session.selection = int(np.clip(session.selection + step, 0, len(session.options) - 1))
                moving = show(session.selection)
            yield None
        # the choice's long pulse, clear of the command's short one and of the next state's cues
        at = pulse_end + END_PULSE_GAP
        yield from self.play([Vibration(at, LONG_PULSE, 1.0, "chosen")], at + LONG_PULSE + END_PULSE_GAP, signals)
        self.metrics = {"commands": float(len(session.commands))}
        return f"chose {session.chosen} after {len(session.commands)} commands"


class HitlPerformTrajectoryParams(SkillParams):
    arm: ArmName = "left"
    input: Input = Field("semg", description="`semg`: the continuous decoder's σ; `keypad`: the teach pendant's jog keys (the "
                         "baseline), whose *confirm* ends the state")
    speed: Annotated[Velocity, Field(gt=0, le=0.2, description="the arm's speed at |σ| = 1 (the pendant's jog speed)")] = 0.04
    deadband: Annotated[float, Field(ge=0, lt=1, description="|σ| under which the arm stops (the rest condition)")] = 0.25
    settle: Annotated[Duration, Field(gt=0, le=30, description="a rest this long, once the arm has moved 1 cm in this "
                                      "activation of the state, ends it")] = 3.0
    clearance: Annotated[Length, Field(ge=0.005, le=0.2, description="where the line ends over the holder's seat")] = 0.02
    lift: Annotated[Length, Field(gt=0, le=0.3, description="how high the arm lifts the picked connector first")] = 0.1
    speed_pick: Annotated[Velocity, Field(gt=0, le=0.5, description="the pick's own speed")] = 0.1


@skill("hitl_perform_trajectory", params=HitlPerformTrajectoryParams, resources={"arm": "{arm}", "gripper": "{arm}"},
       summary="State 3 (§4.3.2): pick the chosen connector, then σ carries it forward or back along the line to its holder; "
               "a rest ends the taught path there")
class HitlPerformTrajectory(ProgrammerSkill):
    params: HitlPerformTrajectoryParams

    def fsm_state(self) -> int:
        return 3

    def program(self) -> Program:
        p = self.params
        signals, session, programmer = self.operative("continuous", p.input)
        if session.chosen is None:
            self.fail("no connector has been chosen: State 1 (`hitl_pick_sequence`) comes first")
        cell, backend = self.ctx.cell, self.ctx.backend
        arm, gripper = backend.arms[p.arm], backend.grippers[p.arm]
        branch, conn = cell.branches[session.chosen], cell.connector(session.chosen)
        grasp = branch.warehouse.pose().offset((0.0, 0.0, conn.grasp_height))
        lifted = Pose(grasp.offset((0.0, 0.0, p.lift)).p_world, (0.0, 0.0, 0.0))
        if not session.grasped:  # the pick, once: a State 3 a training interrupted resumes with the connector in hand
            yield from set_gripper(gripper, conn.width + 0.01)
            yield arm.move_to(lifted, p.speed_pick)
            yield arm.move_to(Pose(grasp.p_world, (0.0, 0.0, 0.0)), p.speed_pick / 2)
            yield from set_gripper(gripper, 0.0)
            session.grasped = True
        if not session.path:
            yield arm.move_to(lifted, p.speed_pick)
            session.path.append(tuple(float(v) for v in arm.pose().p_world))  # type: ignore[arg-type]
        start = np.array(session.path[0])
        end = np.array(cell.holder_for(session.chosen).pose.xyz) + np.array([0.0, 0.0, conn.grasp_height + p.clearance])
        length = float(np.linalg.norm(end - start))
        u = (end - start) / length

        def line(at: float) -> np.ndarray:
            return start + u * float(np.clip(at, 0.0, length))

        confirmed = PendantCommands(programmer, ("confirm",)) if signals is None else None
        moved, rest_since, command, commanded = False, self.ctx.now(), None, 0.0
        resumed_at = float((np.asarray(arm.pose().p_world) - start) @ u)  # where this activation of the state begins
        while True:
            now = self.ctx.now()
            if signals is not None:
                signals.update(now)
                sigma = decoded_sigma(signals, session.continuous, p.deadband)
            else:
                assert confirmed is not None
                if confirmed(now, True):
                    break
                sigma = pendant_sigma(confirmed.down)
            self.feel(min(1.0, float(np.max(gripper.tactile())) / TACTILE_FULL_SCALE), signals, sigma=sigma)
            s = float((np.asarray(arm.pose().p_world) - start) @ u)
            want = p.speed * sigma
            if (want > 0 and s >= length - 1e-3) or (want < 0 and s <= 1e-3):
                want = 0.0  # the line's end
            if want == 0.0:
                if commanded != 0.0:  # hold on the line where the connector is
                    command = self.send(arm.move_to(Pose(tuple(line(s)), (0.0, 0.0, 0.0)), p.speed))  # type: ignore[arg-type]
                    commanded = 0.0
                if signals is not None and moved and now - rest_since >= p.settle:
                    break
            else:
                rest_since = now
                aimed = command is not None and not command.done
                if not aimed or commanded == 0.0 or abs(want - commanded) > 0.3 * abs(commanded) or np.sign(want) != np.sign(commanded):
                    goal = line(s + np.sign(want) * max(abs(want) * LOOKAHEAD, 0.01))
                    command = self.send(arm.move_to(Pose(tuple(goal), (0.0, 0.0, 0.0)), abs(want)))  # type: ignore[arg-type]
                    commanded = want
                moved = moved or abs(s - resumed_at) > 0.01
            if command is not None and command.done and command.status is not CommandStatus.SUCCEEDED:
                self.fail(f"the arm stopped on the taught line: {command.reason}")
            yield None
        stop = tuple(float(v) for v in arm.pose().p_world)
        session.path = [session.path[0], stop]  # type: ignore[list-item]
        at = self.ctx.now() + END_PULSE_GAP
        yield from self.play([Vibration(at, LONG_PULSE, 1.0, "taught")], at + LONG_PULSE + END_PULSE_GAP, signals)
        self.metrics = {"travel": float(np.linalg.norm(np.array(stop) - start))}
        return f"taught the carry of {session.chosen} to {tuple(round(v, 3) for v in stop)}"


class WriteProgramParams(SkillParams):
    to: str = Field(description="the task spec to write (a path; relative paths are from the working directory)")
    session: str = Field("hitl-connector-programming", description="the session's name, for the program's comments")


@skill("write_program", params=WriteProgramParams, summary="write the session's result as a task spec that `tactree run` "
       "executes on its own: pick the chosen connector, carry it along the taught path, insert it")
class WriteProgram(SkillBehaviour):
    params: WriteProgramParams

    def program(self) -> Program:
        session = session_of(self)
        if session.chosen is None or len(session.path) < 2:
            self.fail("nothing to write: the session has not chosen a connector and taught its carry")
        target = Path(self.params.to)
        subject = getattr(self.ctx.backend.programmer, "subject", None)
        operator = f"simulated subject {subject.index}" if subject is not None else "the cell's operator"
        text = program_text(connector=session.chosen, path=session.path, cell_ref=cell_reference(self.ctx.cell, target),
                            session=self.params.session, operator=operator, took=self.ctx.now() - session.started,
                            commands=len(session.commands), trainings=session.trainings)
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text, encoding="utf-8")
        except OSError as exc:
            self.fail(f"cannot write the program {target}: {exc.strerror}")
        self.metrics = {"programming_time": self.ctx.now() - session.started}
        return f"wrote {target}"
        yield  # a program is a generator
