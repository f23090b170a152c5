"""The CLI contract: exit codes, messages on stderr, JSON results, no tracebacks."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import FIXTURES, REPO, TASK_SPECS

DIAGNOSTIC = re.compile(r"^(?P<file>.+):(?P<line>\d+):(?P<col>\d+): error: (?P<msg>.+)$", re.MULTILINE)


def tactree(*args: str, cwd: Path = REPO, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """Run the real console entry point in a subprocess."""
    return subprocess.run(
        [sys.executable, "-m", "tactree", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, **(env or {})},
    )


def usage_error(stderr: str) -> str:
    """The text of a usage error typer drew in a box: the frame removed, lines joined."""
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", stderr).split())


def test_validate_accepts_every_shipped_spec_and_the_fig_3_14_fixture() -> None:
    specs = [str(p) for p in sorted(TASK_SPECS.glob("*.yaml"))] + [str(FIXTURES / "fig3_14.yaml")]
    proc = tactree("validate", *specs)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("ok: ") == len(specs)
    assert proc.stderr == ""


def test_validate_reports_every_error_with_position_and_exits_2(write_spec) -> None:
    bad = write_spec(
        """
        tactree: 1
        tree:
          sequence:
            - skill: place_conector
              connector: LU11
            - skill: wait
              duration: 3 parsecs
        """
    )
    proc = tactree("validate", str(bad))
    assert proc.returncode == 2
    found = [(int(m["line"]), int(m["col"]), m["msg"]) for m in DIAGNOSTIC.finditer(proc.stderr)]
    assert (4, 14) == found[0][:2] and "did you mean `place_connector`" in found[0][2]
    assert (7, 17) == found[1][:2] and "unknown duration unit `parsecs`" in found[1][2]
    assert "Traceback" not in proc.stderr + proc.stdout


def test_validate_of_a_missing_file_is_a_positioned_error(tmp_path: Path) -> None:
    proc = tactree("validate", str(tmp_path / "nope.yaml"))
    assert proc.returncode == 2
    assert re.search(r"nope\.yaml:1:1: error: no such file", proc.stderr)
    assert "Traceback" not in proc.stderr


def test_run_success_writes_the_result_json(tmp_path: Path) -> None:
    out = tmp_path / "result.json"
    proc = tactree("run", str(TASK_SPECS / "fig3_14_lu11.yaml"), "--backend", "dryrun", "--seed", "3", "--json", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    data = json.loads(out.read_text())
    assert data["status"] == "SUCCESS"
    assert data["failure"] is None
    assert data["ticks"] > 0 and data["sim_time"] > 0 and data["wall_time"] > 0
    assert data["seed"] == 3 and data["backend"] == "dryrun"


def test_run_failure_exits_1_and_blames_the_node(write_spec, tmp_path: Path) -> None:
    spec = write_spec(
        """
        tactree: 1
        faults:
          holder_offsets: {LU11: [0.004, 0, 0]}
        tree:
          sequence:
            - skill: place_connector
              name: Place LU11
              connector: LU11
        """
    )
    out = tmp_path / "r.json"
    proc = tactree("run", str(spec), "--backend", "dryrun", "--json", str(out))
    assert proc.returncode == 1
    failure = json.loads(out.read_text())["failure"]
    assert failure["node"] == "Place LU11"
    assert failure["path"].endswith("Place LU11")
    assert "indicator 0.00 mm < 0.20 mm" in failure["reason"]
    assert failure["time"] > 0
    assert "Place LU11" in proc.stdout


def test_run_takes_var_overrides_and_refuses_bad_ones(write_spec, tmp_path: Path) -> None:
    spec = write_spec(
        """
        tactree: 1
        vars:
          connector: LU11
        faults:
          holder_offsets: {LU11: [0.004, 0, 0]}
        tree:
          skill: place_connector
          connector: ${connector}
        """
    )
    assert tactree("run", str(spec), "--backend", "dryrun", "--no-log").returncode == 1  # LU11's holder is 4 mm off
    ok = tactree("run", str(spec), "--backend", "dryrun", "--no-log", "--var", "connector=LU10")
    assert ok.returncode == 0, ok.stdout + ok.stderr
    unknown = tactree("run", str(spec), "--backend", "dryrun", "--var", "conector=LU10")
    assert unknown.returncode == 2 and "Traceback" not in unknown.stderr
    (found,) = DIAGNOSTIC.finditer(unknown.stderr)
    assert found["line"] == "3" and "--var conector: the spec declares no variable `conector`" in found["msg"]
    malformed = tactree("run", str(spec), "--backend", "dryrun", "--var", "connector")
    assert malformed.returncode == 2 and "--var takes NAME=VALUE, not `connector`" in malformed.stderr


def test_run_of_an_invalid_spec_exits_2(write_spec) -> None:
    spec = write_spec("tactree: 1\ntree:\n  sequence:\n    - skill: nope\n")
    proc = tactree("run", str(spec), "--backend", "dryrun")
    assert proc.returncode == 2
    assert DIAGNOSTIC.search(proc.stderr)


def test_an_unknown_backend_is_a_clear_error() -> None:
    proc = tactree("run", str(TASK_SPECS / "fig3_14_lu11.yaml"), "--backend", "warp")
    assert proc.returncode == 2
    assert "'warp' is not one of 'dryrun', 'sim', 'ros2'" in usage_error(proc.stderr)
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize("suffix", [".txt", ".dot", ".svg", ".png"])
def test_render_writes_each_format(tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"tree{suffix}"
    proc = tactree("render", str(TASK_SPECS / "harness_demo.yaml"), "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    data = out.read_bytes()
    if suffix == ".png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    elif suffix == ".svg":
        assert b"<svg" in data and b"Insert LU11" in data
    elif suffix == ".dot":
        assert data.startswith(b"digraph tactree")
    else:
        assert "use place_with_recovery" in data.decode()


def test_render_refuses_an_unknown_format(tmp_path: Path) -> None:
    proc = tactree("render", str(TASK_SPECS / "harness_demo.yaml"), "-o", str(tmp_path / "tree.gif"))
    assert proc.returncode == 2
    assert "unknown output format `.gif`" in proc.stderr


@pytest.mark.parametrize("suffix", [".txt", ".png"])
def test_render_into_a_missing_folder_is_a_clear_error(tmp_path: Path, suffix: str) -> None:
    proc = tactree("render", str(TASK_SPECS / "harness_demo.yaml"), "-o", str(tmp_path / "no" / f"tree{suffix}"))
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"error: {tmp_path / 'no' / f'tree{suffix}'}: ")
    assert "Traceback" not in proc.stderr and "internal error" not in proc.stderr


def test_skills_json_lists_skills_conditions_and_planners_from_their_models() -> None:
    proc = tactree("skills", "--json")
    assert proc.returncode == 0
    entries = {(e["kind"], e["name"]): e for e in json.loads(proc.stdout)}
    for name in ("place_connector", "grasp_wires", "separate", "route", "push_down", "tape"):
        assert ("skill", name) in entries
    assert ("condition", "tactile_indicator_above") in entries
    assert ("planner", "grasp_height") in entries
    pc = {p["name"]: p for p in entries[("skill", "place_connector")]["params"]}
    assert pc["indicator_threshold"]["unit"] == "m" and pc["indicator_threshold"]["bare_unit"] == "mm"
    assert pc["connector"]["required"] is True and pc["connector"]["cell_ref"] == "branches"
    assert pc["vel_max"]["default"] == 0.01
    assert entries[("skill", "place_connector")]["resources"] == {"arm": "{arm}", "gripper": "{arm}"}


def test_skills_table_names_units() -> None:
    proc = tactree("skills")
    assert proc.returncode == 0
    assert "place_connector" in proc.stdout and "bare: mm" in proc.stdout
