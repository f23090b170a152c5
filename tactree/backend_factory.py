"""Build the world a spec runs in, by backend name: ``dryrun``, ``sim`` (MuJoCo) or ``ros2`` (a cell over ROS 2, simulated
by ``tactree serve`` or real; the faults of a ``sim`` block go to a simulated one)."""

from __future__ import annotations

import enum

from tactree.backend import Backend
from tactree.diagnostics import Diagnostics
from tactree.errors import BackendError
from tactree.faults import DryrunFaults, FaultsBlock, SimFaults
from tactree.trees.model import Spec

__all__ = ["BackendName", "SimulatedBackend", "DEFAULT_BACKEND", "create_backend"]


class BackendName(enum.StrEnum):
    """The backends a spec can run on."""

    dryrun = "dryrun"
    sim = "sim"
    ros2 = "ros2"


class SimulatedBackend(enum.StrEnum):
    """The backends whose world is simulated, so that a campaign can run many trials of it side by side."""

    sim = "sim"
    dryrun = "dryrun"


DEFAULT_BACKEND = BackendName.sim
"""The MuJoCo harness cell; ``dryrun`` is the light kinematic world for tree-logic tests."""


def create_backend(name: BackendName | str, spec: Spec, seed: int | None = None, faults: FaultsBlock | None = None) -> Backend:
    """A fresh backend for ``spec``'s cell with faults applied: ``faults`` (a ``--faults`` file) over the spec's, over
    the cell's. A block written for another backend is an error at its position."""
    try:
        backend = BackendName(name)
    except ValueError:
        raise BackendError(f"unknown backend `{name}`; choose one of {', '.join(b.value for b in BackendName)}") from None
    block = faults if faults is not None else spec.faults
    if spec.cell.hand is not None and backend is not BackendName.ros2:
        return _own_world_backend("hand", backend, spec, seed)
    if spec.cell.cords and spec.cell.board is None:
        return _own_world_backend("cord", backend, spec, seed)
    if backend is BackendName.dryrun:
        from tactree.sim.dryrun import DryrunBackend

        return DryrunBackend(spec.cell, _for(BackendName.dryrun, block, DryrunFaults) or DryrunFaults())
    if backend is BackendName.sim:
        try:
            from tactree.sim.backend import SimBackend
        except Exception as exc:  # MuJoCo missing, or its GL backend (MUJOCO_GL) unusable
            raise BackendError(f"backend `sim` needs MuJoCo: {exc}") from exc
        return SimBackend(spec.cell, _for(BackendName.sim, block, SimFaults), seed)
    try:
        from tactree.ros2.backend import Ros2Backend
    except ImportError as exc:
        from tactree.ros2 import missing_ros2

        raise missing_ros2("backend `ros2`", exc) from exc
    return Ros2Backend(spec.cell, seed, _for(BackendName.sim, block, SimFaults))  # type: ignore[arg-type]


def _own_world_backend(kind: str, backend: BackendName, spec: Spec, seed: int | None) -> Backend:
    """The backend of a hand cell (ch. 5–6) or a cord cell (ch. 2): only ``sim`` simulates them (their specs take no
    faults, :func:`~tactree.faults.check_faults`)."""
    what = {"hand": "its hand and operator", "cord": "its arm and cords"}[kind]
    if backend is not BackendName.sim:
        raise BackendError(f"cell `{spec.cell.name}` is a {kind} cell: only backend `sim` simulates {what}")
    if kind == "hand":
        from tactree.sim.hand_backend import HandBackend

        return HandBackend(spec.cell, seed)  # type: ignore[return-value]
    from tactree.sim.cord_backend import CordBackend

    return CordBackend(spec.cell, seed)  # type: ignore[return-value]


def _for(backend: BackendName, block: FaultsBlock | None, model: type[SimFaults] | type[DryrunFaults]) -> SimFaults | DryrunFaults | None:
    """The faults of ``block`` if it is written for ``backend``; a block for the other backend is an error at its
    position, naming the fields this backend takes."""
    if block is None:
        return None
    if block.backend != backend.value:
        diags = Diagnostics()
        fields = ", ".join(f"`{f}`" for f in model.model_fields)
        diags.error(block.loc, "faults", f"this block is written for the `{block.backend}` backend; `{backend.value}` takes {fields}")
        diags.raise_if_any()
    return block.faults
