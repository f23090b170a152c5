"""The tick loop: tick, step the world, repeat; stop and halt cleanly.

In simulation (``realtime=False``) each tick advances the backend by one
period ``1 / rate`` of simulated time, as fast as the CPU allows, and waits
for planner computations before each step (they take no simulated time), so
a run is deterministic. On a real cell (``realtime=True``) ticks are paced by wall
time. However the run ends — SUCCESS, FAILURE, the time limit, Ctrl-C or an
error — the tree is halted (every running node's ``terminate`` stops what it
started) and then every actuator is stopped. Each run also records whether
its ``recovery: true`` nodes ran and succeeded, how each child of the
root ended and the peak wrist force each leaf saw, which campaigns
(:mod:`~tactree.campaigns.run`) add up.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

import py_trees

from tactree.backend import Arm, Backend
from tactree.errors import TactreeError, WorldLost
from tactree.trees import workers
from tactree.trees.blame import Blame, blame, node_path
from tactree.trees.model import LEAVES

__all__ = ["RunResult", "TickWatch", "StoppedBy", "run_tree"]

Status = py_trees.common.Status
Outcome = Literal["SUCCESS", "FAILURE"]
GroupStatus = Literal["SUCCESS", "FAILURE", "NOT_RUN"]
StoppedBy = Literal["tree", "time limit", "interrupt", "world lost"]
"""What ended a run: the tree itself (its root SUCCESS or FAILURE), the run-time limit, Ctrl-C, or a world that
stopped answering (:class:`~tactree.errors.WorldLost`)."""
Behaviour = py_trees.behaviour.Behaviour
PATH_SEPARATOR = " › "
"""How a node path is written in JSON (as :meth:`Blame.to_json` writes ``failure.path``)."""


class TickWatch(Protocol):
    """What sees every tick of a run: the run log and the live views (:class:`~tactree.logs.run_watch.RunWatch`)."""

    errors: list[str]
    """Problems that did not stop the run (an observer that failed and was dropped)."""

    def start(self) -> None: ...
    def after_tick(self, tick: int) -> None: ...
    def finish(self, result: dict[str, Any] | None) -> None:
        """The run is over: ``result`` as ``tactree run --json`` writes it, ``None`` if the run broke off."""
        ...


class _Tally:
    """Watches the recovery nodes and the root's direct children over a run.

    They are collected once; after each tick only their statuses are read
    (a node counts as run when it is seen not INVALID after a tick, so one
    started and halted within the same tick, by a parallel that ended there,
    is missed). A node is watched at its outermost behaviour (with its
    decorators), the status the run log and the viewers give it; a recovery
    is named by the path blame would give its own behaviour.
    """

    def __init__(self, root: Behaviour) -> None:
        self.root = root
        outer, inner = _spec_behaviours(root)
        outer = {k: b for k, b in outer.items() if b.tactree_spec.recovery}  # type: ignore[attr-defined]
        self.recovery_names = _unique(PATH_SEPARATOR.join(node_path(root, inner.get(k, b))) for k, b in outer.items())
        composite = root
        while isinstance(composite, py_trees.decorators.Decorator):
            composite = composite.decorated
        self.groups = list(composite.children) or [root]
        self.group_names = _unique(_label(b) for b in self.groups)
        self.nodes = [*outer.values(), *self.groups]
        self.ran = [False] * len(self.nodes)
        self.succeeded = [False] * len(self.nodes)

    def after_tick(self) -> None:
        for i, b in enumerate(self.nodes):
            status = b.status
            if status is not Status.INVALID:
                self.ran[i] = True
                if status is Status.SUCCESS:
                    self.succeeded[i] = True

    def recoveries(self) -> dict[str, dict[str, bool]]:
        return {name: {"ran": self.ran[i], "succeeded": self.succeeded[i]} for i, name in enumerate(self.recovery_names)}

    def final_groups(self) -> dict[str, GroupStatus]:
        """Each group's end (read before the tree is halted): started but not finished counts as FAILURE."""
        first = len(self.recovery_names)
        out: dict[str, GroupStatus] = {}
        for i, (name, b) in enumerate(zip(self.group_names, self.groups, strict=True)):
            if b.status is Status.SUCCESS:
                out[name] = "SUCCESS"
            else:
                out[name] = "FAILURE" if self.ran[first + i] or b.status is not Status.INVALID else "NOT_RUN"
        return out

    def final_metrics(self) -> dict[str, dict[str, float]]:
        """The figures each skill of the tree measured in its last run, by label (repeats numbered)."""
        skills = [b for b in self.root.iterate() if getattr(b, "metrics", None)]
        return {name: dict(b.metrics) for name, b in zip(_unique(_label(b) for b in skills), skills, strict=True)}

    def final_messages(self) -> dict[str, str]:
        """Each group's last message (read before the tree is halted): a skill's report of what it did (a grasp's
        completion time, overshoot, effort …) or why it failed; empty for a group that never ran."""
        return {name: str(b.feedback_message or "") for name, b in zip(self.group_names, self.groups, strict=True)}


def _spec_behaviours(root: Behaviour) -> tuple[dict[int, Behaviour], dict[int, Behaviour]]:
    """Per spec node of the tree under ``root`` (by ``id`` of its :class:`NodeSpec`, leaves in the tree's order): its
    outermost behaviour (with its decorators and guards) and its own one (role ``node``)."""
    outer: dict[int, Behaviour] = {}
    inner: dict[int, Behaviour] = {}
    for b in root.iterate():  # children before parents: the last behaviour of a spec node is its outermost
        spec = getattr(b, "tactree_spec", None)
        if spec is not None:
            outer[id(spec)] = b
            if b.tactree_role == "node":  # type: ignore[attr-defined]
                inner[id(spec)] = b
    return outer, inner


class _PeakForces:
    """The peak wrist force norm [N] of each arm over the ticks each leaf (skill, condition, planner) was active.

    After each tick every arm's wrist is read once (:attr:`Wrench.force_norm`)
    and the reading goes to each leaf that was active on that tick: its
    outermost behaviour is RUNNING after the tick, or it ended on the tick
    (its status changed to SUCCESS or FAILURE, or from RUNNING to INVALID:
    halted). The tick's reading is what the leaf's guards saw on it, since the
    world steps only between ticks. A leaf re-ticked to the same finished
    status on consecutive ticks (a condition polled in a reactive sequence)
    is credited only on the first of them.
    """

    def __init__(self, root: Behaviour, arms: Mapping[str, Arm]) -> None:
        outer, _ = _spec_behaviours(root)
        self.leaves = [b for b in outer.values() if b.tactree_spec.kind in LEAVES]  # type: ignore[attr-defined]
        self.names = _unique(_label(b) for b in self.leaves)
        self.arms = list(arms.items())
        self._last = [Status.INVALID] * len(self.leaves)
        self._peaks: list[list[float] | None] = [None] * len(self.leaves)
        self._active_at = [0] * len(self.leaves)
        self._tick = 0

    def after_tick(self) -> None:
        self._tick += 1
        forces: list[float] | None = None
        last, running, invalid = self._last, Status.RUNNING, Status.INVALID
        for i, b in enumerate(self.leaves):
            status, was = b.status, last[i]
            if status is running or (status is not was and (status is not invalid or was is running)):
                if forces is None:
                    forces = [arm.wrench().force_norm for _, arm in self.arms]
                peaks = self._peaks[i]
                if peaks is None:
                    self._peaks[i] = list(forces)
                else:
                    for k, f in enumerate(forces):
                        if f > peaks[k]:
                            peaks[k] = f
                self._active_at[i] = self._tick
            last[i] = status

    def peaks(self) -> dict[str, dict[str, float]]:
        """Per leaf that was ever active (by label, repeats numbered): each arm's peak [N]; empty without arms."""
        if not self.arms:
            return {}
        return {name: {arm: f for (arm, _), f in zip(self.arms, peaks, strict=True)}
                for name, peaks in zip(self.names, self._peaks, strict=True) if peaks is not None}

    def guard_stopped(self, failure: Blame | None) -> list[str]:
        """If a guard ended the run (``failure`` has a failed hold guard or condition; a ``pre:`` or ``post:`` guard
        judges before or after a node runs, and stops no motion): the leaves active on the last tick that did not
        succeed on it (failed, or halted)."""
        if failure is None or not any(not g.ok and not g.name.startswith(("pre:", "post:")) for g in failure.guards):
            return []
        return [name for name, at, status in zip(self.names, self._active_at, self._last, strict=True)
                if at == self._tick and status is not Status.SUCCESS]


def _label(b: Behaviour) -> str:
    spec = getattr(b, "tactree_spec", None)
    return spec.label() if spec is not None else b.name


def _unique(names: Iterable[str]) -> list[str]:
    """``names`` with repeats numbered (``wait``, ``wait (2)``), so each can be a JSON key."""
    out: list[str] = []
    for name in names:
        key, n = name, 1
        while key in out:
            n += 1
            key = f"{name} ({n})"
        out.append(key)
    return out


@dataclass
class RunResult:
    """What a run produced; :meth:`to_json` is the ``--json`` file of ``tactree run``."""

    status: Outcome
    sim_time: float
    wall_time: float
    ticks: int
    failure: Blame | None
    stopped_by: StoppedBy
    commands_left_after_halt: int
    seed: int | None = None
    warnings: list[str] = field(default_factory=list)
    """Problems that did not stop the run (e.g. a log that could not be written)."""
    recoveries: dict[str, dict[str, bool]] = field(default_factory=dict)
    """Per ``recovery: true`` node (by its blame path): ``{"ran", "succeeded"}``."""
    groups: dict[str, GroupStatus] = field(default_factory=dict)
    """Per direct child of the root composite (by label): how it ended."""
    outcomes: dict[str, str] = field(default_factory=dict)
    """Per direct child of the root composite (by label): its last message."""
    metrics: dict[str, dict[str, float]] = field(default_factory=dict)
    """Per skill that measured any (by label): the figures of its last run (:attr:`SkillBehaviour.metrics`)."""
    peak_forces: dict[str, dict[str, float]] = field(default_factory=dict)
    """Per leaf node that ran (skill, condition, planner; by label, repeats numbered): each arm's peak wrist force
    norm [N] over the ticks it was running or ended on."""
    guard_stopped: list[str] = field(default_factory=list)
    """The leaves (labels as in :attr:`peak_forces`) that a guard stopped: in a run that a failed hold guard or
    condition ended (its :attr:`failure`), those that were running on the last tick and did not succeed on it."""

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
            "recoveries": self.recoveries,
            "groups": self.groups,
            "outcomes": self.outcomes,
            "metrics": self.metrics,
            "peak_forces": self.peak_forces,
            "guard_stopped": self.guard_stopped,
        }


def run_tree(
    root: py_trees.behaviour.Behaviour,
    backend: Backend,
    rate: float = 50.0,
    max_time: float | None = None,
    realtime: bool = False,
    on_tick: Callable[[py_trees.behaviour.Behaviour, int], None] | None = None,
    seed: int | None = None,
    watch: TickWatch | None = None,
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
        raise TactreeError(f"tick rate must be positive, not {rate:g} Hz")
    period = 1.0 / rate
    tree = py_trees.trees.BehaviourTree(root)
    start_wall = time.perf_counter()
    ticks = 0
    stopped_by: StoppedBy = "tree"
    forced_reason: str | None = None
    wall_per_tick = period if realtime else (period / pace if pace else 0.0)
    tally = _Tally(root)
    peaks = _PeakForces(root, backend.arms)
    try:
        # py_trees enforces a setup timeout with a signal, which only the main thread may install
        main = threading.current_thread() is threading.main_thread()
        tree.setup(timeout=15.0 if main else py_trees.common.Duration.INFINITE)
        if watch is not None:
            watch.start()
        while True:
            tree.tick()
            ticks += 1
            tally.after_tick()
            peaks.after_tick()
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
    except WorldLost as exc:
        stopped_by, forced_reason = "world lost", str(exc)
    except BaseException:
        if watch is not None:
            watch.finish(None)  # close the log and the views on an internal error too
        raise
    finally:
        final = root.status
        sim_time = backend.clock.now()
        tip = root.tip() or root
        groups, outcomes, metrics = tally.final_groups(), tally.final_messages(), tally.final_metrics()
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
        recoveries=tally.recoveries(),
        groups=groups,
        outcomes=outcomes,
        metrics=metrics,
        peak_forces=peaks.peaks(),
        guard_stopped=peaks.guard_stopped(failure),
    )
    if watch is not None:
        watch.finish(result.to_json())
        result.warnings.extend(watch.errors)
    return result
