"""``grasp_hmm_gain`` in trees on the simulated hands with the simulated operator (thesis ch. 5): the shipped specs
run to SUCCESS on both hands, the constant-gain baseline runs the same tree, a stalled sEMG stream holds the hand
and is reported, and a grip past ``max_force`` fails the node with the value."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tactree
from tactree.sim.hand_backend import HandBackend
from tactree.trees.watch import Frame
from tests.conftest import TASK_SPECS

CELLS = TASK_SPECS / "cells"


def one_grasp(write_spec, device: str, **params: object) -> Path:
    """A spec of one grasp on a shipped hand cell, its cell copied next to it with the phase models' paths made absolute."""
    cell = (CELLS / f"{device}_fixed_object.yaml").read_text().replace("../models/", f"{TASK_SPECS / 'models'}/")
    write_spec(cell, "cells/hand.yaml")
    lines = ["tactree: 1", "name: one-grasp", "cell: cells/hand.yaml", "tree:", "  sequence:", "    - skill: grasp_hmm_gain",
             "      name: Grasp", *(f"      {k}: {v}" for k, v in params.items())]
    return write_spec("\n".join(lines) + "\n")


@pytest.mark.parametrize("spec", ["hitl_ar10_fixed_object.yaml", "hitl_gripper_fixed_object.yaml"])
def test_the_shipped_fixed_object_specs_reach_all_three_levels(spec: str) -> None:
    result = tactree.run(TASK_SPECS / spec, rate=100.0, max_time=180.0)
    assert result.status == "SUCCESS", result.failure
    assert result.sim_time < 180.0


def test_the_constant_gain_baseline_runs_in_the_same_tree(write_spec) -> None:
    spec = one_grasp(write_spec, "ar10", controller="constant_gain", target=1.5, timeout="40s")
    result = tactree.run(spec, rate=100.0)
    assert result.status in ("SUCCESS", "FAILURE")
    if result.status == "FAILURE":
        assert "timeout" in str(result.failure)


def test_a_stalled_semg_stream_holds_the_hand_and_is_reported(write_spec) -> None:
    spec = one_grasp(write_spec, "ar10", target=1.5, timeout="60s")
    cell = spec.parent / "cells" / "hand.yaml"
    cell.write_text(cell.read_text().replace("  subject: 0\n", "  subject: 0\n  emg_dropouts: [[1.0, 2.0]]\n"))
    loaded = tactree.load(spec)
    backend = HandBackend(loaded.cell, seed=0)
    setpoints: list[tuple[float, np.ndarray]] = []
    feedback: list[str] = []

    class Probe:
        """Records the hand's set-points every tick."""

        def start(self, tree: object) -> None: ...

        def frame(self, frame: Frame) -> None:
            setpoints.append((backend.clock.now(), backend.hands["hand"].rig.setpoint.copy()))
            feedback.extend(str(row[2]) for row in frame.changes.status)

        def finish(self, result: object) -> None: ...

    result = tactree.run(loaded, backend=backend, rate=100.0, observers=[Probe()])
    assert result.status == "SUCCESS", result.failure
    # the decoder declares the stream out 0.1 s after the last sample: from then to the window's end the hand holds
    out = [s for t, s in setpoints if 1.15 <= t < 2.0]
    assert len(out) > 50 and np.allclose(out[0], out[-1])
    moving = [s for t, s in setpoints if 0.2 <= t < 1.0]
    assert not np.allclose(moving[0], moving[-1])  # it was closing before
    assert any(text.startswith("held 1.5 ± 0.1 for 5 s") and "sEMG out 1×" in text for text in feedback), feedback[-3:]


def test_a_grip_past_max_force_fails_with_the_value(write_spec) -> None:
    spec = one_grasp(write_spec, "ar10", controller="constant_gain", target=2.0, max_force=1.0, timeout="40s")
    result = tactree.run(spec, rate=100.0)
    assert result.status == "FAILURE"
    assert "over max_force 1" in str(result.failure)


def test_a_state_count_the_cell_has_no_models_for_fails_clearly(write_spec) -> None:
    spec = one_grasp(write_spec, "gripper", target=1.0, timeout="10s")
    text = spec.parent.joinpath("cells/hand.yaml").read_text()
    spec.parent.joinpath("cells/hand.yaml").write_text(text.split("    - states: 3")[0])  # only the 2-state models left
    result = tactree.run(spec, rate=100.0)
    assert result.status == "FAILURE" and "no 3-state phase models (it has [2])" in str(result.failure)
