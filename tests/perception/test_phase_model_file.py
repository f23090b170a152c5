"""Phase-model files: a round trip, and files that do not fit refused at load time as ``file:line:col: error: …``."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from tactree.errors import SpecError
from tactree.perception.phase_hmm import PhaseModel, sequential_topology
from tactree.perception.phase_model_file import FORMAT, PhaseModelFile, load_phase_model, save_phase_model

MODEL = PhaseModel(
    startprob=[1.0, 0.0, 0.0],
    transmat=np.where(sequential_topology(3), [[0.9, 0.1, 0], [0.05, 0.9, 0.05], [0, 0.1, 0.9]], 0.0),
    means=[[0.0, 0.0, 0.0], [0.2, 0.4, 2.0], [0.5, 1.0, 5.0]],
    covars=np.stack([np.eye(3) * v for v in (0.01, 0.3, 0.5)]),
)


@pytest.fixture
def saved(tmp_path: Path) -> Path:
    path = tmp_path / "thumb.json"
    save_phase_model(path, PhaseModelFile(MODEL, "ar10", "thumb", ["fx", "fy", "fz"], {"score": 9.5}))
    return path


def edited(path: Path, **changes: object) -> Path:
    data = json.loads(path.read_text())
    data.update(changes)
    path.write_text(json.dumps(data, indent=1))
    return path


def message(exc: pytest.ExceptionInfo[SpecError]) -> str:
    return str(exc.value)


def test_a_saved_model_loads_back_the_same(saved: Path) -> None:
    entry = load_phase_model(saved, features=3, gains=3)
    np.testing.assert_array_equal(entry.model.transmat, MODEL.transmat)
    np.testing.assert_array_equal(entry.model.covars, MODEL.covars)
    assert (entry.device, entry.finger, entry.observation, entry.notes) == ("ar10", "thumb", ["fx", "fy", "fz"], {"score": 9.5})


def test_a_model_for_another_sensor_is_refused_at_its_means(saved: Path) -> None:
    with pytest.raises(SpecError) as exc:
        load_phase_model(saved, features=25)
    line = next(i for i, text in enumerate(saved.read_text().splitlines(), 1) if '"means"' in text)
    assert re.fullmatch(rf"{re.escape(str(saved))}:{line}:2: error: means: the model observes 3 features, but the sensor gives 25",
                        message(exc))


def test_a_state_count_that_differs_from_the_gains_is_refused(saved: Path) -> None:
    with pytest.raises(SpecError, match="transmat: the model has 3 states, but 4 gains are given"):
        load_phase_model(saved, gains=4)


def test_non_stochastic_and_misshapen_matrices_are_refused(saved: Path) -> None:
    bad = MODEL.transmat.copy()
    bad[2] = [0.0, 0.5, 0.6]
    with pytest.raises(SpecError, match=r"transmat: transmat rows \[2\] are not probability vectors"):
        load_phase_model(edited(saved, transmat=bad.tolist()))
    with pytest.raises(SpecError, match="covars: covars must be 3×3×3"):
        load_phase_model(edited(saved, transmat=MODEL.transmat.tolist(), covars=[[[1.0]]] * 3))
    with pytest.raises(SpecError, match="regular shape"):
        load_phase_model(edited(saved, means=[[0.0], [1.0, 2.0]]))


def test_files_that_are_no_phase_model_are_refused(tmp_path: Path, saved: Path) -> None:
    with pytest.raises(SpecError, match=r"missing\.json:1:1: error: no such file"):
        load_phase_model(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{\n "format": "x",\n')
    with pytest.raises(SpecError, match=r"broken\.json:3:1: error: not JSON"):
        load_phase_model(broken)
    with pytest.raises(SpecError, match=f"format: not a phase-model file \\(format must be '{re.escape(FORMAT)}'\\)"):
        load_phase_model(edited(saved, format="tactree.campaign"))
    data = json.loads(saved.read_text())
    data["format"] = FORMAT
    del data["covars"]
    saved.write_text(json.dumps(data))
    with pytest.raises(SpecError, match="covars: missing"):
        load_phase_model(saved)
