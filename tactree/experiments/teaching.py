"""``tactree teach``: record kinesthetic demonstrations in the PbD cell, learn the motion model, and write what
reproduces it (thesis §6.3.5).

Demonstrations are recorded by :func:`~tactree.experiments.demonstration.record_demonstration` with the cell's
simulated operators in turn (demonstration k by subject k mod the cell's subjects), aligned in time, and the HMM of
Eq. 6.14 is fitted to them (:mod:`tactree.planners.hmm_gmr`). Out come the model file, a copy of the cell naming it
as a motion model, and a spec whose tree is one ``gmr_motion`` reproducing it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from tactree.cell import Cell
from tactree.diagnostics import Diagnostic, Location
from tactree.errors import SpecError
from tactree.experiments.demonstration import TICK, Demonstration, record_demonstration
from tactree.hmm_file import HmmFile, write_hmm_file
from tactree.planners.hmm_gmr import align_demonstrations, train_hmm_gmr
from tactree.sim.operator import draw_subjects

__all__ = ["Lesson", "teach", "write_lesson", "demonstration_summary", "MODEL_NAME"]

MODEL_NAME = "pick_and_place"
"""The name the written cell gives the learned model."""


@dataclass(frozen=True)
class Lesson:
    demonstrations: list[Demonstration]
    model: HmmFile


def teach(cell: Cell, demos: int, states: int, *, target: float = 1.5, seed: int = 0) -> Lesson:
    """Record ``demos`` demonstrations on ``cell`` (a ``panda`` hand cell with the gripper's 3-state phase models)
    and fit a ``states``-state model to those that placed the block."""
    hand = cell.hand
    if hand is None or hand.mount != "panda":
        raise _refused(cell, "hand.mount", "teaching needs a cell whose gripper is on the Panda (`hand.mount: panda`)")
    files = hand.models_for(3)
    if files is None:
        raise _refused(cell, "hand.phase_models", "the demonstrations' shared autonomy needs the gripper's 3-state phase models")
    subjects = draw_subjects(hand.subjects, hand.subjects_seed)
    recorded = [record_demonstration(subjects[(seed + k) % len(subjects)], [Path(f) for f in files], target=target,
                                     block=hand.workpiece, seed=seed + k) for k in range(demos)]
    good = [d.samples for d in recorded if d.ok]
    if len(good) < 2:
        raise _refused(cell, "hand", f"only {len(good)} of {demos} demonstrations placed the block; a model needs two or more")
    aligned = align_demonstrations(good, rate=1 / TICK)
    notes = {"target": target, "seed": seed, "recorded": demos, "aligned_length": len(aligned[0])}
    return Lesson(recorded, train_hmm_gmr(aligned, states, rate=1 / TICK, notes=notes))


def _refused(cell: Cell, key: str, message: str) -> SpecError:
    return SpecError([Diagnostic(Location(cell.source, 1, 1), key, message)])


def write_lesson(lesson: Lesson, cell: Cell, out: Path) -> tuple[Path, Path, Path]:
    """Write the model, a cell naming it and a reproducing spec into ``out``; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    model_path, cell_path, spec_path = out / "model.json", out / "cell.yaml", out / "reproduce.yaml"
    write_hmm_file(model_path, lesson.model)
    source = yaml.safe_load(Path(cell.source).read_text(encoding="utf-8"))
    base = Path(cell.source).resolve().parent
    hand = source["hand"]
    for entry in hand.get("phase_models", []):
        entry["files"] = [os.path.relpath((base / f).resolve(), out.resolve()) for f in entry["files"]]
    hand["motion_models"] = {MODEL_NAME: model_path.name}
    cell_path.write_text(yaml.safe_dump(source, sort_keys=False, allow_unicode=True), encoding="utf-8")
    ok = sum(d.ok for d in lesson.demonstrations)
    spec = {"tactree": 1, "name": "pbd-reproduce", "cell": cell_path.name,
            "tree": {"skill": "gmr_motion", "name": "Reproduce the demonstrated pick-and-place", "model": MODEL_NAME}}
    spec_path.write_text(f"# {ok} of {len(lesson.demonstrations)} demonstrations, {len(lesson.model.startprob)} states "
                         f"(tactree teach)\n" + yaml.safe_dump(spec, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return model_path, cell_path, spec_path


def demonstration_summary(demos: list[Demonstration]) -> list[str]:
    """One line per demonstration: whether it counts, its length and the grip it carried with."""
    lines = []
    for k, d in enumerate(demos):
        carried = f", grip while carrying {d.grip_held:.2f} V" if np.isfinite(d.grip_held) else ""
        lines.append(f"demonstration {k}: {'ok' if d.ok else 'dropped'} ({d.reason}), {len(d.samples) * TICK:.1f} s{carried}")
    return lines
