"""A cell that goes away: the bridge SIGKILLed mid-run fails the tree with the reason within a second, exit 1,
the run log closed and readable; no cell at all is a clear error, exit 2."""

from __future__ import annotations

import json
import math
import re
import signal
import subprocess
import time
from pathlib import Path

from tactree.logs.reader import read_log
from tests.conftest import TASK_SPECS
from tests.tactree.ros2.conftest import TACTREE, fresh_domain, ros_env, serve

HARNESS = TASK_SPECS / "harness_3branch.yaml"
LOST = re.compile(r"no (/clock|answer from /\S+) for 0\.5 s")
VERDICT_LIMIT = 2.0
"""Wall time [s] from the kill to the run's printed FAILURE the test allows: the 0.5 s answer timeout, the halt and the
log's closing (bench/ros2_parity.py measures 0.50-0.52 s on an idle machine; CI, with the suite loading both cores,
measured 1.005 s). A run that waited on the dead bridge instead would take the 60 s of the process timeout."""
EXIT_LIMIT = 5.0
"""Wall time [s] from the kill to the process's exit: the interpreter's teardown follows, 0.6 s unloaded."""


def _wait_until_ticking(proc: subprocess.Popen[str], log: Path, timeout: float = 120.0) -> None:
    """Wait until the run ticks: its log has grown past its header (20 kB of frames and sensor messages)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        assert proc.poll() is None, "the run ended before the kill"
        if log.exists() and log.stat().st_size > 20000:
            return
        time.sleep(0.2)
    raise AssertionError("the run did not start ticking")


def test_a_killed_bridge_fails_the_run_with_the_reason_and_a_readable_log(tmp_path: Path) -> None:
    bridge = serve()
    domain = bridge.domain
    log, result = tmp_path / "run.mcap", tmp_path / "result.json"
    run = subprocess.Popen([TACTREE, "run", str(HARNESS), "--backend", "ros2", "--seed", "0", "--no-progress", "--log", str(log),
                            "--json", str(result)], env=ros_env(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        _wait_until_ticking(run, log)
        bridge.process.send_signal(signal.SIGKILL)
        killed, verdict, out = time.monotonic(), math.inf, ""
        for line in run.stdout:  # type: ignore[union-attr]
            out += line
            if line.startswith("FAILURE") and verdict == math.inf:
                verdict = time.monotonic() - killed
        run.wait(timeout=60)
        took = time.monotonic() - killed
    finally:
        bridge.stop()
        if run.poll() is None:
            run.kill()
    assert run.returncode == 1, out
    assert LOST.search(out), out  # the step's answer, or a goal's acceptance the tick was waiting for
    assert verdict < VERDICT_LIMIT, f"the run printed its FAILURE {verdict:.2f} s after the kill"
    assert took < EXIT_LIMIT, f"the run exited {took:.2f} s after the kill"
    data = json.loads(result.read_text())
    assert data["status"] == "FAILURE" and data["stopped_by"] == "world lost"
    record = read_log(log)
    assert record.result is not None and record.result["status"] == "FAILURE"


def test_no_cell_on_the_domain_is_a_clear_error(tmp_path: Path) -> None:
    proc = subprocess.run([TACTREE, "run", str(TASK_SPECS / "place_lu11.yaml"), "--backend", "ros2", "--no-log"],
                          env={**ros_env(fresh_domain()), "TACTREE_ROS2_CONNECT_TIMEOUT": "2"}, capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "no ROS 2 cell answered within 2 s" in proc.stderr and "tactree serve CELL" in proc.stderr
    assert "Traceback" not in proc.stderr
