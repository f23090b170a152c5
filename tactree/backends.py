"""Create a backend by name: ``dryrun``, ``sim`` (MuJoCo) or ``ros2``."""

from __future__ import annotations

from typing import Literal

from tactree.backend import Backend
from tactree.errors import BackendError
from tactree.trees.diagnostics import Diagnostics
from tactree.trees.model import Spec
from tactree.trees.modelcheck import validate_located

__all__ = ["BACKENDS", "BackendName", "DEFAULT_BACKEND", "create_backend"]

BackendName = Literal["dryrun", "sim", "ros2"]
BACKENDS: tuple[BackendName, ...] = ("dryrun", "sim", "ros2")
DEFAULT_BACKEND: BackendName = "dryrun"
"""The best backend this release ships; becomes ``sim`` once the MuJoCo backend lands."""


def create_backend(name: str, spec: Spec, seed: int | None = None) -> Backend:
    """A fresh backend for ``spec``'s cell, with the spec's ``faults:`` applied."""
    if name == "dryrun":
        from tactree.sim.dryrun import DryrunBackend, DryrunFaults

        faults = DryrunFaults()
        if spec.faults is not None:
            diags = Diagnostics()
            checked = validate_located(DryrunFaults, spec.faults, diags, "faults")
            diags.raise_if_any()
            faults = checked or faults
        return DryrunBackend(spec.cell, faults)
    if name == "sim":
        raise BackendError("backend `sim`: the MuJoCo simulation backend is not in this release yet; use `--backend dryrun`")
    if name == "ros2":
        try:
            import rclpy  # noqa: F401
        except ImportError as exc:
            raise BackendError("backend `ros2` needs ROS 2 Jazzy's `rclpy`, which is not installed here") from exc
        raise BackendError("backend `ros2`: the ROS 2 mapping of the backend interface is not in this release yet")
    raise BackendError(f"unknown backend `{name}`; choose one of {', '.join(BACKENDS)}")
