"""Create a backend by name: ``dryrun``, ``sim`` (MuJoCo) or ``ros2``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, TypeVar

from pydantic import BaseModel

from tactree.backend import Backend
from tactree.errors import BackendError
from tactree.trees.diagnostics import Diagnostics
from tactree.trees.model import Spec
from tactree.trees.modelcheck import validate_located
from tactree.trees.source import Located

__all__ = ["BACKENDS", "BackendName", "DEFAULT_BACKEND", "create_backend"]

if TYPE_CHECKING:
    from tactree.sim.faults import SimFaults

M = TypeVar("M", bound=BaseModel)
BackendName = Literal["dryrun", "sim", "ros2"]
BACKENDS: tuple[BackendName, ...] = ("dryrun", "sim", "ros2")
DEFAULT_BACKEND: BackendName = "sim"
"""The MuJoCo harness cell; ``dryrun`` is the light kinematic world for tree-logic tests."""


def create_backend(name: str, spec: Spec, seed: int | None = None, faults: Located | None = None) -> Backend:
    """A fresh backend for ``spec``'s cell with faults applied: ``faults`` (a ``--faults`` file) over the spec's, over the cell's."""
    block = faults if faults is not None else spec.faults
    if spec.cell.hand is not None:
        return _own_world_backend("hand", name, spec, seed, block)
    if spec.cell.cords and spec.cell.board is None:
        return _own_world_backend("cord", name, spec, seed, block)
    if name == "dryrun":
        from tactree.sim.dryrun import DryrunBackend, DryrunFaults

        return DryrunBackend(spec.cell, _checked(DryrunFaults, block) or DryrunFaults())
    if name == "sim":
        try:
            from tactree.sim.backend import SimBackend
        except Exception as exc:  # MuJoCo missing, or its GL backend (MUJOCO_GL) unusable
            raise BackendError(f"backend `sim` needs MuJoCo: {exc}") from exc
        from tactree.sim.faults import SimFaults

        sim_faults = _checked(SimFaults, block)
        _check_shift_targets(spec.cell.shift_targets(), sim_faults, block)
        return SimBackend(spec.cell, sim_faults, seed)
    if name == "ros2":
        try:
            import rclpy  # noqa: F401
        except ImportError as exc:
            raise BackendError("backend `ros2` needs ROS 2 Jazzy's `rclpy`, which is not installed here") from exc
        raise BackendError("backend `ros2`: the ROS 2 mapping of the backend interface is not in this release yet")
    raise BackendError(f"unknown backend `{name}`; choose one of {', '.join(BACKENDS)}")


def _own_world_backend(kind: str, name: str, spec: Spec, seed: int | None, block: Located | None) -> Backend:
    """The backend of a hand cell (ch. 5–6) or a cord cell (ch. 2): only ``sim`` simulates them, and they take no
    faults yet."""
    what = {"hand": "its hand and operator", "cord": "its arm and cords"}[kind]
    if name != "sim":
        raise BackendError(f"cell `{spec.cell.name}` is a {kind} cell: only backend `sim` simulates {what}")
    if block is not None:
        raise BackendError(f"cell `{spec.cell.name}` is a {kind} cell, which takes no `faults` yet")
    if kind == "hand":
        from tactree.sim.hand_backend import HandBackend

        return HandBackend(spec.cell, seed)  # type: ignore[return-value]
    from tactree.sim.cord_backend import CordBackend

    return CordBackend(spec.cell, seed)  # type: ignore[return-value]


def _check_shift_targets(known: set[str], faults: SimFaults | None, block: Located | None) -> None:
    """``faults.shift`` may only name ``known`` bodies; an unknown one is an error at its key in ``block``."""
    if faults is None or block is None:
        return
    diags = Diagnostics()
    shift = block.value.get("shift") if block.is_map else None
    for name in faults.shift:
        if name not in known:
            where = shift.key_locs.get(name, shift.loc) if isinstance(shift, Located) else block.loc
            diags.error(where, "faults.shift", f"the cell has no holder, clip or branch `{name}`")
    diags.raise_if_any()


def _checked(model: type[M], block: Located | None) -> M | None:
    """Validate a ``faults:`` block against the backend's schema; errors carry the block's file:line:col."""
    if block is None:
        return None
    diags = Diagnostics()
    checked = validate_located(model, block, diags, "faults")
    diags.raise_if_any()
    return checked
