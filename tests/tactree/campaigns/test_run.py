"""Campaigns: what a run records about its recoveries and groups, and real campaigns through Ray (among them one
telling a wrist force above the force limit that a guard stopped from one that none did).

The recording is checked without Ray (the statistics in test_campaign_result.py). The campaigns
share one local Ray (a module fixture: starting Ray takes seconds), on the
``dryrun`` backend with a scripted fault that makes a selector's first child
fail so its ``recovery: true`` second child rescues the run, and once on
``sim`` with the shipped LU11 placement.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from rich.console import Console

import tactree
from tactree.campaigns.result import FORCE_LIMIT, wilson_interval
from tactree.campaigns.run import run_campaign
from tactree.errors import TactreeError
from tactree.logs.reader import read_log
from tests.conftest import FAULT_N, TASK_SPECS, guarded_move_spec
from tests.trees.test_runner import APPROACH

WriteSpec = Callable[..., Path]

RESCUE = """
    tactree: 1
    name: rescue
    faults: {commands: [{device: left, kind: move, reason: fingers jammed}]}
    tree:
      sequence:
        - name: Open or settle
          selector:
            - {skill: gripper, name: Open, width: 30mm}
            - {skill: wait, name: Settle, duration: 0.1s, recovery: true, timeout: 5s}
        - {skill: wait, name: Rest, duration: 0.1s}
    """
SETTLE = "sequence › Open or settle › timeout 5 s › Settle"
"""The recovery's path as blame names it: every behaviour from the root down, its timeout among them."""


# -- what one run records --------------------------------------------------------


def test_a_run_records_the_recovery_that_rescued_it_and_each_group(write_spec: WriteSpec) -> None:
    result = tactree.run(write_spec(RESCUE), backend="dryrun")
    assert result.status == "SUCCESS"
    assert result.recoveries == {SETTLE: {"ran": True, "succeeded": True}}
    assert result.groups == {"Open or settle": "SUCCESS", "Rest": "SUCCESS"}
    data = result.to_json()
    assert data["recoveries"] == result.recoveries and data["groups"] == result.groups


def test_an_unused_recovery_did_not_run_and_later_groups_did_not_run(write_spec: WriteSpec) -> None:
    no_fault = write_spec(RESCUE.replace("faults: {commands: [{device: left, kind: move, reason: fingers jammed}]}", ""))
    assert tactree.run(no_fault, backend="dryrun").recoveries == {SETTLE: {"ran": False, "succeeded": False}}
    failing = write_spec(RESCUE.replace("duration: 0.1s, recovery: true, timeout: 5s", "duration: 1s, recovery: true, timeout: 0.5s"))
    result = tactree.run(failing, backend="dryrun")
    assert result.status == "FAILURE"
    assert result.recoveries == {"sequence › Open or settle › timeout 0.5 s › Settle": {"ran": True, "succeeded": False}}
    assert result.groups == {"Open or settle": "FAILURE", "Rest": "NOT_RUN"}


def test_a_group_cut_off_by_the_time_limit_counts_as_failed(write_spec: WriteSpec) -> None:
    result = tactree.run(write_spec(RESCUE), backend="dryrun", max_time=0.2)
    assert result.stopped_by == "time limit"
    assert result.groups == {"Open or settle": "SUCCESS", "Rest": "FAILURE"}


def test_groups_of_a_single_leaf_and_of_repeated_names(write_spec: WriteSpec) -> None:
    leaf = write_spec("tactree: 1\ntree: {skill: wait, duration: 0.1s}\n", "leaf.yaml")
    assert tactree.run(leaf, backend="dryrun").groups == {"wait": "SUCCESS"}
    twice = write_spec("tactree: 1\ntree:\n  sequence: [{skill: wait, duration: 0.1s}, {skill: wait, duration: 0.1s}]\n", "twice.yaml")
    assert tactree.run(twice, backend="dryrun").groups == {"wait": "SUCCESS", "wait (2)": "SUCCESS"}


# -- statistics ----------------------------------------------------------------------


def test_bad_input_is_refused_before_ray_starts(write_spec: WriteSpec) -> None:
    spec = write_spec(RESCUE)
    with pytest.raises(TactreeError, match="at least one trial"):
        run_campaign(spec, 0, backend="dryrun")
    with pytest.raises(TactreeError, match="not `ros2`"):
        run_campaign(spec, 1, backend="ros2")
    with pytest.raises(TactreeError, match="no such file"):
        run_campaign(spec, 1, backend="dryrun", faults=spec.parent / "nope.yaml")


# -- campaigns through Ray -------------------------------------------------------------


@pytest.fixture(scope="module")
def local_ray() -> Iterator[None]:
    """One local Ray of two CPUs for the module's campaigns (which use it and leave it up)."""
    import ray

    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False, object_store_memory=200 * 1024 * 1024,
             logging_level=logging.WARNING)
    try:
        yield
    finally:
        ray.shutdown()


JSON_KEYS = {"trials", "successes", "success_rate", "wilson95", "groups", "failures", "recoveries", "per_trial", "wall_time", "workers",
             "ablate", "spec"}
TRIAL_KEYS = {"trial", "seed", "status", "sim_time", "wall_time", "log"}


def test_a_dryrun_campaign_counts_the_rescues_and_logs_every_trial(local_ray: None, write_spec: WriteSpec, tmp_path: Path) -> None:
    result = run_campaign(write_spec(RESCUE), 3, seed=5, workers=2, backend="dryrun", out_dir=tmp_path / "logs", progress=False)
    data = result.to_json()
    assert JSON_KEYS <= set(data) and all(TRIAL_KEYS <= set(t) for t in data["per_trial"])
    assert (data["trials"], data["successes"], data["workers"], data["ablate"]) == (3, 3, 2, None)
    assert data["wilson95"] == pytest.approx(list(wilson_interval(3, 3)))
    assert data["recoveries"] == {SETTLE: {"ran": 3, "succeeded": 3, "rescued": 3}}
    assert data["groups"] == {"Open or settle": {"trials": 3, "successes": 3}, "Rest": {"trials": 3, "successes": 3}}
    assert [(t["trial"], t["seed"]) for t in data["per_trial"]] == [(0, 5), (1, 6), (2, 7)]
    assert sorted(p.name for p in (tmp_path / "logs").iterdir()) == ["trial-000-s5.mcap", "trial-001-s6.mcap", "trial-002-s7.mcap"]
    for t in data["per_trial"]:
        record = read_log(t["log"])
        assert record.result is not None and record.result["status"] == "SUCCESS" and record.result["seed"] == t["seed"]
    assert all(t.overhead >= 0 for t in result.trials)


def test_an_ablated_campaign_fails_where_the_recovery_rescued(local_ray: None, write_spec: WriteSpec, tmp_path: Path) -> None:
    result = run_campaign(write_spec(RESCUE), 3, workers=2, backend="dryrun", ablate="recovery", out_dir=tmp_path, progress=False)
    data = result.to_json()
    assert (data["successes"], data["ablate"], data["recoveries"]) == (0, "recovery", {})
    assert data["groups"] == {"Open or settle": {"trials": 3, "successes": 0}, "Rest": {"trials": 0, "successes": 0}}
    (group,) = data["failure_groups"]
    assert (group["node"], group["example"], group["count"]) == ("sequence › Open or settle › Open", "left move failed: fingers jammed", 3)
    assert [f["trial"] for f in data["failures"]] == [0, 1, 2]


def test_a_campaign_tells_a_force_above_the_limit_a_guard_stopped_from_one_none_did(local_ray: None, write_spec: WriteSpec,
                                                                                   tmp_path: Path) -> None:
    # the scripted force comes during the unguarded Approach and trips Cross's force_below guard on its first tick
    spec = write_spec(guarded_move_spec(0.5, "peaks", before=APPROACH))
    result = run_campaign(spec, 2, workers=2, backend="dryrun", out_dir=tmp_path, progress=False)
    data = result.to_json()
    assert FAULT_N > FORCE_LIMIT and data["successes"] == 0
    assert [(r["trial"], r["node"], r["arm"], r["peak"], r["stopped"]) for r in data["force_exceedances"]] == [
        (0, "Approach", "left", FAULT_N, False), (0, "Cross", "left", FAULT_N, True),
        (1, "Approach", "left", FAULT_N, False), (1, "Cross", "left", FAULT_N, True)]
    assert data["peak_forces"]["Open"] == {"trials": 2, "median": 0.0, "max": 0.0, "arm": "left", "above_limit": 0, "stopped": 0}
    assert data["peak_forces"]["Cross"] == {"trials": 2, "median": FAULT_N, "max": FAULT_N, "arm": "left", "above_limit": 2, "stopped": 2}
    assert all(t["guard_stopped"] == ["Cross"] for t in data["per_trial"])
    console = Console(record=True, width=240)
    console.print(result.summary())
    lines = [line for line in console.export_text().splitlines() if "(left)" in line]  # the peak-force table's rows
    (approach,) = [line for line in lines if line.strip().startswith("Approach")]
    (cross,) = [line for line in lines if line.strip().startswith("Cross")]
    assert "not stopped (2 trials: 0, 1)" in approach and "stopped by a guard (2 trials: 0, 1)" in cross


def test_a_short_sim_campaign_of_the_lu11_placement_under_the_thesis_cell_faults(local_ray: None, tmp_path: Path) -> None:
    """Each seed draws its own world from the faults, so the trials differ: a sample, not one run repeated."""
    result = run_campaign(TASK_SPECS / "place_lu11.yaml", 2, workers=2, backend="sim", out_dir=tmp_path, progress=False,
                          faults=TASK_SPECS / "faults" / "thesis_cell.yaml")
    data = result.to_json()
    assert [t["seed"] for t in data["per_trial"]] == [0, 1]
    assert data["distinct_runs"] == 2
    assert len({t["sim_time"] for t in data["per_trial"]}) == 2
    assert all(t["sim_time"] > 1.0 for t in data["per_trial"])
    assert list(data["groups"]) == ["Place LU11 connector"]
    for t in data["per_trial"]:
        assert read_log(t["log"]).result["status"] == t["status"]
    # the simulator's ground truth rides along for the table: a reported success is a locked connector here
    assert data["locked"].keys() == {"MO6", "LU11", "LU10"}
    for t in data["per_trial"]:
        assert t["truth"]["connectors_locked"]["LU11"] == (t["status"] == "SUCCESS")
        assert not t["truth"]["connectors_locked"]["MO6"]
    assert data["locked"]["LU11"] == data["successes"]
