"""``grasp_hmm_gain`` in trees on the simulated hands with the simulated operator (thesis ch. 5): the shipped specs
run to SUCCESS on both hands, the constant-gain baseline runs the same tree, a stalled sEMG stream holds the hand
and is reported, and a grip past ``max_force`` fails the node with the value."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import tactree
from tactree.logs.run_watch import Frame
from tactree.sim.hand_backend import HandBackend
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
    cell.write_text(re.sub(r"  subject: .*\n", "  subject: 0\n  emg_dropouts: [[1.0, 2.0]]\n", cell.read_text()))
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
    assert result.status == "FAILURE" and "no 3-state phase models on tactile (it has 2 on tactile)" in str(result.failure)


def test_the_ch6_velocity_force_models_drive_the_grasp_and_the_log_shows_the_loop(write_spec, tmp_path: Path) -> None:
    """Six-state grasp–release HMMs on [v, ‖T‖] (§6.3.2) modulate the gain in a tree; the run log carries the loop's
    grip strength, intent, gains and RI and each finger's phase posterior over the six named states."""
    from tactree.logs.reader import read_log

    spec = one_grasp(write_spec, "ar10", observation="velocity_force", states=6, target=1.4, timeout="60s")
    log = tmp_path / "run.mcap"
    result = tactree.run(spec, rate=100.0, log=log)
    assert result.status == "SUCCESS", result.failure
    assert "6 states on velocity_force" in result.outcomes["Grasp"]
    record = read_log(log)
    names = record.signal_names()
    for signal in ("/hand/grasp.strength", "/hand/grasp.sigma_db", "/hand/grasp.gain.thumb", "/hand/grasp.risk.thumb",
                   "/hand/thumb/phase.p.regulation", "/hand/thumb/phase.most_likely", "/hand/thumb/tip.force.norm"):
        assert signal in names, signal
    gains = {f["signals"].get("/hand/grasp.gain.thumb") for f in record.frames} - {None}
    assert min(gains) < 2.0 and max(gains) > 3.9  # k_min in regulation, k_max in free motion and release
    strength = [f["signals"]["/hand/grasp.strength"] for f in record.frames if "/hand/grasp.strength" in f["signals"]]
    force = [f["signals"]["/hand/thumb/tip.force.norm"] for f in record.frames if "/hand/grasp.strength" in f["signals"]]
    np.testing.assert_allclose(strength[5:], force[5:], atol=1e-4)  # the logged reading is the one the skill fed back


def test_the_skill_reports_the_thesis_metrics(write_spec) -> None:
    spec = one_grasp(write_spec, "ar10", target=1.5, timeout="60s")
    result = tactree.run(spec, rate=100.0, seed=2)
    assert result.status == "SUCCESS", result.failure
    m = result.metrics["Grasp"]
    assert 5.0 < m["completion_time"] < 60.0 and m["effort"] > 0
    assert m["overshoot"] > -0.1  # the grip reached the band: f_os = peak − target
    assert 0 < m["risk_max.thumb"] < 1.0 and {"risk_max.index", "risk_max.middle"} <= set(m)
    assert f"T_c {m['completion_time']:.1f} s" in result.outcomes["Grasp"]


def test_the_constant_speed_reference_needs_no_operator(write_spec) -> None:
    """§5.5.4: σ = ±0.1 toward the band in place of the sEMG; the grip gets there and holds."""
    spec = one_grasp(write_spec, "ar10", reference_speed=0.1, k_min=0.1, k_max=2.0, target=1.0, timeout="120s")
    loaded = tactree.load(spec)
    backend = HandBackend(loaded.cell, seed=0)
    result = tactree.run(loaded, backend=backend, rate=100.0)
    assert result.status == "SUCCESS", result.failure
    assert backend.human.emg().shape[0] <= 10  # the unread sEMG was dropped tick by tick, not piled up
    assert result.metrics["Grasp"]["effort"] == pytest.approx(0.1 * (result.metrics["Grasp"]["completion_time"] - 5.0), rel=0.5)
    assert "emg_dropouts" not in result.metrics["Grasp"]


@pytest.mark.parametrize("params, message", [
    ({"observation": "velocity_force", "states": 3}, "the velocity–force HMMs have 6 states, not 3"),
    ({"states": 6}, "6 states is the velocity–force model: set observation: velocity_force"),
    ({"k_min": 5.0}, "k_min 5 is above k_max 4"),
    ({"level": "HIGH"}, "give exactly one of `target` and `level`"),
])
def test_inconsistent_params_are_refused_at_validation(write_spec, params: dict, message: str) -> None:
    spec = one_grasp(write_spec, "ar10", target=1.0, **params)
    with pytest.raises(tactree.SpecError, match=r"\.yaml:\d+:\d+: error: .*" + re.escape(message)):
        tactree.load(spec)


def test_a_level_needs_no_target_and_refuses_the_speed_reference(write_spec) -> None:
    spec = one_grasp(write_spec, "ar10", level="LOW", reference_speed=0.2)
    with pytest.raises(tactree.SpecError, match=r"\.yaml:\d+:\d+: error: .*the speed reference closes on a `target`"):
        tactree.load(spec)


def test_an_operator_told_high_grips_harder_than_told_low(write_spec) -> None:
    grips = {}
    for level in ("LOW", "MEDIUM", "HIGH"):
        result = tactree.run(one_grasp(write_spec, "ar10", level=level, full_scale=2.5), seed=3, rate=100.0)
        assert result.status == "SUCCESS", result.failure
        grips[level] = result.metrics["Grasp"]["grip"]
        assert "overshoot" not in result.metrics["Grasp"]
    assert grips["LOW"] < grips["MEDIUM"] < grips["HIGH"], grips
