"""The result of a programming session as a task spec (thesis ch. 4, Fig. 4.1: the HITL task translated back to the
offline programming domain): pick the chosen connector, carry it along the taught path and insert it, as the cell's
``place_connector`` does with vision (the stereo pair measures the housing in the gripper) and touch. The file opens with comments naming the session, the operator and
the time, so a program can be traced to who taught it."""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

from tactree.cell import Cell, shipped_cells
from tactree.errors import SkillFailure

__all__ = ["program_text", "cell_reference"]


def cell_reference(cell: Cell, spec: Path) -> str:
    """How a spec written at ``spec`` names ``cell``: a shipped cell by its name, another by its path from the spec's
    folder (which must hold it: a spec may not reach outside its folder)."""
    source = Path(cell.source).resolve()
    if shipped_cells().get(source.stem) == source:
        return source.stem
    folder = spec.resolve().parent
    try:
        return source.relative_to(folder).as_posix()
    except ValueError:
        raise SkillFailure(f"the program {spec} cannot name its cell {source}: write it in the cell file's folder or above it") from None


def program_text(*, connector: str, path: list[tuple[float, float, float]], cell_ref: str, session: str, operator: str,
                 took: float, commands: int, trainings: dict[str, int], when: _dt.datetime | None = None) -> str:
    """The task spec of a session that chose ``connector`` and taught the carry ``path`` [m]."""
    stamp = (when or _dt.datetime.now(_dt.UTC)).strftime("%Y-%m-%d %H:%M UTC")
    via = ", ".join(f"[{x:.4f}, {y:.4f}, {z:.4f}]" for x, y, z in path)
    retrained = ", ".join(f"{k} {n}" for k, n in trainings.items())
    return (
        f"# Programmed by a human-in-the-loop session (thesis ch. 4): spec `{session}`, {operator}, {stamp},\n"
        f"# {took:.1f} s of run time. State 1 chose {connector} after {commands} commands; State 3 taught the carry.\n"
        f"# Decoder trainings: {retrained}.\n"
        "tactree: 1\n"
        f"name: programmed-{connector.lower()}\n"
        f"cell: {cell_ref}\n"
        "\n"
        "tree:\n"
        "  sequence:\n"
        "    - skill: place_connector\n"
        f"      name: Place {connector} connector\n"
        f"      connector: {connector}\n"
        f"      via: [{via}]\n"
        "      vision: true\n"
        "      vel_max: 0.01\n"
        "      indicator_threshold: 0.20\n"
        "      timeout: 90s\n"
    )
