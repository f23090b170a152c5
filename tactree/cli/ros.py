"""``tactree serve``: the simulated cell as ROS 2 nodes, for ``tactree run --backend ros2``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from tactree.cli.common import app, guarded
from tactree.cli.runs import FaultsOption
from tactree.errors import BackendError

__all__ = ["serve_cell", "REALTIME_STEP"]


@app.command("serve")
def serve_cell(
    cell: Annotated[Path, typer.Argument(help="cell file (e.g. task_specs/cells/harness_3branch.yaml)")],
    faults: FaultsOption = None,
    seed: Annotated[int, typer.Option("--seed", help="seed of the fault draw (a run's ResetWorld replaces it)")] = 0,
    realtime: Annotated[bool, typer.Option("--realtime", help="run on a wall-clock timer with no lock-step, as a real cell does")] = False,
) -> None:
    """Serve a simulated cell over ROS 2 (Jazzy) until Ctrl-C: its sensors, /clock, FollowJointTrajectory and
    GripperCommand actions per arm, and the lock-step, reset and fault-draw services."""
    guarded(lambda: _serve(cell, faults, seed, REALTIME_STEP if realtime else None))


REALTIME_STEP = 0.004
"""How much physics a ``--realtime`` cell steps at each tick of its wall-clock timer [s] (the harness cell's time step)."""


def _serve(path: Path, faults: Path | None, seed: int, realtime: float | None) -> None:
    from tactree.api import load_faults
    from tactree.cell import load_cell
    from tactree.diagnostics import Diagnostics
    from tactree.faults import SimFaults

    diags = Diagnostics()
    cell = load_cell(path, diags)
    diags.raise_if_any()
    assert cell is not None
    block = load_faults(faults, cell) if faults is not None else None
    if block is not None and not isinstance(block.faults, SimFaults):
        raise BackendError(f"{faults}: `tactree serve` simulates the cell; its faults block must be written for `sim`")
    if cell.board is None and cell.hand is None:
        raise BackendError(f"{path}: `tactree serve` serves harness and hand cells; `{cell.name}` is a cord cell")
    try:
        from tactree.ros2.bridge import serve
    except ImportError as exc:
        from tactree.ros2 import missing_ros2

        raise missing_ros2("`tactree serve`", exc) from exc
    serve(cell, block.faults if block is not None else None, seed, realtime)  # type: ignore[arg-type]
