"""Uncertainty and faults of the simulated cell: what a ``faults:`` block may say, and one seeded draw of it.

Every field is a magnitude; all zero (the default) is the nominal cell.
Geometric errors (where branches hang, where clips and holders really sit)
are drawn once per run and move the bodies while the cell file keeps the
nominal CAD poses the skills plan with; that is the local pose uncertainty
behind the insertion failures of §3.4.2. Material variations scale wire
stiffness and friction; sensor faults add noise, dead taxels, proximity
dropouts, camera noise and a force/torque bias. A campaign draws a fresh
sample per trial by giving each trial its own seed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from tactree.perception.tactile_indicator import TAXEL_COLS, TAXEL_ROWS
from tactree.trees.units import AngleDeg, Force, LengthMM

if TYPE_CHECKING:
    from tactree.sim.cell_description import Cell

__all__ = ["PoseError", "SimFaults", "FaultSample", "sample_faults"]

TAXELS = TAXEL_ROWS * TAXEL_COLS


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PoseError(_Strict):
    """Zero-mean Gaussian pose error: ``position`` σ per axis in the board plane (bare mm), ``yaw`` σ (bare deg)."""

    position: Annotated[LengthMM, Field(ge=0, le=0.05)] = 0.0
    yaw: Annotated[AngleDeg, Field(ge=0, le=0.5)] = 0.0


class SimFaults(_Strict):
    """The ``faults:`` block of a spec or cell for the ``sim`` backend (all σ unless said otherwise)."""

    branch_pose: PoseError = PoseError()
    """Where each branch really hangs in the warehouse."""
    clip_pose: PoseError = PoseError()
    """Where each clip really sits on the board."""
    holder_pose: PoseError = PoseError()
    """Where each connector holder really sits on the board."""
    wire_stiffness: Annotated[float, Field(ge=0, le=0.9, description="relative σ of each wire's bending stiffness")] = 0.0
    wire_friction: Annotated[float, Field(ge=0, le=0.9, description="relative σ of each wire's friction")] = 0.0
    gripper_friction: Annotated[float, Field(gt=0, le=3, description="multiplier of the finger-pad friction (< 1 slips)")] = 1.0
    tactile_noise: Annotated[float, Field(ge=0, le=1, description="taxel voltage noise [V]")] = 0.0
    dead_taxels: Annotated[int, Field(ge=0, le=TAXELS, description="taxels that read 0 V, chosen at random")] = 0
    proximity_noise: Annotated[LengthMM, Field(ge=0, le=0.05)] = 0.0
    proximity_dropout: Annotated[float, Field(ge=0, le=1, description="chance that a reading is lost")] = 0.0
    camera_noise: Annotated[LengthMM, Field(ge=0, le=0.05, description="depth noise")] = 0.0
    ft_bias: Annotated[Force, Field(ge=0, le=50, description="σ of a constant force bias per arm and axis")] = 0.0
    ft_noise: Annotated[Force, Field(ge=0, le=10, description="force noise per reading and axis")] = 0.0
    shift: dict[str, Annotated[list[float], Field(min_length=3, max_length=3)]] = Field(
        default_factory=dict, description="aimed offsets added to the draw: holder, clip or branch name → [x mm, y mm, yaw deg]")
    """A fault aimed at one body (``holder_LU11: [4, 0, 0]`` moves that holder 4 mm along x), for tests and what-ifs."""


@dataclass(frozen=True)
class FaultSample:
    """One draw of :class:`SimFaults` for a cell: concrete offsets and multipliers."""

    faults: SimFaults
    offsets: dict[str, tuple[np.ndarray, float]] = field(default_factory=dict)
    """Per body name (``branch:NAME``, ``clip:NAME``, ``holder:NAME``): board-plane offset [m] and yaw [rad]."""
    wire_stiffness: dict[str, float] = field(default_factory=dict)
    """Per branch: stiffness multiplier of its wires."""
    wire_friction: dict[str, float] = field(default_factory=dict)
    dead_taxels: tuple[int, ...] = ()
    ft_bias: dict[str, np.ndarray] = field(default_factory=dict)

    def offset(self, key: str) -> tuple[np.ndarray, float]:
        return self.offsets.get(key, (np.zeros(3), 0.0))


def _pose_offset(rng: np.random.Generator, error: PoseError) -> tuple[np.ndarray, float]:
    xy = rng.normal(0.0, error.position, 2) if error.position > 0 else np.zeros(2)
    yaw = float(rng.normal(0.0, error.yaw)) if error.yaw > 0 else 0.0
    return np.array([xy[0], xy[1], 0.0]), yaw


def _multiplier(rng: np.random.Generator, sigma: float) -> float:
    return float(np.clip(rng.normal(1.0, sigma), 0.1, 3.0)) if sigma > 0 else 1.0


def sample_faults(faults: SimFaults, cell: Cell, rng: np.random.Generator) -> FaultSample:
    """Draw every random quantity of ``faults`` for ``cell`` in a fixed order (so a seed fixes the draw).

    Raises ``ValueError`` when ``shift`` names a body the cell does not have.
    """
    offsets: dict[str, tuple[np.ndarray, float]] = {}
    groups = (("branch", cell.branches, faults.branch_pose), ("clip", cell.clips, faults.clip_pose),
              ("holder", cell.holders, faults.holder_pose))
    for prefix, names, error in groups:
        for name in sorted(names):
            offsets[f"{prefix}:{name}"] = _pose_offset(rng, error)
    for name, (dx, dy, dyaw) in faults.shift.items():
        key = next((f"{prefix}:{name}" for prefix, names, _ in groups if name in names), None)
        if key is None:
            known = sorted(cell.shift_targets())
            raise ValueError(f"faults.shift: the cell has no holder, clip or branch `{name}` (known: {', '.join(known)})")
        xy, yaw = offsets[key]
        offsets[key] = (xy + np.array([dx * 1e-3, dy * 1e-3, 0.0]), yaw + np.radians(dyaw))
    stiffness = {b: _multiplier(rng, faults.wire_stiffness) for b in sorted(cell.branches)}
    friction = {b: _multiplier(rng, faults.wire_friction) for b in sorted(cell.branches)}
    dead = tuple(sorted(int(i) for i in rng.choice(TAXELS, size=faults.dead_taxels, replace=False))) if faults.dead_taxels else ()
    bias = {arm: rng.normal(0.0, faults.ft_bias, 3) if faults.ft_bias > 0 else np.zeros(3) for arm in sorted(cell.arms)}
    return FaultSample(faults, offsets, stiffness, friction, dead, bias)
