"""tactree: behaviour-tree task orchestration for contact-rich manipulation.

The Python API has the powers of the CLI::

    spec = tactree.load("task_specs/fig3_14_lu11.yaml")   # validate (raises SpecError)
    root = tactree.compile(spec, backend)                 # py_trees behaviour tree
    result = tactree.run(spec, backend="dryrun")           # tick it to the end

Campaigns of randomized trials (``tactree bench``) are
:func:`tactree.trees.campaign.run_campaign`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import py_trees

from tactree.backend import Backend
from tactree.context import BLACKBOARD_NAMESPACE, RunContext
from tactree.errors import BackendError, RegistryError, SkillFailure, SpecError, TactreeError
from tactree.registry import Registry, default_registry
from tactree.trees.model import Spec
from tactree.trees.runner import RunResult

if TYPE_CHECKING:
    from tactree.trees.source import Located
    from tactree.trees.watch import RunObserver

__version__ = "0.1.0"
__all__ = [
    "load",
    "load_faults",
    "compile",
    "run",
    "clear_blackboard",
    "Spec",
    "RunResult",
    "Registry",
    "default_registry",
    "TactreeError",
    "SpecError",
    "RegistryError",
    "BackendError",
    "SkillFailure",
    "__version__",
]


def load(path: str | Path, registry: Registry | None = None, overrides: Mapping[str, str] | None = None) -> Spec:
    """Load and validate a spec file, ``overrides`` replacing values of its ``vars:`` (``tactree run --var``);
    raises :class:`SpecError` listing every problem."""
    from tactree.trees.loader import load_spec

    return load_spec(path, registry, overrides)


def load_faults(path: str | Path) -> Located | None:
    """Read a faults file (what ``tactree run --faults`` takes) for :func:`run`'s ``faults``.

    It replaces the spec's ``faults:`` block; the backend checks it against
    its schema when it is created. Unreadable YAML raises :class:`SpecError`.
    """
    from tactree.trees.diagnostics import Diagnostics
    from tactree.trees.source import load_yaml

    diags = Diagnostics()
    block = load_yaml(Path(path), diags)
    diags.raise_if_any()
    return block


def compile(spec: Spec, backend: Backend) -> py_trees.behaviour.Behaviour:  # noqa: A001 - the API name the issue asks for
    """Build the py_trees tree of ``spec`` acting through ``backend``."""
    from tactree.trees.compile import compile_node

    return compile_node(spec.tree, RunContext(backend))


def clear_blackboard() -> None:
    """Forget every ``/tactree`` blackboard key (done before each run)."""
    storage = py_trees.blackboard.Blackboard.storage
    for key in [k for k in storage if k.startswith(BLACKBOARD_NAMESPACE + "/")]:
        del storage[key]


def run(
    spec: Spec | str | Path,
    backend: Backend | str = "sim",
    seed: int | None = None,
    rate: float = 50.0,
    max_time: float | None = None,
    log: str | Path | None = None,
    observers: Sequence[RunObserver] = (),
    pace: float | None = None,
    sensor_rate: float = 50.0,
    faults: Located | None = None,
) -> RunResult:
    """Load (if given a path), compile and run a spec to its end; the backend is closed afterwards.

    ``log`` writes the run to an MCAP file (:mod:`tactree.trees.runlog`);
    ``observers`` (live views) see every tick; ``pace`` slows a simulated run
    to that multiple of real time; ``sensor_rate`` [Hz] is how often the
    sensors are logged (at most once a tick); ``faults`` (a parsed YAML
    mapping) replaces the spec's ``faults:`` block when a backend is created here.
    """
    from tactree.backends import create_backend
    from tactree.trees.runlog import McapRunLog
    from tactree.trees.runner import run_tree
    from tactree.trees.watch import RunWatch

    loaded = spec if isinstance(spec, Spec) else load(spec)
    world = create_backend(backend, loaded, seed, faults) if isinstance(backend, str) else backend
    clear_blackboard()
    try:
        root = compile(loaded, world)
        watchers = [*observers, *([McapRunLog(log)] if log is not None else [])]
        try:
            watch = RunWatch(loaded, root, world, watchers, rate=rate, seed=seed, sensor_period=1.0 / sensor_rate) if watchers else None
        except BaseException:
            for o in watchers:
                with contextlib.suppress(Exception):
                    o.finish(None)
            raise
        return run_tree(root, world, rate=rate, max_time=max_time, seed=seed, watch=watch, pace=pace)
    finally:
        world.close()
