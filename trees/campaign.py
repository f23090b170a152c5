"""Campaigns (``tactree bench``): one spec run as many randomized trials, in parallel through Ray.

Trial ``i`` runs with seed ``seed + i``, so the simulation draws fresh faults
from the spec's (or ``--faults``) block for each trial, and writes its own
run log (``OUT_DIR/trial-007-s7.mcap``) for ``tactree replay`` and ``blame``.
Each trial is one Ray task of one CPU that is sent only paths and plain data
(:class:`TrialJob`) and loads the spec itself, so a campaign runs the same on
a local Ray (started for the campaign and shut down after it) and on a
cluster it joins (``address``; the spec, faults file and output folder must
then be at the same absolute paths on every node).
"""

from __future__ import annotations

import logging
import math
import os
import re
import socket
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rich.console import Console, Group
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

import tactree
from tactree.backends import create_backend
from tactree.errors import TactreeError, failure_reason
from tactree.trees.ablate import ablate_recovery

__all__ = ["CAMPAIGN_BACKENDS", "TrialJob", "Trial", "CampaignResult", "run_trial", "run_campaign", "default_out_dir", "wilson_interval",
           "reason_pattern"]

CAMPAIGN_BACKENDS = ("sim", "dryrun")
OBJECT_STORE_BYTES = 200 * 1024 * 1024
"""A trial sends back a few kB of JSON: a local Ray needs little shared memory."""


@dataclass(frozen=True)
class TrialJob:
    """What a worker is sent for one trial: paths (absolute) and plain values, nothing of py_trees."""

    trial: int
    seed: int
    spec: str
    backend: str
    log: str
    faults: str | None = None
    ablate: bool = False


@dataclass(frozen=True)
class Trial:
    """One finished trial as the driver saw it; times in seconds."""

    trial: int
    seed: int
    status: str
    sim_time: float
    wall_time: float
    log: str
    overhead: float
    """Ray's share of this trial: from submitting its task to holding its result, minus the
    time the task's function ran in the worker (loading the spec, building the world, the
    run and its log). It covers scheduling, worker start-up or reuse and shipping the job
    and the result. No trial queues for a CPU (at most ``workers`` are in flight; on a
    joined cluster with fewer free CPUs than that, the queueing counts here too), and each
    of the two spans is read on one machine's clock, so it holds across machines."""
    failure: dict[str, Any] | None = None
    recoveries: dict[str, dict[str, bool]] = field(default_factory=dict)
    groups: dict[str, str] = field(default_factory=dict)
    truth: dict[str, Any] = field(default_factory=dict)
    """The simulator's ground truth after the run (``sim`` only; see :meth:`~tactree.sim.truth.GroundTruth.audit`)."""

    @classmethod
    def from_reply(cls, job: TrialJob, reply: dict[str, Any], round_trip: float) -> Trial:
        """The driver's record of ``job`` from the worker's ``reply`` and the task's ``round_trip`` [s]."""
        r = reply["result"]
        return cls(job.trial, job.seed, r["status"], r.get("sim_time", 0.0), r.get("wall_time", 0.0), job.log,
                   max(0.0, round_trip - reply["worker_time"]), r.get("failure"), r.get("recoveries", {}), r.get("groups", {}),
                   r.get("truth", {}))


def wilson_interval(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval of a success rate ``k / n`` (95 % for the default ``z``).

    Unlike the normal approximation it stays inside [0, 1] and is not empty at k = 0 or k = n,
    which matters for the small campaigns a simulation affords.
    """
    if n <= 0:
        return (0.0, 1.0)
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (max(0.0, centre - half), min(1.0, centre + half))


_NUMBER = re.compile(r"(?<![A-Za-z_\d.])[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def reason_pattern(reason: str) -> str:
    """A failure reason with its numbers replaced by ``#`` (names such as ``LU11`` kept), to group alike failures."""
    return _NUMBER.sub("#", reason)


@dataclass
class CampaignResult:
    """The trials of a campaign and what they add up to; :meth:`to_json` is ``tactree bench --json``."""

    spec: str
    backend: str
    seed: int
    workers: int
    ablate: bool
    out_dir: str
    trials: list[Trial]
    wall_time: float

    @property
    def successes(self) -> int:
        return sum(t.status == "SUCCESS" for t in self.trials)

    def groups(self) -> dict[str, dict[str, int]]:
        """Per direct child of the root: in how many trials it ran, and in how many it succeeded."""
        out: dict[str, dict[str, int]] = {}
        for t in self.trials:
            for name, status in t.groups.items():
                row = out.setdefault(name, {"trials": 0, "successes": 0})
                row["trials"] += status != "NOT_RUN"
                row["successes"] += status == "SUCCESS"
        return out

    def recoveries(self) -> dict[str, dict[str, int]]:
        """Per recovery node: in how many trials it ran, succeeded (its branch went on), and rescued the trial
        (it ran, succeeded and the whole trial succeeded)."""
        out: dict[str, dict[str, int]] = {}
        for t in self.trials:
            for name, seen in t.recoveries.items():
                row = out.setdefault(name, {"ran": 0, "succeeded": 0, "rescued": 0})
                row["ran"] += seen["ran"]
                row["succeeded"] += seen["ran"] and seen["succeeded"]
                row["rescued"] += seen["ran"] and seen["succeeded"] and t.status == "SUCCESS"
        return out

    def failures(self) -> list[dict[str, Any]]:
        """One row per failed trial: the failing node's path and the reason."""
        rows = []
        for t in self.trials:
            if t.status != "SUCCESS":
                f = t.failure or {}
                rows.append({"trial": t.trial, "seed": t.seed, "node": f.get("path") or f.get("node", "?"),
                             "reason": f.get("reason", "failed"), "log": t.log})
        return rows

    def failure_groups(self) -> list[dict[str, Any]]:
        """The failures grouped by node and :func:`reason_pattern`, most frequent first, each with one example reason."""
        groups: dict[tuple[str, str], dict[str, Any]] = {}
        for f in self.failures():
            key = (f["node"], reason_pattern(f["reason"]))
            row = groups.setdefault(key, {"node": key[0], "pattern": key[1], "example": f["reason"], "count": 0, "trials": []})
            row["count"] += 1
            row["trials"].append(f["trial"])
        return sorted(groups.values(), key=lambda g: -g["count"])

    def times(self) -> dict[str, float]:
        """Mean and max per trial [s] of run (sim) time, wall time of the run and Ray's overhead."""
        out = {}
        for key, values in (("sim", [t.sim_time for t in self.trials]), ("wall", [t.wall_time for t in self.trials]),
                            ("overhead", [t.overhead for t in self.trials])):
            out[f"{key}_mean"], out[f"{key}_max"] = sum(values) / len(values), max(values)
        return out

    def locked(self) -> dict[str, int]:
        """Ground truth: per connector, in how many trials it ended locked in its holder (``sim`` trials only)."""
        out: dict[str, int] = {}
        for t in self.trials:
            for branch, locked in t.truth.get("connectors_locked", {}).items():
                out[branch] = out.get(branch, 0) + bool(locked)
        return out

    def to_json(self) -> dict[str, Any]:
        n, k = len(self.trials), self.successes
        per_trial = [{"trial": t.trial, "seed": t.seed, "status": t.status, "sim_time": t.sim_time, "wall_time": t.wall_time,
                      "ray_overhead": t.overhead, "log": t.log, "groups": t.groups, "recoveries": t.recoveries, "truth": t.truth}
                     for t in self.trials]
        return {"spec": self.spec, "backend": self.backend, "seed": self.seed, "trials": n, "successes": k, "success_rate": k / n,
                "wilson95": list(wilson_interval(k, n)), "groups": self.groups(), "failures": self.failures(),
                "failure_groups": self.failure_groups(), "recoveries": self.recoveries(), "per_trial": per_trial,
                "locked": self.locked(), "times": self.times(), "wall_time": self.wall_time, "workers": self.workers, "ablate": self.ablate, "out_dir": self.out_dir}

    def summary(self) -> Group:
        """The campaign as rich tables: outcome, groups, failures, recoveries, times."""
        n, k = len(self.trials), self.successes
        lo, hi = wilson_interval(k, n)
        head = Table(title=f"{self.spec} on {self.backend}{' without recovery' if self.ablate else ''}: {n} trials, seeds {self.seed}…"
                           f"{self.seed + n - 1}", title_justify="left", show_header=False)
        head.add_column()
        head.add_column(overflow="fold")  # paths are copied from here: fold them, never cut them short
        head.add_row("end-to-end success", f"{k}/{n} = {k / n:.1%}  (95 % Wilson {lo:.1%} – {hi:.1%})")
        t = self.times()
        head.add_row("per trial, run time", f"mean {t['sim_mean']:.2f} s, max {t['sim_max']:.2f} s")
        head.add_row("per trial, wall time", f"mean {t['wall_mean']:.2f} s, max {t['wall_max']:.2f} s")
        head.add_row("Ray overhead per trial", f"mean {t['overhead_mean']:.3f} s, max {t['overhead_max']:.3f} s")
        head.add_row("campaign wall time", f"{self.wall_time:.1f} s on {self.workers} worker{'s' if self.workers != 1 else ''}")
        head.add_row("logs", self.out_dir)
        parts: list[Table] = [head]
        parts.append(_table("groups (the root's children; of the trials each ran in)", ("group", "succeeded", "rate"),
                            [(g, f"{r['successes']}/{r['trials']}", f"{r['successes'] / r['trials']:.1%}" if r["trials"] else "never ran")
                             for g, r in self.groups().items()]))
        parts.append(_table("failures", ("count", "node", "reason (one example)", "trials"),
                            [(str(g["count"]), g["node"], g["example"], _ids(g["trials"])) for g in self.failure_groups()]))
        parts.append(_table("recoveries", ("node", "ran", "succeeded", "rescued the trial"),
                            [(name, f"{r['ran']}/{n}", str(r["succeeded"]), str(r["rescued"])) for name, r in self.recoveries().items()]))
        if any(t.truth for t in self.trials):
            parts.append(_table("ground truth (the simulator's, never seen by the tree): connectors locked at the end",
                                ("connector", "locked"), [(b, f"{c}/{n}") for b, c in self.locked().items()]))
        return Group(*parts)


def _table(title: str, columns: tuple[str, ...], rows: list[tuple[str, ...]]) -> Table:
    table = Table(title=title, title_justify="left", show_edge=False)
    for c in columns:
        table.add_column(c, overflow="fold")
    for row in rows:
        table.add_row(*row)
    if not rows:
        table.add_row("(none)", *[""] * (len(columns) - 1))
    return table


def _ids(trials: list[int], shown: int = 8) -> str:
    return ", ".join(map(str, trials[:shown])) + (" …" if len(trials) > shown else "")


def run_trial(job: TrialJob) -> dict[str, Any]:
    """Run one trial where it is called (a Ray worker): ``{"result": RunResult JSON, "worker_time": s}``.

    An error that stops the trial (a spec changed on disk meanwhile, a
    simulation that cannot be built) makes it a FAILURE blamed on ``trial``,
    so one broken trial does not lose the campaign.
    """
    start = time.perf_counter()
    try:
        spec = tactree.load(job.spec)
        if job.ablate:
            spec = ablate_recovery(spec)
        faults = tactree.load_faults(job.faults) if job.faults else None
        world = create_backend(job.backend, spec, job.seed, faults)
        result = tactree.run(spec, backend=world, seed=job.seed, log=job.log).to_json()
        truth = getattr(world, "truth", None)
        if truth is not None:  # the simulator's ground truth, for the table only: the tree never saw it
            result["truth"] = truth.audit()
    except Exception as exc:
        result = _broken(failure_reason(exc))
    return {"result": result, "worker_time": time.perf_counter() - start}


def _broken(reason: str) -> dict[str, Any]:
    """The result of a trial that could not run to its end, blamed on ``trial``."""
    return {"status": "FAILURE", "sim_time": 0.0, "wall_time": 0.0, "failure": {"node": "trial", "path": "trial", "reason": reason}}


def default_out_dir(spec_path: Path, runs: Path = Path("runs")) -> Path:
    """A new folder for a campaign's logs: ``runs/<spec>-bench-<date>-<time>[-n]``."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path, n = runs / f"{spec_path.stem}-bench-{stamp}", 1
    while path.exists():
        n += 1
        path = runs / f"{spec_path.stem}-bench-{stamp}-{n}"
    return path


def run_campaign(
    spec_path: str | Path,
    trials: int,
    seed: int = 0,
    workers: int | None = None,
    address: str | None = None,
    faults: str | Path | None = None,
    ablate: bool = False,
    backend: str = "sim",
    out_dir: str | Path | None = None,
    progress: bool = True,
) -> CampaignResult:
    """Run ``trials`` trials of the spec at ``spec_path`` (seeds ``seed`` … ``seed + trials − 1``) through Ray.

    ``workers`` trials run at once (default: every CPU of the local machine,
    or of the cluster at ``address``). ``faults`` is a faults file replacing
    the spec's block, as ``tactree run --faults``; ``ablate`` runs the tree
    without its ``recovery: true`` nodes. The spec, the faults and the
    backend are checked here first (building trial 0's world once), and
    that something listens at ``address``, so bad input is a
    :class:`TactreeError` before any worker starts. A Ray that is
    already initialised in this process is used and left running; otherwise
    a local one is started (or the cluster at ``address`` joined) and shut
    down (left) at the end. ``progress`` draws a progress bar on stderr.
    """
    if trials < 1:
        raise TactreeError(f"a campaign needs at least one trial, not {trials}")
    if workers is not None and workers < 1:
        raise TactreeError(f"a campaign needs at least one worker, not {workers}")
    if backend not in CAMPAIGN_BACKENDS:
        raise TactreeError(f"campaigns run on {' or '.join(CAMPAIGN_BACKENDS)}, not `{backend}`")
    spec_file = Path(spec_path).resolve()
    faults_file = Path(faults).resolve() if faults is not None else None
    spec = tactree.load(spec_path)
    if ablate:
        spec = ablate_recovery(spec)
    create_backend(backend, spec, seed, tactree.load_faults(faults_file) if faults_file else None).close()
    if address:
        _check_listening(address)
    out = Path(out_dir) if out_dir is not None else default_out_dir(spec_file)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise TactreeError(f"{out}: cannot create the campaign folder: {exc.strerror or exc}") from exc
    width = max(3, len(str(trials - 1)))
    jobs = [TrialJob(i, seed + i, str(spec_file), backend, str((out / f"trial-{i:0{width}d}-s{seed + i}.mcap").resolve()),
                     str(faults_file) if faults_file else None, ablate) for i in range(trials)]
    start = time.perf_counter()
    with _ray(workers, address) as slots:
        done = _run_jobs(jobs, min(slots, trials), progress)
    return CampaignResult(spec=str(spec_path), backend=backend, seed=seed, workers=slots, ablate=ablate, out_dir=str(out),
                          trials=sorted(done, key=lambda t: t.trial), wall_time=time.perf_counter() - start)


@contextmanager
def _ray(workers: int | None, address: str | None) -> Iterator[int]:
    """A Ray for the campaign; yields how many trials may run at once."""
    import ray

    if ray.is_initialized():  # the caller's (a test's, a notebook's): use it and leave it up
        yield workers or int(ray.cluster_resources().get("CPU", 1))
        return
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage report (the workers inherit it)
    quiet: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.WARNING}
    try:
        if address:
            ray.init(address=address, **quiet)
        else:  # "local": a fresh instance even where a `ray start` cluster runs on this machine
            ray.init(address="local", num_cpus=workers or os.cpu_count() or 1, include_dashboard=False,
                     object_store_memory=OBJECT_STORE_BYTES, **quiet)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        raise TactreeError(f"cannot start Ray{f' at {address}' if address else ''}: {exc}") from exc
    try:
        yield workers or int(ray.cluster_resources().get("CPU", 1))
    finally:
        ray.shutdown()


def _check_listening(address: str, timeout: float = 5.0) -> None:
    """Fail at once where nothing listens at a ``[ray://]host:port`` address (``ray.init`` would retry for minutes)."""
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit():
        return  # `auto` and the like: Ray resolves them
    try:
        socket.create_connection((host, int(port)), timeout).close()
    except OSError as exc:
        raise TactreeError(f"no Ray cluster answers at {address}: {exc.strerror or exc}") from None


def _run_jobs(jobs: list[TrialJob], slots: int, progress: bool) -> list[Trial]:
    """Keep ``slots`` trials in flight until all are done.

    Never more in flight than free CPUs, so no trial waits in Ray's queue and
    a trial's round trip minus its own time in the worker is Ray's overhead
    (see :attr:`Trial.overhead`).
    """
    import ray

    task = ray.remote(num_cpus=1)(run_trial)
    queue = list(reversed(jobs))
    pending: dict[Any, tuple[TrialJob, float]] = {}
    done: list[Trial] = []
    with Progress(TextColumn("trials"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[ok]} succeeded"),
                  TimeElapsedColumn(), TimeRemainingColumn(), console=Console(stderr=True), disable=not progress) as bar:
        shown = bar.add_task("trials", total=len(jobs), ok=0)
        while queue or pending:
            while queue and len(pending) < slots:
                job = queue.pop()
                pending[task.remote(job)] = (job, time.perf_counter())
            ready, _ = ray.wait(list(pending), num_returns=1)
            job, submitted = pending.pop(ready[0])
            try:
                reply = ray.get(ready[0])
            except ray.exceptions.RayError as exc:  # the worker died (out of memory, killed)
                reply = {"result": _broken(str(exc).splitlines()[0]), "worker_time": 0.0}
            done.append(Trial.from_reply(job, reply, time.perf_counter() - submitted))
            bar.update(shown, advance=1, ok=sum(t.status == "SUCCESS" for t in done))
    return done
