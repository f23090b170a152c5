"""``tactree teach`` (thesis §6.3.5): demonstrations by the simulated teacher place the block, the pipeline writes a
model, a cell and a spec that load and run, and a cell without the Panda is refused with where and why."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.cell import load_cell
from tactree.diagnostics import Diagnostics
from tactree.errors import SpecError
from tactree.experiments.demonstration import record_demonstration
from tactree.experiments.teaching import teach, write_lesson
from tactree.sim.operator import draw_subjects
from tests.conftest import TASK_SPECS
from tests.tactree.test_cli import tactree as tactree_cli


def cell(name: str):
    diags = Diagnostics()
    loaded = load_cell(TASK_SPECS / "cells" / name, diags)
    diags.raise_if_any()
    return loaded


def test_a_demonstration_records_the_samples_of_eq_6_13() -> None:
    models = [TASK_SPECS / "models" / f"gripper_3_{f}.json" for f in ("left", "right")]
    demo = record_demonstration(draw_subjects()[0], models, seed=0)
    assert demo.ok, demo.reason
    assert demo.samples.shape[1] == 8 and demo.block_error < 0.01
    assert demo.grip_held == pytest.approx(1.5, abs=0.2), "the operator carried it at the band they were given"
    phases = list(dict.fromkeys(demo.phases))
    assert phases == ["approach", "descend", "grasp", "lift", "transport", "lower", "release", "retreat", "rest"]
    closing = np.array(demo.phases) == "grasp"
    assert demo.samples[closing, 6].max() > 0 and demo.samples[closing, 7].max() > 1.0, "the gripper closed on the block"


def test_teach_writes_a_model_cell_and_spec_that_run(tmp_path) -> None:
    panda = cell("panda_block.yaml")
    lesson = teach(panda, 3, 12)
    model, cell_file, spec = write_lesson(lesson, panda, tmp_path)
    assert model.exists() and cell_file.exists()
    backend_result = tactree.run(spec)
    assert backend_result.status == "SUCCESS", backend_result.failure
    assert lesson.model.notes["demonstrations"] == sum(d.ok for d in lesson.demonstrations) >= 2
    assert np.array(lesson.model.notes["state_ends"]).shape == (12, 2)


def test_teaching_needs_the_panda() -> None:
    with pytest.raises(SpecError, match="hand.mount"):
        teach(cell("gripper_fixed_object.yaml"), 2, 6)


def test_the_cli_refuses_a_cell_without_the_panda_with_exit_2(tmp_path) -> None:
    done = tactree_cli("teach", str(TASK_SPECS / "cells" / "gripper_fixed_object.yaml"), "-o", str(tmp_path / "out"))
    assert done.returncode == 2
    assert "gripper_fixed_object.yaml:1:1: error: hand.mount" in done.stderr and "Traceback" not in done.stderr
