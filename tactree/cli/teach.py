"""``tactree teach``: programming by demonstration in the simulated PbD cell (thesis §6.3.5)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from tactree.cli.common import app, guarded, out

__all__ = ["teach"]


@app.command()
def teach(
    cell: Annotated[Path, typer.Argument(help="a hand cell with `mount: panda` (the Panda with the tactile gripper)")],
    output: Annotated[Path, typer.Option("-o", "--output", help="folder for model.json, cell.yaml and reproduce.yaml")],
    demos: Annotated[int, typer.Option("--demos", min=2, max=50, help="demonstrations to record")] = 5,
    states: Annotated[int, typer.Option("--states", min=2, max=60, help="states of the motion HMM")] = 30,
    target: Annotated[float, typer.Option("--target", min=0.2, max=3.0, help="grip the teacher sets through the shared autonomy [V]")] = 1.5,
    seed: Annotated[int, typer.Option("--seed", help="first demonstration's seed (and subject)")] = 0,
) -> None:
    """Record kinesthetic demonstrations with a simulated teacher, learn the HMM over motion and grip, and write the
    model, a cell naming it and a spec that reproduces the task with `gmr_motion`."""
    from tactree.cell import load_cell
    from tactree.diagnostics import Diagnostics
    from tactree.experiments.teaching import demonstration_summary, write_lesson
    from tactree.experiments.teaching import teach as run_teach

    def lesson() -> tuple:
        diags = Diagnostics()
        loaded = load_cell(cell, diags)
        diags.raise_if_any()
        assert loaded is not None
        taught = run_teach(loaded, demos, states, target=target, seed=seed)
        return taught, write_lesson(taught, loaded, output)

    taught, paths = guarded(lesson)
    for line in demonstration_summary(taught.demonstrations):
        out.print(line, markup=False)
    notes = taught.model.notes
    out.print(f"model: {states} states on {notes['demonstrations']} aligned demonstrations ({notes['aligned_length'] / notes['rate']:.1f} s), "
              f"log-likelihood {notes['log_likelihood']:.0f}", markup=False)
    for path in paths:
        out.print(f"wrote {path}", markup=False)
