"""A whole human-in-the-loop programming session (thesis ch. 4) in the simulated cell.

A simulated subject, scripted to ask for retraining once in each operative state (``programmer.retrain_in``),
with a shortened training script (the thesis's own timings run in a ``slow`` test),
trains the discrete decoder (State 2), steps to the connector they were asked for and asks for retraining (State 1
→ 2 → 1), trains the continuous decoder (State 4), carries the connector toward its holder and asks again (State 3
→ 4 → 3). The session writes a task spec that ``tactree validate`` accepts and the cell runs on its own."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import tactree
from tactree.backend_factory import create_backend
from tactree.logs.reader import read_log
from tests.conftest import TASK_SPECS


def _pulses(timeline: np.ndarray) -> list[tuple[float, float, float]]:
    """(start, length, intensity) of each stretch the motor ran at one intensity."""
    t, level = timeline[:, 0], np.where(timeline[:, 1] > 0.05, timeline[:, 1], 0.0)
    changes = np.flatnonzero(np.abs(np.diff(level)) > 0.2) + 1
    bounds = np.concatenate([[0], changes, [len(t) - 1]])
    return [(float(t[a]), float(t[b] - t[a]), float(level[a])) for a, b in zip(bounds[:-1], bounds[1:], strict=True) if level[a] > 0]


def _copy_session(folder: Path, spec: str, programmer: str = "") -> Path:
    """The shipped session ``spec`` and its cell in ``folder``, the cell's ``programmer:`` block given the extra
    lines ``programmer`` and each branch one wire (a session does not depend on how many; one each simulates
    faster)."""
    cell = (TASK_SPECS / "cells" / "hitl_connector_bench.yaml").read_text(encoding="utf-8")
    cell = re.sub(r"wires: \d+", "wires: 1", cell).replace("  arm: left\n", f"  arm: left\n{programmer}")
    (folder / "cell.yaml").write_text(cell, encoding="utf-8")
    spec_text = (TASK_SPECS / spec).read_text(encoding="utf-8")
    (folder / spec).write_text(spec_text.replace("cell: cells/hitl_connector_bench.yaml", "cell: cell.yaml"), encoding="utf-8")
    return folder / spec


def _run_session(folder: Path, **overrides: str):
    """A session of subject 0, who asks for retraining once in each operative state: the result, the program, the
    world and the motor's and the other forearm's timeline (run time, intensity, bracing)."""
    path = _copy_session(folder, "hitl_connector_programming.yaml", "  retrain_in: [picking, trajectory]\n")
    program = folder / "programmed.yaml"
    spec = tactree.load(path, overrides={"program": str(program), **overrides})
    world = create_backend("sim", spec, 0, None)
    rows: list[tuple[float, float, float]] = []
    world.add_step_observer(lambda b: rows.append((b.clock.now(), b.programmer.intensity, float(b.programmer.operator.bracing))))
    result = tactree.run(spec, backend=world, seed=0)
    return result, program, world, np.array(rows)


SHORT_CUES = {"preparation": "2s", "recording": "3s"}
"""The default suite's session: the training script with a 2 s preparation and 3 s recordings (the thesis's 8 s and
10 s run in the slow test)."""


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory):
    return _run_session(tmp_path_factory.mktemp("hitl"), **SHORT_CUES)


def _check_cues(timeline: np.ndarray, preparation: float, recording: float) -> None:
    """The training script as §4.3.2 gives it, and each retraining starting 3 s into a co-contraction."""
    pulses = _pulses(timeline)
    lengths = [round(length, 2) for _, length, _ in pulses]
    first = pulses[:7]  # State 2's first gesture: confirmation, announcement, recording
    assert lengths[:3] == pytest.approx([0.15, 0.15, 0.6], abs=0.021)  # two short pulses, one long
    confirmed = first[2][0] + first[2][1]
    assert first[3][0] - confirmed == pytest.approx(preparation, abs=0.021)
    assert lengths[3:6] == pytest.approx([0.15, 0.15, 0.15], abs=0.021)  # three short pulses
    assert first[6][1] == pytest.approx(recording, abs=0.021) and first[6][2] == 0.5  # at intermediate intensity
    # a retraining starts (its confirmation's first pulse) 3 s after γ rose past 50, a little after the subject braced
    braced = np.flatnonzero(np.diff(timeline[:, 2]) > 0) + 1
    assert len(braced) == 2
    for at in timeline[braced, 0]:
        starts = [p[0] for p in pulses if p[0] > at and p[1] < 0.3 and p[2] > 0.9]  # a cue's short pulse, not the feedback
        assert 3.0 <= starts[0] - at <= 3.6


def _check_fsm(result, program: Path, world) -> None:
    assert result.status == "SUCCESS", result.failure
    assert world.programmer.requests == 2
    assert result.metrics["State 2: picking sequence retraining"]["trainings"] == 2  # 1 → 2 → 1
    assert result.metrics["State 4: performing trajectory retraining"]["trainings"] == 2  # 3 → 4 → 3
    text = program.read_text(encoding="utf-8")
    assert "State 1 chose LU10" in text and "simulated subject 0" in text and "discrete 2, continuous 2" in text
    # the taught carry ends where the subject wanted the connector, within their tolerance and the arm's lag
    stop = np.array([float(v) for v in re.search(r"via: \[\[.*\], \[(.*)\]\]", text).group(1).split(",")])
    assert np.linalg.norm(stop - world.programmer.stop_at) < 0.03


def test_the_fsm_goes_from_each_operative_state_to_its_training_and_back(session) -> None:
    result, program, world, timeline = session
    _check_fsm(result, program, world)
    _check_cues(timeline, 2.0, 3.0)


@pytest.mark.slow
def test_a_session_with_the_thesis_s_cue_timings(tmp_path: Path) -> None:
    result, program, world, timeline = _run_session(tmp_path)
    _check_fsm(result, program, world)
    _check_cues(timeline, 8.0, 10.0)


def test_the_written_program_validates_and_runs_on_its_own(session) -> None:
    _, program, _, _ = session
    spec = tactree.load(program)
    assert spec.cell.name == "hitl_connector_bench"
    result = tactree.run(spec, backend="sim", seed=1)
    assert result.status == "SUCCESS", result.failure
    assert result.outcomes["Place LU10 connector"].startswith("LU10 locked")


def test_a_session_on_a_cell_without_a_programmer_fails_naming_the_state(write_spec) -> None:
    spec = tactree.load(write_spec("""
        tactree: 1
        name: no-programmer
        cell: harness_3branch
        tree:
          sequence:
            - {skill: hitl_train, decoder: discrete, name: "State 2"}
    """))
    result = tactree.run(spec, backend="sim", seed=0)
    assert result.status == "FAILURE" and result.failure is not None and result.failure.node == "State 2"
    assert "has no programmer" in result.failure.reason


def test_the_keypad_baseline_programs_the_same_task_without_training(tmp_path: Path) -> None:
    """The baseline interface (§4.4): the subject steps to LU10 with the pendant's right key, confirms it, jogs the
    connector over its holder and confirms; nothing is trained and the bracelets are never read."""
    program = tmp_path / "programmed.yaml"
    spec = tactree.load(_copy_session(tmp_path, "keypad_connector_programming.yaml"), overrides={"program": str(program)})
    world = create_backend("sim", spec, 0, None)
    result = tactree.run(spec, backend=world, seed=0, log=tmp_path / "run.mcap")
    assert result.status == "SUCCESS", result.failure
    assert world.programmer.pendant and not world.programmer._pending["control"]
    # the run log carries the session's state each tick: State 1 showing options 0 → 2, then State 3 jogging
    record = read_log(tmp_path / "run.mcap")
    _, states = record.series("/programmer/session.state")
    _, selection = record.series("/programmer/session.selection")
    _, sigma = record.series("/programmer/session.sigma")
    assert states[0] == 1 and states[-1] == 3 and sorted(set(states)) == [1, 3]
    assert sorted(set(selection)) == [0, 1, 2] and np.nanmax(sigma) == 1.0  # the jog key held: full speed forward
    assert result.metrics["State 1: picking sequence (pendant)"]["commands"] == 2 + 1  # MO6 → LU11 → LU10, confirm
    text = program.read_text(encoding="utf-8")
    assert "State 1 chose LU10" in text and "discrete 0, continuous 0" in text
    stop = np.array([float(v) for v in re.search(r"via: \[\[.*\], \[(.*)\]\]", text).group(1).split(",")])
    assert np.linalg.norm(stop - world.programmer.stop_at) < 0.03
    assert tactree.load(program).cell.name == "hitl_connector_bench"


def test_the_pendant_reads_keys_on_their_edge_and_only_when_ready() -> None:
    from tactree.skills.programming_input import PendantCommands, pendant_sigma

    class Pendant:
        held: frozenset[str] = frozenset()

        def keys(self) -> frozenset[str]:
            return self.held

    pendant = Pendant()
    given = PendantCommands(pendant)  # type: ignore[arg-type]
    pendant.held = frozenset({"right"})
    assert given(0.0, ready=True) == "right"
    assert given(0.1, ready=True) is None  # still held: one press, one command
    pendant.held = frozenset()
    given(0.2, ready=True)
    pendant.held = frozenset({"left"})
    assert given(0.3, ready=False) is None  # pressed while the arm moves: ignored
    given(0.4, ready=True)
    assert given.seen == "left"
    assert pendant_sigma(frozenset({"forward"})) == 1.0
    assert pendant_sigma(frozenset({"back"})) == -1.0



def test_a_backend_that_does_not_serve_the_cell_s_programmer_fails_saying_so() -> None:
    spec = tactree.load(TASK_SPECS / "keypad_connector_programming.yaml")
    result = tactree.run(spec, backend="dryrun", seed=0)
    assert result.status == "FAILURE" and result.failure is not None and result.failure.node == "State 1: picking sequence (pendant)"
    assert "dryrun backend does not serve the programmer" in result.failure.reason
