"""The tick loop: tick, step the world, repeat; stop and halt cleanly.

In simulation (``realtime=False``) each tick advances the backend by one
period ``1 / rate`` of simulated time, as fast as the CPU allows, and waits
for planner computations before each step (they take no simulated time), so
a run is deterministic. On a real cell (``realtime=True``) ticks are paced by wall
time. However the run ends — SUCCESS, FAILURE, the time limit, Ctrl-C or an
error — the tree is halted (every running node's ``terminate`` stops what it
started) and then every actuator is stopped.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import py_trees

from tactree.backend import Backend
from tactree.trees import workers
from tactree.trees.blame import Blame, blame, node_path
from tactree.trees.watch import RunWatch

__all__ = ["RunResult", "run_tree"]

Status = py_trees.common.Status
Outcome = Literal["SUCCESS", "FAILURE"]


@dataclass
class RunResult:
    """What a run produced; :meth:`to_json` is the ``--json`` file of ``tactree run``."""

    status: Outcome
    sim_time: float
    wall_time: float
    ticks: int
    failure: Blame | None
    stopped_by: str
    commands_left_after_halt: int
    seed: int | None = None
    warnings: list[str] = field(default_factory=list)
    """Problems that did not stop the run (e.g. a log that could not be written)."""

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status,
            "sim_time": self.sim_time,
            "wall_time": self.wall_time,
            "ticks": self.ticks,
            "failure": self.failure.to_json() if self.failure else None,
            "stopped_by": self.stopped_by,
            "commands_left_after_halt": self.commands_left_after_halt,
            "seed": self.seed,
            "warnings": self.warnings,
        }


def run_tree(
    root: py_trees.behaviour.Behaviour,
    backend: Backend,
    rate: float = 50.0,
    max_time: float | None = None,
    realtime: bool = False,
    on_tick: Callable[[py_trees.behaviour.Behaviour, int], None] | None = None,
    seed: int | None = None,
    watch: RunWatch | None = None,
    pace: float | None = None,
) -> RunResult:
    """Tick ``root`` at ``rate`` [Hz] until it ends or ``max_time`` [s] of run time passes.

    ``watch`` (the run log and live views) sees every tick. ``pace`` slows a
    simulated run down to ``pace`` × real time (1.0: as fast as the wall clock,
    for watching it live) without changing what it computes.
    """
    if rate <= 0:
        if watch is not None:
            watch.finish(None)
        raise ValueError("tick rate must be positive")
    period = 1.0 / rate
    tree = py_trees.trees.BehaviourTree(root)
    start_wall = time.perf_counter()
    ticks = 0
    stopped_by = "tree"
    forced_reason: str | None = None
    wall_per_tick = period if realtime else (period / pace if pace else 0.0)
    try:
        # py_trees enforces a setup timeout with a signal, which only the main thread may install
        main = threading.current_thread() is threading.main_thread()
        tree.setup(timeout=15.0 if main else py_trees.common.Duration.INFINITE)
        if watch is not None:
            watch.start()
        while True:
            tree.tick()
            ticks += 1
            if watch is not None:
                watch.after_tick(ticks)
            if on_tick is not None:
                on_tick(root, ticks)
            if root.status in (Status.SUCCESS, Status.FAILURE):
                break
            if max_time is not None and backend.clock.now() + period > max_time + 1e-9:
                stopped_by, forced_reason = "time limit", f"run time limit of {max_time:g} s reached"
                break
            if not realtime:
                workers.drain()
            backend.step(period)
            if wall_per_tick:
                lag = start_wall + ticks * wall_per_tick - time.perf_counter()
                if lag > 0:
                    time.sleep(lag)
    except KeyboardInterrupt:
        stopped_by, forced_reason = "interrupt", "interrupted (Ctrl-C)"
    except BaseException:
        if watch is not None:
            watch.finish(None)  # close the log and the views on an internal error too
        raise
    finally:
        final = root.status
        sim_time = backend.clock.now()
        tip = root.tip() or root
        if final == Status.RUNNING or forced_reason is not None:
            root.stop(Status.INVALID)
        left = len(backend.active_commands())
        backend.stop_all()
    ok = final == Status.SUCCESS and forced_reason is None
    failure: Blame | None = None
    if forced_reason is not None:
        failure = Blame(tip.name, node_path(root, tip), forced_reason, sim_time, kind="run")
    elif not ok:
        failure = blame(root, sim_time)
    result = RunResult(
        status="SUCCESS" if ok else "FAILURE",
        sim_time=sim_time,
        wall_time=time.perf_counter() - start_wall,
        ticks=ticks,
        failure=failure,
        stopped_by=stopped_by,
        commands_left_after_halt=left,
        seed=seed,
    )
    if watch is not None:
        watch.finish(result.to_json())
        result.warnings.extend(watch.errors)
    return result
