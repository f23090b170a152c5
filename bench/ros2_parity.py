"""The ros2 backend against ``tactree serve``, side by side with the same runs in process.

* **hand parity**: the HITL grasp of a hand cell (thesis ch. 5) at 100 Hz, each seed on both backends;
* **parity**: each spec and seed on ``sim`` and on ``ros2`` (the bridge in another process, reset to the same
  seed and the same ``--faults``, the thesis cell's by default): status, failing node, ticks, run time, wall time
  per tick;
* **command latency**: issuing a guarded move and having it accepted by the cell (``ros2``: the goal's round trip)
  against issuing it in process, both with the planning, over ``--commands`` moves;
* **50 Hz**: a run paced at real time over ROS 2 keeps its tick rate (achieved rate, slowest ticks);
* **loss**: the bridge SIGKILLed mid-run: wall time until the run exits with the reason, over ``--kills`` trials.

    .venv/bin/python bench/ros2_parity.py [--specs task_specs/place_lu11.yaml ...] [--seeds 0 1] [--faults FILE]
                                          [--commands 200] [--kills 3] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from tactree.api import load, load_faults, run
from tactree.cell import DEFAULT_CELL
from tactree.ros2.process import ros_env, start_bridge

REPO = Path(__file__).resolve().parent.parent
DOMAIN = 90


def _failing(result: Any) -> str | None:
    return result.failure.path if result.failure is not None else None


def parity(specs: list[Path], seeds: list[int], faults: Path | None) -> list[dict[str, Any]]:
    rows = []
    for spec in specs:
        block = load_faults(faults, load(spec).cell) if faults is not None else None
        for seed in seeds:
            local = run(spec, backend="sim", seed=seed, faults=block)
            remote = run(spec, backend="ros2", seed=seed, faults=block)
            rows.append({"spec": spec.name, "seed": seed,
                         "sim": {"status": local.status, "failing": _failing(local), "ticks": local.ticks, "run_time": local.sim_time,
                                 "wall_per_tick_ms": 1e3 * local.wall_time / local.ticks},
                         "ros2": {"status": remote.status, "failing": _failing(remote), "ticks": remote.ticks, "run_time": remote.sim_time,
                                  "wall_per_tick_ms": 1e3 * remote.wall_time / remote.ticks}})
            r = rows[-1]
            print(f"{spec.name} seed {seed}: sim {local.status} {local.ticks} ticks {r['sim']['wall_per_tick_ms']:.2f} ms/tick | "
                  f"ros2 {remote.status} {remote.ticks} ticks {r['ros2']['wall_per_tick_ms']:.2f} ms/tick | "
                  f"same failing node: {r['sim']['failing'] == r['ros2']['failing']}", flush=True)
    return rows


def hand_parity(seeds: list[int]) -> list[dict[str, Any]]:
    """The HITL grasp of a hand cell (ch. 5) at 100 Hz on both backends, against a bridge of the hand cell."""
    spec = REPO / "task_specs/hitl_gripper_fixed_object.yaml"
    bridge = start_bridge(REPO / "task_specs/cells/gripper_fixed_object.yaml", DOMAIN + 10)
    saved = os.environ.get("ROS_DOMAIN_ID")
    os.environ["ROS_DOMAIN_ID"] = str(DOMAIN + 10)
    rows = []
    try:
        for seed in seeds:
            local = run(spec, backend="sim", seed=seed, rate=100.0)
            remote = run(spec, backend="ros2", seed=seed, rate=100.0)
            same = local.to_json() | {"wall_time": 0} == remote.to_json() | {"wall_time": 0}
            rows.append({"spec": spec.name, "seed": seed, "sim": {"status": local.status, "ticks": local.ticks,
                                                                   "wall_per_tick_ms": 1e3 * local.wall_time / local.ticks},
                         "ros2": {"status": remote.status, "ticks": remote.ticks, "wall_per_tick_ms": 1e3 * remote.wall_time / remote.ticks},
                         "identical_result": same})
            r = rows[-1]
            print(f"{spec.name} seed {seed} at 100 Hz: sim {local.status} {local.ticks} ticks {r['sim']['wall_per_tick_ms']:.2f} ms/tick | "
                  f"ros2 {remote.status} {remote.ticks} ticks {r['ros2']['wall_per_tick_ms']:.2f} ms/tick | same result: {same}", flush=True)
    finally:
        os.environ["ROS_DOMAIN_ID"] = saved or ""
        bridge.stop()
    return rows


def latency(commands: int) -> dict[str, Any]:
    """Issue ``commands`` small guarded moves on each backend; time the issue (in process) or issue + acceptance (ros2)."""
    from tactree.ros2.backend import Ros2Backend
    from tactree.sim.backend import SimBackend

    spec = load(REPO / "task_specs/place_lu11.yaml")
    out: dict[str, Any] = {}
    sim = SimBackend(spec.cell, None, 0)
    ros = Ros2Backend(spec.cell, 0)
    try:
        for name, backend in (("sim", sim), ("ros2", ros)):
            times = []
            for k in range(commands):
                t0 = time.perf_counter()
                backend.arms["left"].move_linear((0.0, 0.0, 1.0 if k % 2 == 0 else -1.0), 0.01, 0.001)
                if name == "ros2":
                    ros._flush()
                times.append(time.perf_counter() - t0)
                backend.step(0.02)
            times.sort()
            out[name] = {"median_ms": 1e3 * statistics.median(times), "p99_ms": 1e3 * times[int(0.99 * (len(times) - 1))]}
    finally:
        sim.close()
        ros.close()
    out["ratio_median"] = out["ros2"]["median_ms"] / out["sim"]["median_ms"]
    print(f"command latency: sim {out['sim']['median_ms']:.2f} ms (p99 {out['sim']['p99_ms']:.2f}), ros2 {out['ros2']['median_ms']:.2f} ms "
          f"(p99 {out['ros2']['p99_ms']:.2f}): {out['ratio_median']:.1f}x", flush=True)
    return out


def paced(spec: Path) -> dict[str, Any]:
    """A 50 Hz run paced at real time over ROS 2: does it keep the rate?"""
    stamps: list[float] = []

    class Ticks:
        """Notes the wall time of every tick's frame."""

        wants_samples = False

        def start(self, tree: Any) -> None: ...

        def frame(self, frame: Any) -> None:
            stamps.append(time.perf_counter())

        def finish(self, result: Any) -> None: ...

    result = run(spec, backend="ros2", seed=0, pace=1.0, observers=[Ticks()])  # type: ignore[list-item]
    periods = sorted(b - a for a, b in zip(stamps, stamps[1:], strict=False))
    out = {"ticks": result.ticks, "run_time": result.sim_time, "wall": result.wall_time, "rate_hz": result.ticks / result.wall_time,
           "median_period_ms": 1e3 * statistics.median(periods), "p99_period_ms": 1e3 * periods[int(0.99 * (len(periods) - 1))],
           "max_period_ms": 1e3 * periods[-1]}
    print(f"paced 50 Hz over ros2: {out['rate_hz']:.2f} Hz over {result.ticks} ticks, period median {out['median_period_ms']:.1f} ms, "
          f"p99 {out['p99_period_ms']:.1f} ms, max {out['max_period_ms']:.1f} ms", flush=True)
    return out


def kills(trials: int) -> list[dict[str, float]]:
    """Kill the bridge once the run ticks: the wall time until the run prints its FAILURE (the verdict, with the log
    closed) and until it exits."""
    out = []
    exe = str(Path(sys.executable).with_name("tactree"))
    for k in range(trials):
        bridge = start_bridge(DEFAULT_CELL, DOMAIN + 1 + k)
        with tempfile.TemporaryDirectory() as tmp:
            log = Path(tmp) / "run.mcap"
            proc = subprocess.Popen([exe, "run", str(REPO / "task_specs/harness_3branch.yaml"), "--backend", "ros2", "--no-progress",
                                     "--log", str(log)], env=ros_env(DOMAIN + 1 + k), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True)
            while not log.exists() or log.stat().st_size < 20000:
                time.sleep(0.1)
            time.sleep(1.0 + k)
            bridge.process.send_signal(signal.SIGKILL)
            t0 = time.monotonic()
            verdict, text = math.nan, ""
            for line in proc.stdout:  # type: ignore[union-attr]
                text += line
                if line.startswith("FAILURE") and math.isnan(verdict):
                    verdict = time.monotonic() - t0
            proc.wait(timeout=60)
            took = time.monotonic() - t0
        bridge.stop()
        ok = proc.returncode == 1 and re.search(r"no (/clock|answer from /\S+) for 0\.5 s", text) is not None
        out.append({"verdict_s": verdict, "exit_s": took})
        print(f"kill {k}: FAILURE printed after {verdict:.2f} s, exit {proc.returncode} after {took:.2f} s, reason given: {ok}", flush=True)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--specs", nargs="+", type=Path, default=[REPO / "task_specs/place_lu11.yaml", REPO / "task_specs/fig3_14_lu11.yaml"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1])
    parser.add_argument("--faults", type=Path, default=REPO / "task_specs/faults/thesis_cell.yaml",
                        help="faults of the parity runs (each seed a different world)")
    parser.add_argument("--commands", type=int, default=200)
    parser.add_argument("--kills", type=int, default=3)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    bridge = start_bridge(DEFAULT_CELL, DOMAIN)
    os.environ.update(ros_env(DOMAIN))
    try:
        report: dict[str, Any] = {"parity": parity(args.specs, args.seeds, args.faults), "latency": latency(args.commands),
                                  "paced": paced(REPO / "task_specs/place_lu11.yaml")}
    finally:
        bridge.stop()
    report["hand"] = hand_parity(args.seeds)
    os.environ.update(ros_env(DOMAIN))
    report["kills"] = kills(args.kills)
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()
