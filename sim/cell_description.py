"""Cell descriptions: the "CAD and component information" of thesis §3.3.7.

A cell file (YAML, ``tactree_cell: 1``) lists the jig board, the connector
types (length ``l``, offset to the first wire ``e``, pitch ``p`` of Eq. 3.5),
the branches with their wires and warehouse slots (Fig. 3.2a), the connector
holders (§3.3.4) and the routing clips (§3.3.5), each with a pose on the
board. Users add a harness variant by writing a new cell file, not Python;
bad files get the same ``file:line:col`` errors as specs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from tactree import task_specs
from tactree.backend import Pose
from tactree.trees.diagnostics import Diagnostics, did_you_mean
from tactree.trees.modelcheck import validate_located
from tactree.trees.source import Located, load_yaml
from tactree.trees.units import AngleDeg, Length

__all__ = ["PoseSpec", "ConnectorType", "Branch", "Holder", "Clip", "Cell", "load_cell", "DEFAULT_CELL"]

DEFAULT_CELL = Path(task_specs.__file__).resolve().parent / "cells" / "harness_3branch.yaml"
"""The thesis's three-branch automotive harness cell (MO6, LU11, LU10)."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PoseSpec(_Strict):
    """A pose on the board: ``xyz`` [m] and ``rpy`` (bare numbers in degrees)."""

    xyz: Annotated[list[Length], Field(min_length=3, max_length=3)]
    rpy: Annotated[list[AngleDeg], Field(min_length=3, max_length=3)] = [0.0, 0.0, 0.0]

    def pose(self) -> Pose:
        return Pose(tuple(self.xyz), tuple(self.rpy))  # type: ignore[arg-type]


class ConnectorType(_Strict):
    """Geometry of a connector housing (Eq. 3.5 symbols in brackets)."""

    poles: Annotated[int, Field(ge=1, le=64)]
    length: Annotated[Length, Field(gt=0, description="housing length along the wire axis [l]")]
    first_wire_offset: Annotated[Length, Field(ge=0, description="offset to the first wire [e]")]
    pitch: Annotated[Length, Field(gt=0, description="wire pitch [p]")]


class Branch(_Strict):
    """A harness branch: a connector with its wires, hung in the warehouse."""

    connector_type: str
    wires: Annotated[int, Field(ge=1, le=64)]
    wire_length: Annotated[Length, Field(gt=0)]
    warehouse: PoseSpec


class Holder(_Strict):
    """A snap-fit connector holder on the board (§3.3.4)."""

    branch: str
    pose: PoseSpec
    insertion_axis: Annotated[list[float], Field(min_length=3, max_length=3)] = [0.0, 0.0, -1.0]
    seat_depth: Annotated[Length, Field(gt=0)] = 0.008


class Clip(_Strict):
    """A routing clip with a V-shaped entry (§3.3.5)."""

    pose: PoseSpec


class Board(_Strict):
    size: Annotated[list[Length], Field(min_length=2, max_length=2)]
    height: Length = 0.0


class Cell(_Strict):
    """A validated cell description."""

    tactree_cell: Literal[1]
    name: str
    board: Board
    connector_types: dict[str, ConnectorType]
    branches: dict[str, Branch]
    holders: dict[str, Holder]
    clips: dict[str, Clip]
    source: str = ""

    def connector(self, branch: str) -> ConnectorType:
        return self.connector_types[self.branches[branch].connector_type]

    def holder_for(self, branch: str) -> Holder:
        """The holder that receives ``branch``'s connector."""
        for holder in self.holders.values():
            if holder.branch == branch:
                return holder
        raise KeyError(f"cell `{self.name}` has no holder for branch `{branch}`")

    def clip_pose(self, clip: str) -> Pose:
        return self.clips[clip].pose.pose()


def load_cell(path: Path, diags: Diagnostics, shown_as: str | None = None) -> Cell | None:
    """Load and validate a cell file; errors go to ``diags``."""
    node = load_yaml(path, diags, shown_as)
    if node is None:
        return None
    if not node.is_map:
        diags.error(node.loc, "", "a cell description must be a mapping with `tactree_cell: 1`")
        return None
    data = node.plain()
    data.setdefault("source", str(path))
    cell = validate_located(Cell, node, diags, "", data=data)
    if cell is not None and not _check_references(cell, node, diags):
        return None
    return cell


def _check_references(cell: Cell, node: Located, diags: Diagnostics) -> bool:
    """Branches must name a known connector type, holders a known branch; errors at the reference."""
    ok = True
    refs = (("branches", "connector_type", cell.connector_types, "connector type"), ("holders", "branch", cell.branches, "branch"))
    for section, key, known, noun in refs:
        for name, entry in node.value[section].value.items():
            ref = entry.value[key]
            if ref.value not in known:
                diags.error(ref.loc, f"{section}.{name}.{key}", f"unknown {noun} `{ref.value}`" + did_you_mean(str(ref.value), known))
                ok = False
    return ok
